/* cad_in.h — everything hexi reads from the outside world: meshes exported from
 * CAD (through assimp), contact-frame CSV files. Converts to SI units on the way
 * in and never later. Produces plain data (core.h types); no physics here.
 */
#ifndef HEXI_CAD_IN_H
#define HEXI_CAD_IN_H

#include "core/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mesh files hexi reads (through assimp), by file extension:
 *   STL .stl (ASCII and binary), OBJ .obj, PLY .ply, OFF .off — no unit in the file;
 *   3MF .3mf — <model unit="..."> (default millimeter); glTF .gltf/.glb — metres;
 *   COLLADA .dae — <asset><unit meter="..."> (default 1 m).
 * Node transforms are applied (COLLADA's up_axis is not: coordinates stay those
 * of the CAD model). See docs/meshes.md. */

/* How to read a mesh file. Zero-initialised means: the format's own unit (mm for
 * STL/OBJ/PLY/OFF, which carry none), all parts merged. New fields go at the end
 * (callers initialise the first two positionally). */
typedef struct cadin_mesh_options {
  const char *unit; /* "mm", "cm", "m" or "in" to override the file's unit; NULL: the format's own */
  const char *part; /* name of the one part to keep (exact, else case-insensitive); NULL: merge all parts (with a note) */
  int refuse_implausible; /* 1: implausible extents (see CADIN_EXTENT_MIN/MAX) are bad input (HEXI_EINPUT) instead of
                           * a warning; for commands that would sample a mis-scaled mesh */
} cadin_mesh_options;

/* A body interface (cuff, strap, seat, shell) measures between these across its
 * largest bounding-box extent; outside, the unit is probably wrong and the loader
 * warns with the unit that would fit. 3 m is more than any part worn on a body
 * (a whole-leg shell is about 1 m); 5 mm is less than any strap or pad. */
#define CADIN_EXTENT_MIN 0.005 /* m */
#define CADIN_EXTENT_MAX 3.0   /* m */
/* Size the suggested unit aims at: a typical cuff or seat, m. */
#define CADIN_EXTENT_TYPICAL 0.25

/* What the loader did with a file, for mesh-info and tests. */
typedef struct cadin_mesh_report {
  char format[16];        /* "STL", "OBJ", "PLY", "OFF", "3MF", "glTF" or "COLLADA" */
  char unit_from[16];     /* where the unit came from: "option", "file" or "default" */
  int npart_file;         /* parts in the file, before --part selects one */
  int ncorner;            /* triangle corners read (3 per triangle), before welding */
  int nrepeated;          /* triangles dropped because a vertex repeats after welding */
  int nzero_area;         /* triangles dropped because their area is numerically zero */
  int nskipped;           /* points and line segments in the file, skipped */
  double extent_max;      /* largest bounding-box extent of the result, m */
  int implausible;        /* 1 when extent_max is outside [CADIN_EXTENT_MIN, CADIN_EXTENT_MAX] (a warning was printed) */
  char suggest_unit[16];  /* when implausible: the --unit that would make it plausible, "" when none does */
} cadin_mesh_report;

/* Metres per unit for "mm", "cm", "m", "in"; returns 0 for an unknown name. */
double cadin_unit_scale(const char *unit);

/* The formats cadin_mesh_load reads, as one line for messages and --help. */
const char *cadin_mesh_formats(void);

/* Read a mesh file into *mesh: metres (converted once, here), node transforms
 * applied, vertices welded by exact position (facet normals do not matter),
 * triangles with a repeated vertex or zero area dropped (with a note), named parts
 * in mesh->part_name / tri_part (or only opt->part), mesh->unit and unit_scale
 * set to the unit the coordinates were read in. opt may be NULL. Warns when the
 * extents are implausible for a body interface (fails when opt->refuse_implausible).
 * Errors (HEXI_EINPUT, message naming the file and part): missing or unreadable
 * file, unknown format, unreadable content, unknown part, no triangles, NaN or
 * infinite coordinates, implausible extents when refused. On failure *mesh is NULL. */
hexi_status cadin_mesh_load(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh, hexi_error *err);

/* cadin_mesh_load that also says what it did in *report (may be NULL). */
hexi_status cadin_mesh_load_report(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh,
                                   cadin_mesh_report *report, hexi_error *err);

/* Read a frames CSV as written by `hexi frames` (header name,line,node,angle_deg,
 * ox..bz,area_m2 and optionally hx,hy,hz,gap_m; extra columns are ignored) into
 * an initialised set. Errors name the file, line and column. */
hexi_status cadin_frames_read_csv(const char *path, hexi_frameset *set, hexi_error *err);

#ifdef __cplusplus
}
#endif
#endif
