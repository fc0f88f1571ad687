/* reports.h — everything hexi writes for people and for CAD: contact frames as
 * CSV, meshes as STL, and (see the export functions) STEP, IGES, AnyScript,
 * PLY/glTF. Writers only read results; every file is written under a temporary
 * name and renamed into place. */
#ifndef HEXI_REPORTS_H
#define HEXI_REPORTS_H

#include "core/core.h"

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

#ifdef __cplusplus
}
#endif
#endif
