/* body_internal.h — private to body/: helpers the body's source files share. */
#ifndef HEXI_BODY_INTERNAL_H
#define HEXI_BODY_INTERNAL_H

#include "body/body.h"

/* Net load of every body (dynamics.c): body_force = m a - m g - sum of known forces,
 * body_moment = I alpha + w x I w - known moments about the mass centre (body_dyn). */
void body_net_loads(const body_model *model, const body_kin *kin, body_dyn *dyn, int nload,
                       const body_load *load);

/* d q_other / d q_coord (kinematics.c): 1 for coord itself, the coupler's slope for its
 * dependents, 0 otherwise (and for other < 0). */
double body_coord_rate(const body_model *model, const body_kin *kin, int other, int coord);

/* Compile function src into slot f of m (function.c): func_start[f] must be set; sets
 * func_start[f + 1]. func_data must have room for body_func_data_size(src) numbers there. */
void body_func_compile(body_model *model, int f, const cadin_osim_function *src);
/* Numbers function src needs in func_data (its innermost function's, multipliers folded). */
int body_func_data_size(const cadin_osim_function *src);

#endif
