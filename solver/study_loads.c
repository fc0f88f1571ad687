/* Upper-body loads of a study (point masses, constant forces) as known loads of a frame
 * (solver.h, section "studies"; docs/study.md). */
#include "solver/solver_internal.h"

#include <string.h>

hexi_status solver_study_loads_map(const solver_model *m, const cadin_study *spec, int *load_body, hexi_error *err) {
  for (int i = 0; i < spec->nload; i++) {
    const cadin_study_load *l = &spec->load[i];
    load_body[i] = solver_model_body(m, l->body);
    if (load_body[i] <= SOLVER_GROUND)
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: load '%s': %s '%s'; give a body of model '%s' (e.g. torso)", spec->source,
                       l->line, l->name, load_body[i] == SOLVER_GROUND ? "a load cannot act on the" : "the model has no body",
                       l->body, m->name);
  }
  return HEXI_OK;
}

void solver_study_loads(const solver_model *m, const solver_kin *kin, const solver_dyn *dyn, int nload,
                        const cadin_study_load *load, const int *load_body, solver_load *out) {
  for (int i = 0; i < nload; i++) {
    const cadin_study_load *l = &load[i];
    int b = load_body[i];
    const double *R = kin->body_R + 9 * b;
    solver_load *o = &out[i];
    memset(o, 0, sizeof *o);
    o->body = b;
    hexi_m3_vec(o->point, R, l->point);
    hexi_v3_add(o->point, o->point, kin->body_p + 3 * b);
    if (l->type == CADIN_LOAD_POINT_MASS) {
      double v[3], a[3];
      solver_point_motion(dyn, kin, b, o->point, v, a);
      hexi_v3_sub(o->force, m->gravity, a);
      hexi_v3_scale(o->force, o->force, l->mass);
    } else if (l->in_ground) {
      hexi_v3_copy(o->force, l->force);
      hexi_v3_copy(o->torque, l->torque);
    } else {
      hexi_m3_vec(o->force, R, l->force);
      hexi_m3_vec(o->torque, R, l->torque);
    }
  }
}
