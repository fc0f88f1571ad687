/* core.h — what every hexi module shares: status codes and error records,
 * logging and progress on stderr, atomic output files, small 3-vector helpers,
 * and the plain data types that cross module boundaries (meshes, contact frames).
 *
 * Units: SI everywhere (m, kg, s, N, N·m, rad). Conversion happens once, on input.
 */
#ifndef HEXI_CORE_H
#define HEXI_CORE_H

#include <math.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- status */

/* Status of every fallible call. The values are also the process exit codes
 * (0 success, 1 failure of the computation, 2 bad input or usage). */
typedef enum hexi_status {
  HEXI_OK = 0,
  HEXI_ECOMPUTE = 1, /* the computation failed (solver, numerical trouble, I/O on output) */
  HEXI_EINPUT = 2    /* bad input or usage: file, format, option, value */
} hexi_status;

#define HEXI_ERR_MSG 1024

/* An error record filled by the first failure of a call chain. The message says
 * what is wrong, where (file and line for input files) and what to do. */
typedef struct hexi_error {
  hexi_status status;       /* HEXI_OK while nothing failed */
  char msg[HEXI_ERR_MSG];   /* one or more sentences, no trailing newline */
} hexi_error;

/* Clear an error record (status HEXI_OK, empty message). Accepts NULL. */
void hexi_error_clear(hexi_error *err);

/* Fill err (if not NULL and not already set) with a printf-style message and
 * return status, so callers can write `return hexi_fail(err, HEXI_EINPUT, ...)`.
 * The first error wins: later calls do not overwrite it. */
