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

/* How to read a mesh file. Zero-initialised means: the format's own unit (mm for
 * STL/OBJ/PLY/OFF, which carry none), all parts merged. */
typedef struct cadin_mesh_options {
  const char *unit; /* "mm", "cm", "m" or "in" to override the file's unit; NULL: the format's own */
  const char *part; /* name of the one part to keep; NULL: merge all parts (with a note) */
} cadin_mesh_options;

/* Metres per unit for "mm", "cm", "m", "in"; returns 0 for an unknown name. */
double cadin_unit_scale(const char *unit);

/* Read a mesh file into *mesh (metres, welded vertices, no degenerate triangles).
 * On failure *mesh is NULL and err says what is wrong with which file. */
hexi_status cadin_mesh_load(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh, hexi_error *err);

/* Read a frames CSV as written by `hexi frames` (header name,line,node,angle_deg,
 * ox..bz,area_m2 and optionally hx,hy,hz,gap_m; extra columns are ignored) into
 * an initialised set. Errors name the file, line and column. */
hexi_status cadin_frames_read_csv(const char *path, hexi_frameset *set, hexi_error *err);

#ifdef __cplusplus
}
#endif
#endif
