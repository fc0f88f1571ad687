/* study.h — a study compiled once and run frame by frame (docs/study.md, docs/architecture.md).
 *
 * A study specification (cad_in's cadin_study: a study file, or one built by a command such
 * as hexi id --motion) is compiled by study_create into a study that owns everything it reads
 * while running, so the specification can be freed right after:
 *   - the model: the study's .osim (or the default), scaled to the subject (body_scale_subject),
 *     with the exoskeleton joined to it (body_exo_add), compiled (body_model_compile);
 *   - the exoskeleton's attachments and cables (body_exo), the force plates (body_external),
 *     the loads fixed to bodies (body_fixed_load);
 *   - the time frames to run: a static posture is one frame at t = 0 s with zero speeds and
 *     accelerations; a motion gives its rows in [from, to], filtered and differentiated
 *     (body_motion_frames_make); coordinates it lacks take the posture's value or the model
 *     default; a prescribed exoskeleton motion's columns are resampled to the motion's rows and
 *     filtered with them;
 *   - the defaults of everything the specification leaves unset (the one place they are
 *     applied): lowpass BODY_MOTION_LOWPASS_HZ, solver STUDY_DEFAULT_SOLVER, criterion
 *     STUDY_DEFAULT_CRITERION, actuator strength BODY_ACTUATOR_STRENGTH, residuals
 *     BODY_RESIDUAL_FORCE and BODY_RESIDUAL_MOMENT; the solver and criterion are parsed here by
 *     the solver's own parsers, errors at their lines of the study file;
 *   - one worker's frame data (kinematics, dynamics, the equations, the solver workspace, the
 *     placement state), created once.
 * study_run then runs every frame: coordinates -> (exoskeleton placed on the human,
 * body_exo_place_motion) -> kinematics -> velocities and accelerations -> known loads (force
 * plates, fixed loads, cables) -> C f = d ->
 *   - net generalized forces (always): the equations with net_forces = 1 solved by
 *     body_eq_net_forces (minimum-norm least squares): inverse dynamics through the same
 *     equations the recruitment solves — the one implementation hexi id and hexi run use;
 *   - STUDY_RUN also: the recruitment (muscles, actuators, residuals, reactions) solved by
 *     solver_solve_frame with the study's solver and criterion (the fast path, and Ipopt for a
 *     frame it does not finish, counted).
 * Nothing is allocated in the frame loop. Results of every frame are kept in the study and
 * written afterwards by reports/ (report_study_write), so a run that fails at any frame writes
 * nothing.
 */
#ifndef HEXI_STUDY_H
#define HEXI_STUDY_H

#include "core/core.h"
#include "cad_in/cad_in.h"
#include "body/body.h"
#include "contact/contact.h"
#include "solver/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

#define STUDY_DEFAULT_SOLVER "fast"      /* recruitment solver when the study names none */
#define STUDY_DEFAULT_CRITERION "poly:3" /* recruitment criterion when the study names none */
/* A run fails (HEXI_ECOMPUTE) when the pelvis residuals carry more than this fraction of body weight in
 * a frame: the model cannot balance there (a support is missing or out of its window), unless the study
 * says recruitment: {allow_unbalanced: true}. Above CONTACT_RESIDUAL_WARN_BW every run warns. */
#define STUDY_UNBALANCED_BW 0.5
/* An exoskeleton placed on its attachments that misses one by more than this is refused (a unit
 * mistake: an attachment in cm, an exoskeleton file's length_unit); on its own motion, warned. */
/* Plausibility (warnings): a force plate loaded above STUDY_PLATE_LOADED_N whose point lies farther
 * than STUDY_PLATE_FAR_M from the origin of the body it pushes (plate positions in mm), and a net
 * moment about a human rotational coordinate above STUDY_MOMENT_MAX_NM (about twice the largest
 * joint moments measured in people, hip and knee extension in jumps). */
#define STUDY_PLATE_LOADED_N 50.0
#define STUDY_PLATE_FAR_M 0.5
#define STUDY_MOMENT_MAX_NM 1000.0
#define STUDY_MISFIT_MAX_M 0.05
#define STUDY_MISFIT_MAX_RAD (20.0 * HEXI_DEG)

typedef enum study_mode {
  STUDY_ID = 0, /* inverse dynamics only: net generalized forces (hexi id) */
  STUDY_RUN = 1 /* also the muscle recruitment and joint reactions (hexi run, hexi id --muscles) */
} study_mode;

