/* exo_private.h — helpers shared by the exoskeleton readers (exo*.c). Private to cad_in. */
#ifndef HEXI_CADIN_EXO_PRIVATE_H
#define HEXI_CADIN_EXO_PRIVATE_H

#include "cad_in/cad_in.h"

/* Identity pose. */
void cadin_pose_identity(cadin_pose *pose);

/* c = a * b: a point in b's child frame, mapped by b then by a (c may alias a or b). */
void cadin_pose_compose(const cadin_pose *a, const cadin_pose *b, cadin_pose *c);
/* out = R I R^T: an inertia given in a frame rotated by R, in the outer frame's axes. */
void cadin_inertia_rotate(const double R[9], const double I[9], double out[9]);
/* Eigenvalues of a symmetric 3x3 matrix, ascending. */
void cadin_sym3_eigenvalues(const double A[9], double ev[3]);
/* Largest deviation of R from a proper rotation: max |R R^T - I| entry, or more
 * when det R <= 0. */
double cadin_rotation_error(const double R[9]);
/* A rotation read from a file may deviate from orthonormal by this much
 * (exporters print 6 or more digits). */
#define CADIN_ROTATION_TOL 1e-4
/* Grow a zero-filled array of elem-sized items to at least need (capacity *cap). */
hexi_status cadin_exo_grow(void **array, int *cap, int need, size_t elem, hexi_error *err);

#endif
