/* frames_job.h — one interface sampled from a mesh file: load, repair, sample
 * cuff or seat frames, give them their nodes on the limb. Shared by `hexi frames`
 * (options from the command line) and `hexi demo` (options from its study). */
#ifndef HEXI_APP_FRAMES_JOB_H
#define HEXI_APP_FRAMES_JOB_H

#include "geom/geom.h"

/* What to sample. frames_job_defaults fills the documented defaults. */
typedef struct frames_job {
  const char *mesh_path;   /* interface mesh file */
  const char *unit, *part; /* cadin options for it (NULL: the file's own unit / all parts) */
  const char *name;        /* interface name, prefix of frame names (NULL: the file's base name) */
  int seat;                /* 0: cuff, 1: seat */
  /* cuff */
  int has_axis;            /* 1: axis given, else fitted */
  double axis[6];          /* point (m) and direction proximal->distal */
  int has_front;           /* 1: front given (cuff 0 deg direction; seat front) */
  double front[3];
  double every, from, to;  /* line step, first angle, largest angle, deg */
  double spacing;          /* frame spacing along a line, m (seat: square cell size without grid/cell) */
  /* seat */
  int rows, cols;          /* grid, 0 when not given */
  int has_cell;
  double cell[2];          /* cell width and length, m */
  double up[3];            /* direction towards the thigh */
  double max_tilt;         /* surfaces tilted more than this from up bear no load, deg */
  /* limb */
  const char *limb_path, *limb_unit; /* limb mesh file and its unit (NULL: none) */
  int has_cone;            /* 1: parametric limb */
  double limb_cone[8];     /* proximal centre, distal centre (m), radii (m) */
  double limb_aspect;      /* semi-axis ratio of the cone's elliptic sections */
  double max_gap;          /* frames farther than this from the limb are reported, m */
  int nthread;             /* sampling threads */
} frames_job;

/* What came out. */
typedef struct frames_result {
  char iface[96];          /* interface name used */
  hexi_frameset set;       /* the frames */
  geom_sample_stats st;    /* lines, skipped lines, missed frames, area, reference direction */
  geom_axis ax;            /* cuff axis used */
  double fit_radius, fit_rms; /* when fitted, m */
  int has_limb;            /* 1 when nodes were computed */
  int nmiss, nfar;         /* frames without limb along n / beyond max_gap */
  double gap_lo, gap_hi;   /* gap range, m */
} frames_result;

void frames_job_defaults(frames_job *job);
/* Check the options (HEXI_EINPUT with a message naming the option), then run. On
 * failure res holds nothing to free beyond what frames_result_free frees. */
hexi_status frames_job_run(const frames_job *job, frames_result *res, hexi_error *err);
/* The summary people read after sampling (units on every number). */
void frames_result_print(const frames_job *job, const frames_result *res, FILE *fp);
void frames_result_free(frames_result *res);

#endif