hexi_status hexi_fail(hexi_error *err, hexi_status status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ---------------------------------------------------------------- logging */

/* Messages go to stderr. Notes and progress are silenced by --quiet;
 * warnings are always printed (and counted). */
void hexi_log_set_quiet(int quiet);
int hexi_log_quiet(void);
void hexi_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void hexi_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
int hexi_warn_count(void); /* warnings printed since start */
/* Hand notes and warnings (the text after "hexi: " / "hexi: warning: ") to sink
 * instead of printing them; NULL prints again. Quiet still drops notes and warnings
 * are still counted. The mesh reader's child process forwards its messages so. */
typedef void (*hexi_log_sink)(int warning, const char *msg, void *ctx);
void hexi_log_set_sink(hexi_log_sink sink, void *ctx);

/* Progress for long work: a bar with ETA on a terminal, a few plain lines
 * otherwise; nothing when quiet. Call begin, then update with done in [0,total],
 * then end. Cheap enough to call per item (it rate-limits itself). */
typedef struct hexi_progress {
  const char *label;
  double total;
  double t_start, t_last;
  int tty, last_pct;
} hexi_progress;
void hexi_progress_begin(hexi_progress *p, const char *label, double total);
void hexi_progress_update(hexi_progress *p, double done);
void hexi_progress_end(hexi_progress *p);

/* Monotonic wall clock in seconds (for progress and benchmarks, never for tests). */
double hexi_now(void);

/* ---------------------------------------------------------------- output files */

/* An output file written under a temporary name in the same directory and renamed
 * into place by hexi_outfile_commit, so an interrupted run never leaves a
 * half-written result. hexi_outfile_abort (or a failed commit) removes the
 * temporary. Parent directories are not created. A symbolic link is written
 * through: the temporary goes beside the link's target and replaces the target;
 * an existing file keeps its permission bits. Opening also removes stale
 * temporaries of the output left by runs that died (their process is gone). */
typedef struct hexi_outfile {
  FILE *fp;            /* write here */
  char path[4096];     /* final path, as given (for messages) */
  char target[4096];   /* the file renamed onto: path with its symbolic links followed */
  char tmp_path[4096]; /* temporary path, beside target */
  int slot;            /* in the table of this process's temporaries; -1 when not registered */
} hexi_outfile;
hexi_status hexi_outfile_open(hexi_outfile *out, const char *path, hexi_error *err);
/* HEXI_EINPUT (message naming path) unless path can name an output file: not
 * empty, not ending in '/', not an existing directory, device, FIFO or socket
 * (renaming onto those would replace them). hexi_outfile_open checks this;
 * writers that let a library write the file call it first. */
hexi_status hexi_output_path_check(const char *path, hexi_error *err);
/* hexi_output_path_check for each of the n outputs, and HEXI_EINPUT naming both
 * when two outputs name the same file, or an output names one of the m inputs
 * (an existing file compares by device and inode, hard and symbolic links
 * included; a new one by its directory's real path and its name). NULL entries
 * (options not given) and inputs that do not exist are skipped. */
hexi_status hexi_output_paths_check(const char *const *outputs, int n, const char *const *inputs, int m,
                                    hexi_error *err);
/* Check that everything written reached the file (fflush, ferror, fclose), then
 * rename the temporary into place; on a write error the temporary is removed and
 * the old file stays. Inside a batch the rename waits for hexi_outfile_batch_end. */
hexi_status hexi_outfile_commit(hexi_outfile *out, hexi_error *err);
void hexi_outfile_abort(hexi_outfile *out);
/* A command's outputs appear together or not at all: between begin and end,
 * commits check their writes but keep the temporaries; end renames them all when
 * st is HEXI_OK (and every commit succeeded), else removes them all. Returns st,
 * or the error of a failed rename. Batches nest; the outermost end renames. */
void hexi_outfile_batch_begin(void);
hexi_status hexi_outfile_batch_end(hexi_status st, hexi_error *err);
/* Install handlers for SIGINT, SIGTERM, SIGHUP and SIGXFSZ that remove this
 * process's open temporaries (async-signal-safe unlink) and re-raise the signal
 * with its default action. For main. */
void hexi_outfile_cleanup_on_signals(void);
/* Remove the stale temporaries of path (".<base>.tmp-<pid>" beside it, files or
 * scratch directories of one level) whose process no longer exists. Returns how
 * many were removed. hexi_outfile_open calls it. */
int hexi_outfile_remove_stale(const char *path);
/* The file an output at path replaces: path with its symbolic links followed (the
 * last link's target even when that does not exist yet). For writers that let a
 * library write the file; hexi_outfile_open does this itself. */
hexi_status hexi_output_target(const char *path, char *target, size_t size, hexi_error *err);
/* Temporary path for libraries that write files themselves (assimp, OCCT):
 * fills tmp with "<dir>/.<base>.tmp-<pid>" for path; rename with hexi_rename. */
void hexi_tmp_path_for(const char *path, char *tmp, size_t tmp_size);
hexi_status hexi_rename(const char *tmp, const char *path, hexi_error *err);
/* Create a directory and its parents (like mkdir -p). */
hexi_status hexi_mkdir_p(const char *dir, hexi_error *err);

/* Lowercase extension of a path without the dot ("stl"), or "" when none. */
const char *hexi_path_ext(const char *path, char *buf, size_t buf_size);

/* Format a double so that strtod gives back the same bits: the shortest of
 * %.15g, %.16g, %.17g that round-trips. buf needs 32 bytes. Returns buf. */
char *hexi_fmt_double(char *buf, double x);

/* ---------------------------------------------------------------- 3-vectors */

static inline void hexi_v3_set(double r[3], double x, double y, double z) { r[0] = x; r[1] = y; r[2] = z; }
static inline void hexi_v3_copy(double r[3], const double a[3]) { r[0] = a[0]; r[1] = a[1]; r[2] = a[2]; }
static inline void hexi_v3_add(double r[3], const double a[3], const double b[3]) { r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2]; }
static inline void hexi_v3_sub(double r[3], const double a[3], const double b[3]) { r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2]; }
static inline void hexi_v3_scale(double r[3], const double a[3], double s) { r[0] = a[0] * s; r[1] = a[1] * s; r[2] = a[2] * s; }
/* r = a + s*b */
static inline void hexi_v3_axpy(double r[3], const double a[3], double s, const double b[3]) { r[0] = a[0] + s * b[0]; r[1] = a[1] + s * b[1]; r[2] = a[2] + s * b[2]; }
static inline double hexi_v3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void hexi_v3_cross(double r[3], const double a[3], const double b[3]) {
  double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
  r[0] = x; r[1] = y; r[2] = z;
}
static inline double hexi_v3_norm(const double a[3]) { return sqrt(hexi_v3_dot(a, a)); }
/* Normalise in place; returns the old length (0 leaves a unchanged). */
static inline double hexi_v3_normalize(double a[3]) {
  double l = hexi_v3_norm(a);
  if (l > 0) { a[0] /= l; a[1] /= l; a[2] /= l; }
  return l;
}

/* ---------------------------------------------------------------- constants */

#define HEXI_PI 3.14159265358979323846
#define HEXI_DEG (HEXI_PI / 180.0) /* rad per degree */