/* A load fixed to a body as the study gave it, for the reports. */
typedef struct study_load_info {
  char name[CADIN_LABEL_MAX];
  char body[CADIN_LABEL_MAX];
} study_load_info;

/* What the study was made from, copied from the specification for the reports. */
typedef struct study_inputs {
  char name[CADIN_LABEL_MAX];    /* study name */
  char source[4096];             /* study file (or what the command built it from) */
  char model_path[4096];         /* the .osim file read */
  char motion[4096];             /* motion file, "" for a static posture */
  char external_loads[4096];     /* ExternalLoads xml, "" when none */
  int has_subject;               /* 1 when scaled to a subject */
  double height_m, mass_kg;      /* the subject: stature m, mass kg */
  int female;                    /* 1 female, 0 male */
  char exo_file[4096];           /* exoskeleton file, "" when none */
  char exo_name[CADIN_LABEL_MAX];
  int exo_prescribed;            /* 1: the exoskeleton follows its own motion (exo_motion) */
  char exo_motion[4096];
  char solver[16];               /* recruitment solver, as resolved ("fast", "ipopt") */
  char criterion[32];            /* recruitment criterion, as resolved ("poly:3", "minmax", ...) */
  double actuator_strength;      /* N m */
  double residual_force;         /* N */
  double residual_moment;        /* N m */
  int allow_unbalanced;          /* 1: residuals above STUDY_UNBALANCED_BW of body weight warn instead of failing */
} study_inputs;

/* The interface model a study runs (docs/contact.md; thesis Table 5): a variant of the study file,
 * resolved. */
typedef struct study_variant {
  char name[CADIN_LABEL_MAX];   /* "CM", "KJ", ... or the study file's name for it; "model" for a study without
                                   variants and contact */
  int kinetics;                 /* cadin_kinetics: contact, joints or both */
  int placement;                /* cadin_exo_placement used */
  int dummy_segments;           /* 1: dummy segments */
  int ideal;                    /* 1: ideal assistance */
} study_variant;

/* Variants a study specification runs: its variants:, else [CM] when it has interfaces or
 * ground zones, else one ("model": the study as it is, attachments carrying the load). */
int study_variant_count(const cadin_study *spec);
/* Variant k of spec resolved into *v (k < study_variant_count); *declared = 1 when the study has
 * contact or variants (its outputs then go into one folder per variant). */
void study_variant_get(const cadin_study *spec, int k, study_variant *v, int *declared);

/* One worker's time-frame data: everything a time frame writes, created once (private). */
typedef struct study_worker study_worker;

/* A compiled study and, after study_run, its results. Per-frame arrays are frame-major:
 * entry (f, i) of an (nframe x k) array is [f k + i]. */
