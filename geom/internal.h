/* internal.h — private to geom: constants and small helpers shared by the samplers. */
#ifndef HEXI_GEOM_INTERNAL_H
#define HEXI_GEOM_INTERNAL_H

#include "geom/geom.h"

#define GEOM_PI 3.14159265358979323846
#define GEOM_DEG (GEOM_PI / 180.0)
/* Relative rounding allowance: a count taken from a ratio (lines in 360 deg, rows
 * in a length) that is within this of an integer is that integer, and a vector
 * whose projection keeps less than this fraction of its length is parallel. */
#define GEOM_REL_EPS 1e-9

/* Unit vector perpendicular to a (unit): the one of +x, +y, +z projected off a
 * that is longest, normalised. */
void geom_perpendicular(const double a[3], double out[3]);

/* Complete a contact frame from its unit normal n and a direction hint along
 * which t should point: t = hint projected on the plane normal to n, b = n x t,
 * re-orthonormalised in double. Returns 0 when hint is (nearly) parallel to n. */
int geom_frame_axes(hexi_frame *f, const double n[3], const double hint[3]);

/* Write "<prefix>_<a><i>_<b><j>" into name (size HEXI frame name), fast (no printf):
 * sampling names hundreds of thousands of frames. */
void geom_frame_name(char *name, size_t size, const char *prefix, char a, int i, char b, int j);

/* Kasa circle fit of the mesh's vertices seen along unit d: a point on the
 * fitted axis (in the plane of the vertices' mean) and the radius. 0 on failure. */
int geom_circle_fit(const hexi_mesh *m, const double d[3], double centre[3], double *radius);

/* Range of the vertices' coordinates along the axis, m from axis->p. */
void geom_axis_extent(const hexi_mesh *m, const geom_axis *axis, double *lo, double *hi);

/* Large arrays (normals, frames): malloc'd memory that the kernel is asked to
 * back with transparent huge pages. On virtual machines a first touch of a 4 KiB
 * page can cost ~20 us, which dominated building a scene; free with free(). */
void *geom_big_alloc(size_t size);
void geom_big_advise(void *ptr, size_t size);

/* Make room for at least n frames in set (no change to nframe). */
hexi_status geom_frameset_reserve(hexi_frameset *set, int n, hexi_error *err);

#endif