/* ---------------------------------------------------------------- 3 x 3 matrices
 * Row-major: entry (i, j) at [3 i + j]. A rotation R maps components in a rotated frame
 * to components in its parent frame (v_parent = R v_frame). */

static inline void hexi_m3_identity(double R[9]) {
  for (int i = 0; i < 9; i++) R[i] = i % 4 == 0 ? 1.0 : 0.0;
}
/* r = R v; r may alias v. */
static inline void hexi_m3_vec(double r[3], const double R[9], const double v[3]) {
  double x = R[0] * v[0] + R[1] * v[1] + R[2] * v[2], y = R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
         z = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
  r[0] = x; r[1] = y; r[2] = z;
}
/* r = R^T v; r may alias v. */
static inline void hexi_m3_tvec(double r[3], const double R[9], const double v[3]) {
  double x = R[0] * v[0] + R[3] * v[1] + R[6] * v[2], y = R[1] * v[0] + R[4] * v[1] + R[7] * v[2],
         z = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
  r[0] = x; r[1] = y; r[2] = z;
}
/* r = a b; r may alias a or b. */
static inline void hexi_m3_mul(double r[9], const double a[9], const double b[9]) {
  double t[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  for (int i = 0; i < 9; i++) r[i] = t[i];
}
/* r = a b^T; r may alias a or b. */
static inline void hexi_m3_mul_t(double r[9], const double a[9], const double b[9]) {
  double t[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      t[3 * i + j] = a[3 * i] * b[3 * j] + a[3 * i + 1] * b[3 * j + 1] + a[3 * i + 2] * b[3 * j + 2];
  for (int i = 0; i < 9; i++) r[i] = t[i];
}
/* r = a^T b; r may alias a or b. */
static inline void hexi_m3_tmul(double r[9], const double a[9], const double b[9]) {
  double t[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[3 * i + j] = a[i] * b[j] + a[3 + i] * b[3 + j] + a[6 + i] * b[6 + j];
  for (int i = 0; i < 9; i++) r[i] = t[i];
}
/* det A. */
static inline double hexi_m3_det(const double A[9]) {
  return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
}
/* URDF roll-pitch-yaw (rad) to R = Rz(yaw) Ry(pitch) Rx(roll). */
void hexi_m3_from_rpy(const double rpy[3], double R[9]);
/* Body-fixed X-Y-Z Euler angles (rad; OpenSim's frame orientations) to R = Rx(a0) Ry(a1) Rz(a2). */
void hexi_m3_from_euler_xyz(const double a[3], double R[9]);
/* Its inverse: the angles of R = Rx Ry Rz, a1 in [-pi/2, pi/2]; at gimbal lock the whole turn
 * about z goes into a2 (a0 = 0). */
void hexi_m3_to_euler_xyz(const double R[9], double a[3]);
/* Rotation by angle (rad) about the unit axis u (Rodrigues). */
void hexi_m3_from_axis_angle(const double u[3], double angle, double R[9]);

/* ---------------------------------------------------------------- interpolation */

/* y(t) of samples (x[k], y[k * stride]), k = 0 .. n-1, x strictly increasing, n >= 1:
 * linear between samples, held at the end values beyond them. */
double hexi_interp_linear(int n, const double *x, const double *y, size_t stride, double t);

/* ---------------------------------------------------------------- arena
 *
 * One allocator for everything a create function builds and its destroy function frees
 * at once: blocks are taken from the system as needed, allocations are zeroed and 64-byte
 * aligned, and a failed allocation is remembered (hexi_arena_failed), so a creator makes
 * all its arrays and checks once. Not thread-safe; free everything with destroy. */
typedef struct hexi_arena hexi_arena;
/* An empty arena whose first block holds about block_bytes (0: a default); NULL when out of memory. */
hexi_arena *hexi_arena_create(size_t block_bytes);
/* count x size zeroed bytes (count 0 gives a valid unique pointer); NULL when out of memory
 * or when count x size overflows, and the arena is marked failed. */
void *hexi_arena_alloc(hexi_arena *arena, size_t count, size_t size);
/* A copy of s in the arena (NULL for NULL s, or when out of memory). */
char *hexi_arena_strdup(hexi_arena *arena, const char *s);
/* 1 when an allocation of this arena failed. */
int hexi_arena_failed(const hexi_arena *arena);
void hexi_arena_destroy(hexi_arena *arena); /* accepts NULL */

/* ---------------------------------------------------------------- library calls
 *
 * Calls into third-party numerical libraries (Ipopt, GLPK) are bracketed by these, so an
 * allocation audit (tests/alloc_count.c interposes malloc) can tell what hexi
 * allocates from the working memory a library allocates inside one call. Per thread. */
void hexi_library_call_begin(void);
void hexi_library_call_end(void);
int hexi_library_call_depth(void); /* > 0 inside a bracketed call */

/* ---------------------------------------------------------------- meshes */

/* A triangle mesh in memory, in metres, as read by cad_in or made by geom.
 * Vertices are welded; every triangle has three distinct vertices.
 * Named parts (CAD bodies, OBJ groups, glTF nodes) are kept as a per-triangle id. */
typedef struct hexi_mesh {
  int nvert;            /* number of vertices */
  double *vert;         /* vertex positions, m (nvert x 3) */
  int ntri;             /* number of triangles */
  int *tri;             /* vertex ids, counter-clockwise seen from outside (ntri x 3) */
  int npart;            /* number of named parts (>= 1) */
  char **part_name;     /* part names (npart), never NULL strings */
  int *tri_part;        /* part id of each triangle (ntri) */
  char source[4096];    /* file it came from ("cuff.obj", "cuff.obj (part 'shell')" when one part was selected),
                         * or a description ("parametric cuff"); for messages */
  char unit[16];        /* unit of the source file ("mm", "m", ...) */
  double unit_scale;    /* metres per source unit */
} hexi_mesh;

/* Allocate a mesh with room for nvert vertices, ntri triangles and one part
 * named part (all triangles in part 0). Returns NULL when out of memory. */
hexi_mesh *hexi_mesh_alloc(int nvert, int ntri, const char *part);
/* Free a mesh and everything it owns. Accepts NULL. */
void hexi_mesh_free(hexi_mesh *mesh);
/* Axis-aligned bounds, m. */
void hexi_mesh_bounds(const hexi_mesh *mesh, double lo[3], double hi[3]);
/* Sum of triangle areas, m^2. */
double hexi_mesh_area(const hexi_mesh *mesh);
/* Triangles of each part into count (npart entries). */
void hexi_mesh_part_triangles(const hexi_mesh *mesh, int *count);
/* w = (b - a) x (c - a) for triangle i with corners a, b, c: along its normal (the side it
 * faces), of length twice its area, m^2. */
void hexi_mesh_tri_cross(const hexi_mesh *mesh, int i, double w[3]);

/* ---------------------------------------------------------------- contact frames */

/* A contact frame on an interface surface: origin o on the exoskeleton surface,
 * n pointing from the exoskeleton surface into the limb, t along the limb
 * (proximal->distal on cuffs, front->rear on seats), b = n x t; right-handed and
 * orthonormal. It stands for a patch of the surface of the given area. */
typedef struct hexi_frame {
  char name[96];     /* "<interface>_L<line>_N<node>" or "<interface>_R<row>_C<col>" */
  int line;          /* cuff line index (seat: row), from 0 */
  int node;          /* node along the line (seat: column), from 0 */
  double angle_deg;  /* cuff line angle about the axis from the reference direction, deg; NAN on seats */
  double o[3];       /* origin, m */
  double n[3];       /* unit normal into the limb */
  double t[3];       /* unit tangent along the limb / seat */
  double b[3];       /* n x t */
  double area;       /* surface area the frame stands for, m^2 */
  /* Matching human node, when a limb surface was given (has_node): */
  int has_node;      /* 1 when h and gap are set */
  double h[3];       /* node on the limb surface, m */
  double gap;        /* signed distance from o to h along n, m (negative: limb inside the shell) */
} hexi_frame;

/* A set of frames for one or more interfaces. */
typedef struct hexi_frameset {
  int nframe;          /* number of frames */
  int capacity;        /* allocated length of frame */
  hexi_frame *frame;   /* frames (nframe) */
  int has_nodes;       /* 1 when every frame has a human node (CSV then has hx,hy,hz,gap_m) */
} hexi_frameset;

/* Make an empty set; append one frame (growing as needed); free. */
void hexi_frameset_init(hexi_frameset *set);
hexi_status hexi_frameset_push(hexi_frameset *set, const hexi_frame *frame, hexi_error *err);
void hexi_frameset_free(hexi_frameset *set);
/* Sum of frame areas, m^2. */
double hexi_frameset_area(const hexi_frameset *set);

#ifdef __cplusplus
}
#endif
#endif