typedef struct study {
  study_mode mode;
  study_inputs in;
  study_variant variant;        /* the interface model run */
  int variants_declared;        /* 1 when the study file has contact or variants */
  int ncase;                    /* static cases (one frame each), 0 otherwise */
  char (*case_name)[CADIN_LABEL_MAX]; /* (ncase) */
  double body_weight_n;         /* the human's weight (model mass without the exoskeleton x g), N */
  /* compiled once */
  body_model *model;            /* the (scaled) model with the exoskeleton joined */
  int scaled;                   /* 1 when scaled to the subject */
  body_scale_report scale;      /* what scaling did (when scaled) */
  body_exo *exo;                /* attachments and cables, NULL without an exoskeleton */
  int *passive;                 /* 1 for every exoskeleton coordinate (ncoord) */
  int *is_exo_body;             /* 1 for every exoskeleton segment (nbody) */
  int *is_foot_body;            /* 1 for the human's feet: bodies named calcn*, toes*, talus* (OpenSim's gait models)
                                   and every human body a ground zone is on (nbody) */
  int *exo_prescribed;          /* 1 for the exoskeleton coordinates of the exoskeleton motion (ncoord) */
  int *joint_tibia;             /* the tibia next to each joint (body_joint_tibia), -1 when none (njoint) */
  body_external *external;      /* force plates, NULL when none */
  int nfixed;                   /* loads fixed to bodies (point masses, constant forces) */
  body_fixed_load *fixed;       /* (nfixed) */
  study_load_info *fixed_info;  /* their names and bodies as given (nfixed) */
  int nload;                    /* known loads of a frame: external forces + fixed loads + cable points */
  solver_options options;       /* recruitment solver options */
  solver_criterion criterion;   /* recruitment criterion */
  int neq_unknown;              /* unknowns of the recruitment (RUN), 0 in ID mode */
  /* the time frames to run */
  int nframe;
  int static_posture;           /* 1: one frame from the posture (no motion) */
  double lowpass_hz;            /* coordinate filter cut-off used, Hz (0: none; static: 0) */
  double *time;                 /* frame times, s (nframe) */
  double *frame_q, *frame_qd, *frame_qdd; /* coordinates, rad or m, and their rates as compiled: the human's
                                   (filtered), the prescribed exoskeleton's; the fitted exoskeleton ones at their
                                   first guess (nframe x ncoord) */
  study_worker *worker;          /* one worker's frame data, created once */
  /* results: the coordinates run (frame_q.. with the exoskeleton's fitted coordinates and their rates
   * from the placement), rad or m (nframe x ncoord) */
  double *q, *qd, *qdd;
  /* results: inverse dynamics (both modes) */
  double *tau;                  /* net generalized force of every coordinate, N·m (rotational) or N (nframe x ncoord);
                                   coordinates without a net-force column (locked, dependent of a coupler,
                                   passive exoskeleton ones) get the load their joint transmits projected on
                                   their own axes (0 for a passive joint, the holding force of a locked rail) */
  double *net_residual;         /* ||C f - d||_inf of the net-force solution, N or N·m (nframe) */
  double *net_joint_load;       /* load each joint transmits from parent to child without muscles: force N, moment
                                   N·m about the joint's child-frame origin, ground axes (nframe x njoint x 6) */
  double *net_compression;      /* net tibia compression at each joint next to a tibia, N; NAN elsewhere
                                   (nframe x njoint) */
  double worst_net_residual;    /* max of net_residual, N or N·m */
  double *body_origin;          /* origin of every body, ground, m (nframe x nbody x 3) */
  double *body_com;             /* mass centre of every body, ground, m (nframe x nbody x 3) */
  /* results: exoskeleton placement */
  int nplaced;                  /* placements done (one per frame) */
  double fit_worst_weighted;    /* largest weighted misfit of one placement (m + BODY_EXO_FIT_LENGTH_M rad) */
  int misfit_warned;            /* 1 once a prescribed placement's misfit above STUDY_MISFIT_MAX_* was warned */
  double plate_far_m;           /* largest distance of a loaded force plate's point from its body's origin, m */
  int plate_far_force, plate_far_frame; /* its external force and frame, -1 / 0 before a run */
  double moment_worst_nm;       /* largest |net moment| about a human rotational coordinate, N m */
  int moment_worst_coord, moment_worst_frame; /* its coordinate and frame, -1 / 0 before a run */
  body_exo_fit fit;             /* worst over the placements: largest translation (m) and rotation (rad) misfit,
                                   most iterations, the attachment of the largest weighted misfit */
  /* results: recruitment (STUDY_RUN) */
  const body_eq *eq;            /* the recruitment equations (names, kinds, strengths of the unknowns), RUN */
  double *force;                /* every unknown, N or N·m (nframe x neq_unknown) */
  double *activation;           /* force / strength, 0 for free unknowns (nframe x neq_unknown) */
  int *status;                  /* solver_status (nframe) */
  int *method;                  /* solver_method that produced the frame (nframe) */
  int *fallback;                /* 1 when the fast path did not finish and Ipopt solved the frame (nframe) */
  int *iterations;              /* (nframe) */
  double *objective;            /* criterion value (nframe) */
  double *kkt;                  /* primal, stationarity, complementarity (solver_result) (nframe x 3) */
  double *eq_residual;          /* ||C f - d||_inf of the recruitment, N or N·m (nframe) */
  double *reaction;             /* reaction of every joint: force N, moment N·m about its child-frame origin,
                                   parent on child, ground axes (body_eq_joint_reaction) (nframe x njoint x 6) */
  double *compression;          /* tibia compression of those reactions at joints next to a tibia, N; NAN
                                   elsewhere (nframe x njoint) */
  double *attach_reaction;      /* reaction of every attachment, on the exoskeleton by the human: force N,
                                   moment N·m about E's origin, ground axes (nframe x nattach x 6) */
  int nfallback;                /* frames solved by Ipopt after the fast path */
  int nnot_optimal;             /* frames whose final status is not optimal */
  double worst_eq_residual;     /* max of eq_residual, N or N·m */
  int worst_eq_frame;           /* its frame, -1 before a run */
  int degenerate_frames;        /* frames where a joint's mobilities were degenerate (body_eq warnings) */
  /* contact (RUN with interfaces or ground zones): the compiled nodes and what every frame put through them */
  contact_model *contact;       /* NULL when the variant has no contact elements */
  int extra_attach, extra_contact, extra_link; /* first extra column of the attachments, the contact elements and
                                   the dummy-segment / ideal-assistance links; -1 when absent */
  contact_node_result *node;    /* (nframe x contact->nnode) */
  contact_iface_result *iface;  /* (nframe x contact->ninterface) */
  double *bw_share_exo;         /* fraction of body weight not carried under the human's feet: (weight - vertical
                                   force on the feet (is_foot_body) from contact — ground zones, an exoskeleton's foot
                                   plate —, force plates and the study's force loads) / weight; negative when the
                                   exoskeleton adds load (nframe) */
  double *bw_share_residual;    /* fraction of body weight the pelvis residuals hold up (their vertical force / weight):
                                   part of bw_share_exo, which counts everything not under the feet (nframe) */
  double *recruit_tau;          /* generalized force of every coordinate from the recruited muscles and actuators,
                                   N·m or N; NAN for coordinates without (exoskeleton, locked) (nframe x ncoord) */
  double *residual_force;       /* largest residual force (|net of a +/- pair|), N (nframe) */
  double *residual_moment;      /* largest residual moment, N·m (nframe) */
  double max_contact_activation;/* over frames and contact elements */
  hexi_arena *arena;            /* owns the arrays above */
} study;

