/* reports.h — everything hexi writes for people and for CAD: contact frames as
 * CSV, meshes as STL, summaries of sampled interfaces, and (see the export
 * functions) STEP, IGES, AnyScript, PLY/glTF. Writers only read results; every
 * file is written under a temporary name and renamed into place. */
#ifndef HEXI_REPORTS_H
#define HEXI_REPORTS_H

#include "core/core.h"

#include <stdio.h>

struct geom_interface_result;
struct body_model;
struct body_kin;
struct body_subject;
struct body_scale_report;
struct study;

#ifdef __cplusplus
extern "C" {
#endif

/* The frames CSV columns, in order (hx,hy,hz,gap_m follow when set->has_nodes). */
#define REPORT_FRAMES_CSV_HEADER "name,line,node,angle_deg,ox,oy,oz,nx,ny,nz,tx,ty,tz,bx,by,bz,area_m2"

/* Write frames as CSV (metres, every number round-trips bit-exactly through strtod). */
hexi_status report_frames_csv(const hexi_frameset *set, const char *path, hexi_error *err);

/* Write a mesh as binary STL in the given unit ("mm" or "m"; NULL: mm, what CAD expects
 * of a unitless STL). */
hexi_status report_mesh_stl(const hexi_mesh *mesh, const char *path, const char *unit, hexi_error *err);

/* ---------------------------------------------------------------- sampled interfaces
 *
 * Summaries people read after geom_interface_run / geom_interface_sample (geom.h), units on
 * every number: lengths in m (axis points) or mm, areas in cm^2. */

/* The summary of one interface, as `hexi frames` prints it: "interface", "frames" (lines and
 * skipped lines, or rows and dropped cells), the cuff's "axis" (given, or fitted with its
 * radius and rms) and "0 deg" direction, "area", and with a limb the gap range and the counts
 * of reported frames ("limb"); one line each. */
void report_interface_summary(FILE *fp, const struct geom_interface_result *res);

/* A table of interfaces, as `hexi demo` prints it: a header, one row per interface (name,
 * kind, frames, lines or rows, skipped lines or dropped cells, area, gap range to the limb)
 * and a total of frames and area. */
void report_interface_table(FILE *fp, int ninterface, const struct geom_interface_result *res);

/* ---------------------------------------------------------------- frames back to CAD
 *
 * Axis convention of every export (docs/export.md): a frame's local axes are
 *   x = t (along the limb), y = b (= n x t), z = n (normal into the limb),
 * right-handed; the origin is o. STEP places each frame's component with its
 * placement's axis (z) = n and ref_direction (x) = t; AnyScript's ARel has the
 * columns (t, b, n); IGES and the viewing glyphs draw n, t, b as separate lines. */

/* Largest deviation from orthonormality (|n|, |t|, |b| = 1, n.t = 0, b = n x t)
 * a frame may have to be exported. */
#define REPORT_FRAME_ORTHO_TOL 1e-6

/* Default glyph (axis line / triad) length, m. */
#define REPORT_GLYPH_DEFAULT 0.005

/* What the CAD exports draw and include. Zero-initialised fields take the
 * defaults noted. */
typedef struct report_export_options {
  double glyph;      /* length of each drawn axis (STEP triad, IGES lines, PLY/glTF arrows), m; 0: REPORT_GLYPH_DEFAULT */
  int frames_only;   /* 1: leave out the human-side nodes even when the set has them */
  const char *title; /* name of the root assembly (STEP) / file description; NULL: "hexi_frames" */
} report_export_options;

/* Check that every frame is finite and orthonormal within REPORT_FRAME_ORTHO_TOL
 * and that names are unique and non-empty. source names the input in messages.
 * Every writer below calls it first. */
hexi_status report_frames_check(const hexi_frameset *set, const char *source, hexi_error *err);

/* STEP AP214 (ISO 10303-21, millimetres): a root assembly with one component per
 * frame (PRODUCT named after the frame, placed at the frame: axis = n,
 * ref_direction = t) carrying a triad of three polylines (x, y, z, glyph long) in
 * its own coordinates; human nodes (when present and wanted) as components
 * "<name>_h" with the same axes at h. */
hexi_status report_frames_step(const hexi_frameset *set, const report_export_options *opt, const char *path,
                               hexi_error *err);

/* IGES 5.3 (millimetres, unit flag 2): per frame a point (116, label ORIGIN) at o
 * and three lines (110, labels NORMAL, TANGENT, BINORMAL) of glyph length from o
 * along n, t, b; subscript = frame number from 1; full names in name properties
 * (406 form 15): "<name>", "<name>_n", "<name>_t", "<name>_b"; human nodes as
 * points labelled HUMAN named "<name>_h". */
hexi_status report_frames_iges(const hexi_frameset *set, const report_export_options *opt, const char *path,
                               hexi_error *err);

/* AnyScript include (metres): an AnyRefNode "HexiFrames" holding one AnyRefNode
 * per frame (sRel = o, ARel columns t, b, n), and when the set has human nodes an
 * AnyRefNode "HexiHumanNodes" holding one node per frame at h with the same name
 * and axes. Names that are not AnyScript identifiers are made so ('_' for other
 * characters, leading '_' before a digit); a clash is an error. */
hexi_status report_frames_anyscript(const hexi_frameset *set, const report_export_options *opt, const char *path,
                                    hexi_error *err);

/* A scene for viewing through assimp's exporter: the surface (when not NULL) and
 * per frame three thin triangles (glyph long) along n, t, b, gathered in meshes
 * "frames_n" (red), "frames_t" (green), "frames_b" (blue). format_id is assimp's:
 * "ply" (ASCII, coloured) / "plyb" (binary, without colours: assimp 5.2 writes
 * binary PLY colours unreadably) in millimetres, as PLY has no unit, or "gltf2"/"glb2"
 * (metres, glTF's unit). Extra files (a .gltf's .bin) land next to path. */
hexi_status report_frames_view(const hexi_frameset *set, const hexi_mesh *surface, const char *format_id,
                               const report_export_options *opt, const char *path, hexi_error *err);


/* ---------------------------------------------------------------- meshes */

struct geom_mesh_stats;
struct geom_repair_report;
/* hexi mesh-info (docs/mesh-info.md): unit, parts with their triangles (part_triangles, npart,
 * counted before any repair), extents lo..hi (m), the analysis of the mesh as given, and what
 * the automatic repair would change, as text or one JSON object to fp. */
hexi_status report_mesh_info(FILE *fp, const char *path, const hexi_mesh *mesh, const int *part_triangles,
                             const double lo[3], const double hi[3], const struct geom_mesh_stats *stats,
                             const struct geom_repair_report *repair, int json, hexi_error *err);

/* ---------------------------------------------------------------- models */

/* hexi model-info (docs/model.md): bodies, joints, coordinates, muscles with counts and total
 * mass, lengths at the pose of kin (the default pose), as text or one JSON object (keys with
 * units) to fp; scaling (not NULL) adds the subject, the factors and the segment lengths.
 * path names the model file as given; nskipped counts the elements the reader skipped. */
hexi_status report_model_info(FILE *fp, const char *path, const struct body_model *model, const struct body_kin *kin,
                              int nskipped, const struct body_subject *subject,
                              const struct body_scale_report *scaling, int json, hexi_error *err);

/* ---------------------------------------------------------------- inverse dynamics and studies
 *
 * Writers of hexi id and hexi run (docs/inverse-dynamics.md, docs/study.md). They read the
 * model and the results of a study (study/study.h) and never call the computation back. */

/* OpenSim's ID .sto header: "Inverse Dynamics Generalized Forces", nRows = nrow, inDegrees=no,
 * then the columns time, <coordinate>_moment (rotational, N·m) or <coordinate>_force
 * (translational, N) in the model's order, tab-separated. */
void report_id_sto_header(FILE *fp, const struct body_model *model, int nrow);
/* One row: time (s) then the ncoord generalized forces. */
void report_id_sto_row(FILE *fp, double time, int ncoord, const double *tau);

/* The files a completed study can be written as (docs/study.md, docs/inverse-dynamics.md). */
typedef enum report_study_output {
  REPORT_ID_STO = 0,          /* inverse_dynamics.sto: OpenSim's ID layout (report_id_sto_*) */
  REPORT_JOINT_MOMENTS_CSV,   /* joint_moments.csv: net generalized forces and the equation residual */
  REPORT_JOINT_MOMENTS_JSON,  /* joint_moments.json */
  REPORT_MUSCLES_CSV,         /* muscles.csv: status, solver, KKT, every recruited unknown's force and activation (run) */
  REPORT_MUSCLES_JSON,        /* muscles.json (run) */
  REPORT_REACTIONS_CSV,       /* reactions.csv: joint reactions with muscles, tibia compression, attachments (run) */
  REPORT_REACTIONS_JSON,      /* reactions.json (run) */
  REPORT_SUMMARY_JSON,        /* summary.json: model, subject, frames, loads, solver statistics, exoskeleton fit */
  REPORT_JOINT_LOADS_CSV,     /* every joint's net load (no muscles), parent on child, and tibia compression */
  REPORT_BODIES_CSV,          /* every body's origin and mass centre, the whole body's mass centre (ground, m) */
  REPORT_COORDINATES_MOT,     /* coordinates.mot: every coordinate as run (the exoskeleton's as placed), OpenSim's layout */
  REPORT_INTERFACES_CSV,      /* interfaces.csv: per frame and interface the resultant, CoP, pressure (contact) */
  REPORT_INTERFACES_JSON,     /* interfaces.json (contact) */
  REPORT_CONTACT_NODES_CSV    /* contact_nodes.csv: per frame and node normal, shear, pressure, activation, gap (contact) */
} report_study_output;

/* Write n outputs of a study that study_run completed, what[i] to path[i]. Every file goes
 * through hexi_outfile and all are committed only when all were written: on any error none
 * is left. HEXI_EINPUT for an output that needs the recruitment of an ID-only study. */
hexi_status report_study_outputs(const struct study *study, int n, const report_study_output *what,
                                 const char *const *path, hexi_error *err);

/* Write the outputs of a study that study_run completed into the folder dir (created
 * with its parents when missing): for both modes inverse_dynamics.sto, joint_moments.csv,
 * joint_moments.json, summary.json and coordinates.mot; for STUDY_RUN also muscles.csv/.json and
 * reactions.csv/.json (report_study_outputs). The folder written is noted with hexi_note. */
hexi_status report_study_write(const struct study *study, const char *dir, hexi_error *err);
/* results.json of the n variants of one study (docs/contact.md): {study, source, units, variants: {<name>:
 * {bw_share_exo, interfaces, max_contact_activation, max_residual_force_n, max_residual_moment_nm,
 * joint_moments_nm, muscle_activation, frames, time_per_frame_ms, ...}}}; seconds[i] is the run time
 * of variant i. Values over frames are arrays, single numbers for a one-frame study. */
/* A table a person reads of the n variants of one study: per variant the frames, the share of body
 * weight on the exoskeleton (mean and range over frames), the largest contact activation and
 * residuals; per interface the mean normal force, the CoP at its most loaded frame and the peak
 * pressure; units in the headers. Studies run in ID mode get one line saying so. */
void report_variants_table(FILE *fp, const struct study *const *studies, int n);
hexi_status report_results_json(const struct study *const *studies, const double *seconds, int n, const char *path,
                                hexi_error *err);

#ifdef __cplusplus
}
#endif
#endif