/* Compile spec for mode: model (spec->model, or default_model_path when spec->model is ""),
 * scaling, frames, loads, equations, workspaces, the defaults of what spec leaves unset.
 * Errors (HEXI_EINPUT, naming the study file and the line where it comes from the study):
 * files that do not read, a posture coordinate or a load or residual body the model lacks, a
 * motion missing a coordinate that the posture does not fix, a time window with no rows, an
 * unknown solver or a criterion outside (1, 5], the exoskeleton's errors (body_exo_add,
 * body_exo_create), a prescribed exoskeleton motion whose columns are not exoskeleton
 * coordinates. On error *out is NULL. spec is not kept: free it whenever. */
hexi_status study_create(const cadin_study *spec, study_mode mode, const char *default_model_path, study **out,
                         hexi_error *err);
/* study_create for variant k of the specification (study_variant_get): the interface model
 * decides the extra columns — attachments (joints, both), contact elements at the interfaces
 * (contact, both), ground zones (always), dummy-segment links (dummy_segments) or welds of a
 * massless exoskeleton to the human (ideal) — and the placement. */
hexi_status study_create_variant(const cadin_study *spec, int k, study_mode mode, const char *default_model_path,
                                 study **out, hexi_error *err);
/* Run every frame (progress on stderr for a run). Stops at the first frame that fails hard
 * (HEXI_ECOMPUTE from a solver or the placement, a non-finite coordinate): the results are then
 * incomplete and must not be written. A run whose residuals carry more than STUDY_UNBALANCED_BW of
 * body weight in a frame fails too (unless the study allows it) (HEXI_ECOMPUTE naming the frame and the supports out of reach);
 * its results are complete but describe a model that did not balance. Frames that are merely not optimal are counted, not
 * errors. Allocates nothing. A study may be run again (the results are overwritten). */
hexi_status study_run(study *s, hexi_error *err);
/* study_run in steps, for callers that drive the frames themselves (an outer loop, a test
 * that audits the frame loop): study_run_begin resets the run's statistics, the placement's
 * warm start and the solver's; study_run_frame runs time frame f (0 .. nframe - 1; frames in
 * order, since each starts from the previous one's placement and multipliers), allocating
 * nothing. */
void study_run_begin(study *s);
hexi_status study_run_frame(study *s, int f, hexi_error *err);
void study_destroy(study *s); /* accepts NULL */
/* The recruitment problem of the last time frame study_run_frame ran (RUN mode; NULL in ID mode),
 * as the solver took it: for dumping it (hexi run --dump-problem). */
const solver_problem *study_frame_problem(const study *s);

/* The recruitment problem of equations eq as the solver takes it: the pattern, the kinds and
 * the names copied once (NULL when out of memory); study_problem_update copies the numbers of
 * the frame eq was filled for (coefficients, loads, strengths, bounds), allocating nothing. */
solver_problem *study_problem_create(const body_eq *eq, solver_criterion criterion);
void study_problem_update(const body_eq *eq, solver_problem *prob);

#ifdef __cplusplus
}
#endif
#endif
