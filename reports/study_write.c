/* Writers of hexi id and hexi run: OpenSim's ID .sto, and the per-frame results of a study
 * (joint moments, muscles, reactions) in CSV and JSON, plus its summary (docs/study.md).
 * Every number carries its unit: CSV column names end in _N, _Nm, _s; JSON has units. */
#include "reports/reports.h"
#include "reports/contact_private.h"
#include "reports/json_private.h"
#include "study/study.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void report_id_sto_header(FILE *fp, const body_model *m, int nrow) {
  fprintf(fp, "Inverse Dynamics Generalized Forces\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=no\nendheader\ntime", nrow,
          m->ncoord + 1);
  for (int c = 0; c < m->ncoord; c++)
    fprintf(fp, "\t%s_%s", m->coord_name[c], m->coord_motion[c] == BODY_TRANSLATIONAL ? "force" : "moment");
  fprintf(fp, "\n");
}

void report_id_sto_row(FILE *fp, double time, int ncoord, const double *tau) {
  fprintf(fp, "%.8f", time);
  for (int c = 0; c < ncoord; c++) fprintf(fp, "\t%.10g", tau[c]);
  fprintf(fp, "\n");
}

#define RESIDUAL_UNIT "N for force rows, N m for moment rows (max |C f - d| over all rows)"

static int translational(const body_model *m, int c) { return m->coord_motion[c] == BODY_TRANSLATIONAL; }

/* Unit of recruitment unknown i as a column suffix: "N" or "Nm". */
static const char *unknown_unit(const body_eq *eq, int i) {
  int ref = eq->col_ref[i];
  switch (eq->col_type[i]) {
  case BODY_COL_ACTUATOR: return translational(eq->model, ref) ? "N" : "Nm";
  case BODY_COL_RESIDUAL: return ref < 3 ? "N" : "Nm";
  default: return "N";
  }
}

static const char *unknown_type(const body_eq *eq, int i) {
  static const char *names[] = {"muscle", "actuator", "residual", "coupler", "reaction", "extra"};
  return names[eq->col_type[i]];
}

static cJSON *json_head(const study *s) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "study", s->in.name);
  cJSON_AddStringToObject(o, "model", s->model->name);
  return o;
}

/* ------------------------------------------------------------ joint moments */

static int joint_moments_csv(FILE *fp, const study *s) {
  const body_model *m = s->model;
  fprintf(fp, "time_s");
  for (int c = 0; c < m->ncoord; c++)
    fprintf(fp, ",%s_%s", m->coord_name[c], translational(m, c) ? "force_N" : "moment_Nm");
  fprintf(fp, ",equation_residual_N_Nm\n");
  for (int f = 0; f < s->nframe; f++) {
    fprintf(fp, "%.8f", s->time[f]);
    for (int c = 0; c < m->ncoord; c++) fprintf(fp, ",%.10g", s->tau[(size_t)f * (size_t)m->ncoord + (size_t)c]);
    fprintf(fp, ",%.6g\n", s->net_residual[f]);
  }
  return 0;
}

static int joint_moments_json(FILE *fp, const study *s) {
  const body_model *m = s->model;
  cJSON *o = json_head(s), *units = cJSON_AddObjectToObject(o, "units"), *coords = cJSON_AddArrayToObject(o, "coordinates"),
        *frames = cJSON_AddArrayToObject(o, "frames");
  cJSON_AddStringToObject(units, "time_s", "s");
  cJSON_AddStringToObject(units, "generalized_force", "per coordinate: N m (rotational) or N (translational)");
  cJSON_AddStringToObject(units, "equation_residual", RESIDUAL_UNIT);
  for (int c = 0; c < m->ncoord; c++) {
    cJSON *e = cJSON_CreateObject();
    char column[200];
    snprintf(column, sizeof column, "%s_%s", m->coord_name[c], translational(m, c) ? "force" : "moment");
    cJSON_AddStringToObject(e, "name", m->coord_name[c]);
    cJSON_AddStringToObject(e, "column", column);
    cJSON_AddStringToObject(e, "unit", translational(m, c) ? "N" : "N m");
    cJSON_AddItemToArray(coords, e);
  }
  for (int f = 0; f < s->nframe; f++) {
    cJSON *e = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "time_s", s->time[f]);
    cJSON_AddItemToObject(e, "generalized_force", cJSON_CreateDoubleArray(s->tau + (size_t)f * (size_t)m->ncoord, m->ncoord));
    cJSON_AddNumberToObject(e, "equation_residual", s->net_residual[f]);
    cJSON_AddItemToArray(frames, e);
  }
  return report_put_json(fp, o);
}

/* ------------------------------------------------------------ muscles */

static int is_recruited(const body_eq *eq, int i) { return eq->col_kind[i] == BODY_UNILATERAL; }

static int muscles_csv(FILE *fp, const study *s) {
  const body_eq *eq = s->eq;
  fprintf(fp, "time_s,status,method,fallback,iterations,objective,kkt_primal,kkt_stationarity,kkt_complementarity,"
              "equation_residual_N_Nm");
  for (int i = 0; i < eq->n; i++)
    if (is_recruited(eq, i)) fprintf(fp, ",%s_%s", eq->col_name[i], unknown_unit(eq, i));
  for (int i = 0; i < eq->n; i++)
    if (is_recruited(eq, i)) fprintf(fp, ",%s_activation", eq->col_name[i]);
  fprintf(fp, "\n");
  for (int f = 0; f < s->nframe; f++) {
    const double *kkt = s->kkt + 3 * f, *force = s->force + (size_t)f * (size_t)s->neq_unknown,
                 *act = s->activation + (size_t)f * (size_t)s->neq_unknown;
    fprintf(fp, "%.8f,%s,%s,%d,%d,%.10g,%.3g,%.3g,%.3g,%.6g", s->time[f], solver_status_name(s->status[f]),
            solver_method_name(s->method[f]), s->fallback[f], s->iterations[f], s->objective[f], kkt[0], kkt[1], kkt[2],
            s->eq_residual[f]);
    for (int i = 0; i < eq->n; i++)
      if (is_recruited(eq, i)) fprintf(fp, ",%.10g", force[i]);
    for (int i = 0; i < eq->n; i++)
      if (is_recruited(eq, i)) fprintf(fp, ",%.10g", act[i]);
    fprintf(fp, "\n");
  }
  return 0;
}

static int muscles_json(FILE *fp, const study *s) {
  const body_eq *eq = s->eq;
  cJSON *o = json_head(s), *units = cJSON_AddObjectToObject(o, "units"), *unknowns = cJSON_AddArrayToObject(o, "unknowns"),
        *frames = cJSON_AddArrayToObject(o, "frames");
  cJSON_AddStringToObject(o, "criterion", s->in.criterion);
  cJSON_AddStringToObject(o, "solver", s->in.solver);
  cJSON_AddStringToObject(units, "time_s", "s");
  cJSON_AddStringToObject(units, "force", "per unknown: see unknowns[].unit");
  cJSON_AddStringToObject(units, "activation", "force / strength, dimensionless");
  cJSON_AddStringToObject(units, "equation_residual", RESIDUAL_UNIT);
  int nrec = 0;
  for (int i = 0; i < eq->n; i++) {
    if (!is_recruited(eq, i)) continue;
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", eq->col_name[i]);
    cJSON_AddStringToObject(e, "type", unknown_type(eq, i));
    cJSON_AddStringToObject(e, "unit", strcmp(unknown_unit(eq, i), "N") ? "N m" : "N");
    cJSON_AddNumberToObject(e, "strength", eq->col_strength[i]);
    cJSON_AddItemToArray(unknowns, e);
    nrec++;
  }
  double *fv = malloc(((size_t)nrec + 1) * sizeof *fv), *av = malloc(((size_t)nrec + 1) * sizeof *av);
  if (!fv || !av) {
    free(fv);
    free(av);
    cJSON_Delete(o);
    return -1;
  }
  for (int f = 0; f < s->nframe; f++) {
    const double *force = s->force + (size_t)f * (size_t)s->neq_unknown, *act = s->activation + (size_t)f * (size_t)s->neq_unknown;
    int k = 0;
    for (int i = 0; i < eq->n; i++)
      if (is_recruited(eq, i)) {
        fv[k] = force[i];
        av[k++] = act[i];
      }
    cJSON *e = cJSON_CreateObject(), *kkt = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "time_s", s->time[f]);
    cJSON_AddStringToObject(e, "status", solver_status_name(s->status[f]));
    cJSON_AddStringToObject(e, "method", solver_method_name(s->method[f]));
    cJSON_AddBoolToObject(e, "fallback", s->fallback[f]);
    cJSON_AddNumberToObject(e, "iterations", s->iterations[f]);
    cJSON_AddNumberToObject(e, "objective", s->objective[f]);
    cJSON_AddNumberToObject(kkt, "primal", s->kkt[3 * f]);
    cJSON_AddNumberToObject(kkt, "stationarity", s->kkt[3 * f + 1]);
    cJSON_AddNumberToObject(kkt, "complementarity", s->kkt[3 * f + 2]);
    cJSON_AddItemToObject(e, "kkt", kkt);
    cJSON_AddNumberToObject(e, "equation_residual", s->eq_residual[f]);
    cJSON_AddItemToObject(e, "force", cJSON_CreateDoubleArray(fv, nrec));
    cJSON_AddItemToObject(e, "activation", cJSON_CreateDoubleArray(av, nrec));
    cJSON_AddItemToArray(frames, e);
  }
  free(fv);
  free(av);
  return report_put_json(fp, o);
}

/* ------------------------------------------------------------ reactions */

static int has_reaction(const study *s, int j) { return s->eq->joint_nmobile[j] < 6; }

static int reactions_csv(FILE *fp, const study *s) {
  const body_model *m = s->model;
  static const char *comp[] = {"fx_N", "fy_N", "fz_N", "mx_Nm", "my_Nm", "mz_Nm"};
  fprintf(fp, "time_s");
  for (int j = 0; j < m->njoint; j++) {
    if (!has_reaction(s, j)) continue;
    for (int c = 0; c < 6; c++) fprintf(fp, ",%s_%s", m->joint_name[j], comp[c]);
    if (s->joint_tibia[j] >= 0)
      fprintf(fp, ",%s_tibia_compression_N,%s_net_tibia_compression_N", m->joint_name[j], m->joint_name[j]);
  }
  int na = s->exo ? s->exo->nattach : 0;
  for (int k = 0; k < na; k++)
    for (int c = 0; c < 6; c++) fprintf(fp, ",%s_%s", s->exo->attach_name[k], comp[c]);
  fprintf(fp, "\n");
  size_t nj = (size_t)m->njoint;
  for (int f = 0; f < s->nframe; f++) {
    fprintf(fp, "%.8f", s->time[f]);
    for (size_t j = 0; j < nj; j++) {
      if (!has_reaction(s, (int)j)) continue;
      const double *r = s->reaction + 6 * ((size_t)f * nj + j);
      for (int c = 0; c < 6; c++) fprintf(fp, ",%.10g", r[c]);
      if (s->joint_tibia[j] >= 0)
        fprintf(fp, ",%.10g,%.10g", s->compression[(size_t)f * nj + j], s->net_compression[(size_t)f * nj + j]);
    }
    for (int k = 0; k < na; k++)
      for (int c = 0; c < 6; c++) fprintf(fp, ",%.10g", s->attach_reaction[6 * ((size_t)f * (size_t)na + (size_t)k) + (size_t)c]);
    fprintf(fp, "\n");
  }
  return 0;
}

static int reactions_json(FILE *fp, const study *s) {
  const body_model *m = s->model;
  size_t nj = (size_t)m->njoint;
  cJSON *o = json_head(s), *units = cJSON_AddObjectToObject(o, "units"), *frames = cJSON_AddArrayToObject(o, "frames");
  cJSON_AddStringToObject(units, "time_s", "s");
  cJSON_AddStringToObject(units, "force_N", "N, the parent on the child through the joint's reactions, ground axes");
  cJSON_AddStringToObject(units, "moment_Nm", "N m about the joint's child-frame origin, ground axes");
  cJSON_AddStringToObject(units, "tibia_compression_N", "N along the tibia (body y), positive pressing the bones together");
  cJSON_AddStringToObject(units, "net_tibia_compression_N", "N, the same for the net joint load (muscles not included)");
  cJSON_AddStringToObject(units, "attachments", "force_N (N) and moment_Nm (N m about the exoskeleton frame's origin) "
                                                "that the human exerts on the exoskeleton, ground axes");
  for (int f = 0; f < s->nframe; f++) {
    cJSON *e = cJSON_CreateObject(), *joints = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "time_s", s->time[f]);
    for (size_t j = 0; j < nj; j++) {
      if (!has_reaction(s, (int)j)) continue;
      const double *r = s->reaction + 6 * ((size_t)f * nj + j);
      cJSON *x = cJSON_AddObjectToObject(joints, m->joint_name[j]);
      cJSON_AddItemToObject(x, "force_N", cJSON_CreateDoubleArray(r, 3));
      cJSON_AddItemToObject(x, "moment_Nm", cJSON_CreateDoubleArray(r + 3, 3));
      if (s->joint_tibia[j] >= 0) {
        cJSON_AddNumberToObject(x, "tibia_compression_N", s->compression[(size_t)f * nj + j]);
        cJSON_AddNumberToObject(x, "net_tibia_compression_N", s->net_compression[(size_t)f * nj + j]);
      }
    }
    cJSON_AddItemToObject(e, "joints", joints);
    if (s->exo) {
      cJSON *att = cJSON_AddObjectToObject(e, "attachments");
      for (int k = 0; k < s->exo->nattach; k++) {
        const double *r = s->attach_reaction + 6 * ((size_t)f * (size_t)s->exo->nattach + (size_t)k);
        cJSON *x = cJSON_AddObjectToObject(att, s->exo->attach_name[k]);
        cJSON_AddItemToObject(x, "force_N", cJSON_CreateDoubleArray(r, 3));
        cJSON_AddItemToObject(x, "moment_Nm", cJSON_CreateDoubleArray(r + 3, 3));
      }
    }
    cJSON_AddItemToArray(frames, e);
  }
  return report_put_json(fp, o);
}

/* ------------------------------------------------------------ summary */

static int summary_json(FILE *fp, const study *s) {
  const study_inputs *sp = &s->in;
  const body_model *m = s->model;
  cJSON *o = cJSON_CreateObject(), *st = cJSON_AddObjectToObject(o, "study"), *mo = cJSON_AddObjectToObject(o, "model");
  cJSON_AddStringToObject(st, "name", sp->name);
  cJSON_AddStringToObject(st, "file", sp->source);
  cJSON_AddStringToObject(st, "mode", s->mode == STUDY_RUN ? "run" : "id");
  if (s->variants_declared) {
    static const char *kinetics[] = {"contact", "joints", "both"};
    const study_variant *v = &s->variant;
    cJSON *va = cJSON_AddObjectToObject(o, "variant");
    cJSON_AddStringToObject(va, "name", v->name);
    cJSON_AddStringToObject(va, "kinetics", v->ideal ? "ideal assistance" : kinetics[v->kinetics]);
    cJSON_AddStringToObject(va, "placement", v->placement == CADIN_EXO_PRESCRIBED ? "prescribed" : "attached");
    cJSON_AddBoolToObject(va, "dummy_segments", v->dummy_segments);
    cJSON_AddBoolToObject(va, "ideal_assistance", v->ideal);
    cJSON_AddNumberToObject(va, "body_weight_n", s->body_weight_n);
    cJSON_AddNumberToObject(va, "contact_interfaces", s->contact ? s->contact->ninterface : 0);
    cJSON_AddNumberToObject(va, "contact_nodes", s->contact ? s->contact->nnode : 0);
    cJSON_AddNumberToObject(va, "contact_elements", s->contact ? s->contact->nextra : 0);
  }
  cJSON_AddStringToObject(mo, "file", sp->model_path);
  cJSON_AddStringToObject(mo, "name", m->name);
  cJSON_AddNumberToObject(mo, "bodies", m->nbody - 1);
  cJSON_AddNumberToObject(mo, "coordinates", m->ncoord);
  cJSON_AddNumberToObject(mo, "muscles", m->nmuscle);
  cJSON_AddNumberToObject(mo, "mass_kg", body_model_total_mass(m)); /* with the exoskeleton's segments */
  if (s->scaled) {
    const body_scale_report *r = &s->scale;
    cJSON *sub = cJSON_AddObjectToObject(o, "subject"), *sc = cJSON_AddObjectToObject(sub, "scaling");
    cJSON_AddNumberToObject(sub, "height_m", sp->height_m);
    cJSON_AddNumberToObject(sub, "mass_kg", sp->mass_kg);
    cJSON_AddNumberToObject(sub, "fat_fraction", r->fat_fraction);
    cJSON_AddBoolToObject(sub, "fat_from_bmi", r->fat_from_bmi);
    cJSON_AddNumberToObject(sub, "bmi_kg_m2", r->bmi);
    cJSON_AddStringToObject(sub, "sex", sp->female ? "female" : "male");
    cJSON_AddNumberToObject(sc, "length_factor", r->length_factor);
    cJSON_AddNumberToObject(sc, "mass_factor", r->mass_factor);
    cJSON_AddNumberToObject(sc, "inertia_factor", r->inertia_factor);
    cJSON_AddNumberToObject(sc, "strength_factor", r->strength_factor);
    cJSON_AddNumberToObject(sc, "reference_height_m", r->ref_height_m);
    cJSON_AddNumberToObject(sc, "reference_mass_kg", r->ref_mass_kg);
    cJSON_AddNumberToObject(sc, "reference_fat_fraction", r->ref_fat_fraction);
    cJSON_AddNumberToObject(sc, "scaled_mass_kg", r->scaled_mass_kg);
  } else {
    cJSON_AddNullToObject(o, "subject");
  }
  cJSON *fr = cJSON_AddObjectToObject(o, "frames");
  cJSON_AddNumberToObject(fr, "count", s->nframe);
  cJSON_AddBoolToObject(fr, "static_posture", s->static_posture);
  cJSON_AddStringToObject(fr, "motion", sp->motion);
  cJSON_AddNumberToObject(fr, "first_s", s->time[0]);
  cJSON_AddNumberToObject(fr, "last_s", s->time[s->nframe - 1]);
  cJSON_AddNumberToObject(fr, "lowpass_hz", s->lowpass_hz);
  cJSON *ld = cJSON_AddObjectToObject(o, "loads"), *list = cJSON_AddArrayToObject(ld, "study_loads");
  cJSON_AddStringToObject(ld, "external_loads", sp->external_loads);
  cJSON_AddNumberToObject(ld, "external_forces", s->external ? s->external->nforce : 0);
  for (int i = 0; i < s->nfixed; i++) {
    const body_fixed_load *l = &s->fixed[i];
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", s->fixed_info[i].name);
    cJSON_AddStringToObject(e, "body", s->fixed_info[i].body);
    cJSON_AddStringToObject(e, "type", l->point_mass ? "point_mass" : "force");
    if (l->point_mass) cJSON_AddNumberToObject(e, "mass_kg", l->mass);
    else {
      cJSON_AddItemToObject(e, "force_N", cJSON_CreateDoubleArray(l->force, 3));
      cJSON_AddItemToObject(e, "torque_Nm", cJSON_CreateDoubleArray(l->torque, 3));
      cJSON_AddStringToObject(e, "frame", l->in_ground ? "ground" : "body");
    }
    cJSON_AddItemToObject(e, "point_m", cJSON_CreateDoubleArray(l->point, 3));
    cJSON_AddItemToArray(list, e);
  }
  cJSON *id = cJSON_AddObjectToObject(o, "inverse_dynamics");
  cJSON_AddNumberToObject(id, "worst_equation_residual", s->worst_net_residual);
  cJSON_AddStringToObject(id, "equation_residual_unit", RESIDUAL_UNIT);
  if (s->mode == STUDY_RUN) {
    cJSON *rc = cJSON_AddObjectToObject(o, "recruitment"), *stat = cJSON_AddObjectToObject(rc, "statuses");
    cJSON_AddStringToObject(rc, "solver", sp->solver);
    cJSON_AddStringToObject(rc, "criterion", sp->criterion);
    cJSON_AddNumberToObject(rc, "actuator_strength_Nm", sp->actuator_strength);
    cJSON_AddNumberToObject(rc, "residual_force_N", sp->residual_force);
    cJSON_AddNumberToObject(rc, "residual_moment_Nm", sp->residual_moment);
    cJSON_AddNumberToObject(rc, "unknowns", s->neq_unknown);
    cJSON_AddNumberToObject(rc, "equations", s->eq->m);
    static const solver_status all[] = {SOLVER_OPTIMAL, SOLVER_INFEASIBLE, SOLVER_MAX_ITER, SOLVER_ERROR};
    for (int k = 0; k < 4; k++) {
      int count = 0;
      for (int f = 0; f < s->nframe; f++) count += s->status[f] == (int)all[k];
      cJSON_AddNumberToObject(stat, solver_status_name(all[k]), count);
    }
    double kkt[3] = {0, 0, 0};
    for (int f = 0; f < s->nframe; f++)
      for (int k = 0; k < 3; k++) kkt[k] = fmax(kkt[k], s->kkt[3 * f + k]);
    cJSON *wk = cJSON_AddObjectToObject(rc, "worst_kkt");
    cJSON_AddNumberToObject(wk, "primal", kkt[0]);
    cJSON_AddNumberToObject(wk, "stationarity", kkt[1]);
    cJSON_AddNumberToObject(wk, "complementarity", kkt[2]);
    cJSON_AddNumberToObject(rc, "fallbacks", s->nfallback);
    cJSON_AddNumberToObject(rc, "not_optimal", s->nnot_optimal);
    cJSON *we = cJSON_AddObjectToObject(rc, "worst_equation_residual");
    cJSON_AddNumberToObject(we, "value", s->worst_eq_residual);
    cJSON_AddStringToObject(we, "unit", RESIDUAL_UNIT);
    cJSON_AddNumberToObject(we, "time_s", s->worst_eq_frame >= 0 ? s->time[s->worst_eq_frame] : 0.0);
  }
  if (s->exo) {
    cJSON *x = cJSON_AddObjectToObject(o, "exoskeleton"), *att = cJSON_AddArrayToObject(x, "attachments");
    cJSON_AddStringToObject(x, "file", sp->exo_file);
    cJSON_AddStringToObject(x, "name", sp->exo_name);
    cJSON_AddStringToObject(x, "placement", sp->exo_prescribed ? "prescribed" : "attached");
    cJSON_AddStringToObject(x, "motion", sp->exo_motion);
    cJSON_AddNumberToObject(x, "segments", s->exo->nsegment);
    double exo_mass = 0.0;
    for (int k = 0; k < s->exo->nsegment; k++) exo_mass += m->body_mass[s->exo->segment_body[k]];
    cJSON_AddNumberToObject(x, "mass_kg", exo_mass);
    cJSON_AddNumberToObject(x, "coordinates", s->exo->ncoord);
    cJSON_AddNumberToObject(x, "cables", s->exo->ncable);
    for (int k = 0; k < s->exo->nattach; k++) cJSON_AddItemToArray(att, cJSON_CreateString(s->exo->attach_name[k]));
    cJSON *fit = cJSON_AddObjectToObject(x, "fit");
    cJSON_AddNumberToObject(fit, "placements", s->nplaced);
    cJSON_AddNumberToObject(fit, "max_translation_misfit_m", s->fit.max_translation_m);
    cJSON_AddNumberToObject(fit, "max_rotation_misfit_rad", s->fit.max_rotation_rad);
    cJSON_AddNumberToObject(fit, "max_iterations", s->fit.iterations);
    if (s->fit.worst_attach >= 0) cJSON_AddStringToObject(fit, "worst_attachment", s->exo->attach_name[s->fit.worst_attach]);
    else cJSON_AddNullToObject(fit, "worst_attachment");
  } else {
    cJSON_AddNullToObject(o, "exoskeleton");
  }
  return report_put_json(fp, o);
}

/* ------------------------------------------------------------ the coordinates run */

/* OpenSim's motion layout (readable by OpenSim, and by hexi as a motion or an exoskeleton motion):
 * every coordinate as run — the human's filtered, the exoskeleton's as placed — rotational ones in
 * degrees, translational in m. */
static int coordinates_mot(FILE *fp, const study *s) {
  const body_model *m = s->model;
  size_t nc = (size_t)m->ncoord;
  fprintf(fp, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=yes\nendheader\ntime", s->in.name, s->nframe,
          m->ncoord + 1);
  for (int c = 0; c < m->ncoord; c++) fprintf(fp, "\t%s", m->coord_name[c]);
  fputc('\n', fp);
  for (int f = 0; f < s->nframe; f++) {
    fprintf(fp, "%.8f", s->time[f]);
    for (size_t c = 0; c < nc; c++)
      fprintf(fp, "\t%.10g", s->q[(size_t)f * nc + c] * (translational(m, (int)c) ? 1.0 : 1.0 / HEXI_DEG));
    fputc('\n', fp);
  }
  return ferror(fp) ? -1 : 0;
}

/* ------------------------------------------------------------ net joint loads, body positions */

static int sto(FILE *fp, const study *s) {
  report_id_sto_header(fp, s->model, s->nframe);
  for (int f = 0; f < s->nframe; f++)
    report_id_sto_row(fp, s->time[f], s->model->ncoord, s->tau + (size_t)f * (size_t)s->model->ncoord);
  return 0;
}

/* Every joint's net load (parent on child, ground axes, about the child-frame origin) and the
 * tibia compression of it. */
static int joint_loads_csv(FILE *fp, const study *s) {
  const body_model *m = s->model;
  static const char *comp[] = {"fx", "fy", "fz", "mx", "my", "mz"};
  size_t nj = (size_t)m->njoint;
  fprintf(fp, "time_s");
  for (int j = 0; j < m->njoint; j++) {
    for (int c = 0; c < 6; c++) fprintf(fp, ",%s_%s_%s", m->joint_name[j], comp[c], c < 3 ? "N" : "Nm");
    if (s->joint_tibia[j] >= 0) fprintf(fp, ",%s_tibia_compression_N", m->joint_name[j]);
  }
  fprintf(fp, "\n");
  for (int f = 0; f < s->nframe; f++) {
    fprintf(fp, "%.8f", s->time[f]);
    for (size_t j = 0; j < nj; j++) {
      const double *W = s->net_joint_load + 6 * ((size_t)f * nj + j);
      for (int c = 0; c < 6; c++) fprintf(fp, ",%.10g", W[c]);
      if (s->joint_tibia[j] >= 0) fprintf(fp, ",%.10g", s->net_compression[(size_t)f * nj + j]);
    }
    fprintf(fp, "\n");
  }
  return 0;
}

/* Every body's origin and mass centre, then the whole body's mass centre (ground axes, m). */
static int bodies_csv(FILE *fp, const study *s) {
  const body_model *m = s->model;
  size_t nb = (size_t)m->nbody;
  fprintf(fp, "time_s");
  for (int b = 1; b < m->nbody; b++) {
    const char *n = m->body_name[b];
    fprintf(fp, ",%s_x_m,%s_y_m,%s_z_m,%s_com_x_m,%s_com_y_m,%s_com_z_m", n, n, n, n, n, n);
  }
  fprintf(fp, ",body_com_x_m,body_com_y_m,body_com_z_m\n");
  for (int f = 0; f < s->nframe; f++) {
    double mass = 0, com[3] = {0, 0, 0};
    fprintf(fp, "%.8f", s->time[f]);
    for (size_t b = 1; b < nb; b++) {
      const double *o = s->body_origin + 3 * (nb * (size_t)f + b), *c = s->body_com + 3 * (nb * (size_t)f + b);
      fprintf(fp, ",%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", o[0], o[1], o[2], c[0], c[1], c[2]);
      mass += m->body_mass[b];
      for (int k = 0; k < 3; k++) com[k] += m->body_mass[b] * c[k];
    }
    for (int k = 0; k < 3; k++) fprintf(fp, ",%.10g", mass > 0 ? com[k] / mass : 0.0);
    fprintf(fp, "\n");
  }
  return 0;
}

/* ------------------------------------------------------------ files */

typedef int (*study_writer)(FILE *fp, const study *s);

static const struct {
  const char *name; /* file name in a study's folder */
  study_writer write;
  int run_only;     /* 1: needs the recruitment; 2: needs contact elements too */
} OUTPUTS[] = {
    [REPORT_ID_STO] = {"inverse_dynamics.sto", sto, 0},
    [REPORT_JOINT_MOMENTS_CSV] = {"joint_moments.csv", joint_moments_csv, 0},
    [REPORT_JOINT_MOMENTS_JSON] = {"joint_moments.json", joint_moments_json, 0},
    [REPORT_MUSCLES_CSV] = {"muscles.csv", muscles_csv, 1},
    [REPORT_MUSCLES_JSON] = {"muscles.json", muscles_json, 1},
    [REPORT_REACTIONS_CSV] = {"reactions.csv", reactions_csv, 1},
    [REPORT_REACTIONS_JSON] = {"reactions.json", reactions_json, 1},
    [REPORT_SUMMARY_JSON] = {"summary.json", summary_json, 0},
    [REPORT_JOINT_LOADS_CSV] = {"joint_loads.csv", joint_loads_csv, 0},
    [REPORT_BODIES_CSV] = {"bodies.csv", bodies_csv, 0},
    [REPORT_COORDINATES_MOT] = {"coordinates.mot", coordinates_mot, 0},
    [REPORT_INTERFACES_CSV] = {"interfaces.csv", report_interfaces_csv, 2},
    [REPORT_INTERFACES_JSON] = {"interfaces.json", report_interfaces_json, 2},
    [REPORT_CONTACT_NODES_CSV] = {"contact_nodes.csv", report_contact_nodes_csv, 2},
};
enum { NOUTPUT = (int)(sizeof OUTPUTS / sizeof OUTPUTS[0]) };

hexi_status report_study_outputs(const study *s, int n, const report_study_output *what, const char *const *path,
                                 hexi_error *err) {
  hexi_outfile out[NOUTPUT];
  int open = 0;
  hexi_status st = n > NOUTPUT ? hexi_fail(err, HEXI_EINPUT, "%d outputs asked; at most %d", n, NOUTPUT) : HEXI_OK;
  for (int i = 0; i < n && !st; i++) {
    if ((int)what[i] < 0 || (int)what[i] >= NOUTPUT)
      st = hexi_fail(err, HEXI_EINPUT, "%s: no such study output (%d)", path[i], (int)what[i]);
    else if (OUTPUTS[what[i]].run_only && s->mode != STUDY_RUN)
      st = hexi_fail(err, HEXI_EINPUT, "%s: %s needs the recruitment (a run, or hexi id --muscles)", path[i],
                     OUTPUTS[what[i]].name);
    else if (OUTPUTS[what[i]].run_only == 2 && !s->contact)
      st = hexi_fail(err, HEXI_EINPUT, "%s: %s needs contact elements (interfaces or ground zones)", path[i],
                     OUTPUTS[what[i]].name);
  }
  hexi_outfile_batch_begin(); /* no file is replaced unless every one was written without error */
  for (int i = 0; i < n && !st; i++) {
    if ((st = hexi_outfile_open(&out[i], path[i], err))) break;
    open++;
    if (OUTPUTS[what[i]].write(out[i].fp, s)) st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory writing it", path[i]);
  }
  for (int i = 0; i < open; i++) {
    if (st) hexi_outfile_abort(&out[i]);
    else st = hexi_outfile_commit(&out[i], err);
  }
  return hexi_outfile_batch_end(st, err);
}

hexi_status report_study_write(const study *s, const char *dir, hexi_error *err) {
  static const report_study_output all[] = {REPORT_ID_STO,       REPORT_JOINT_MOMENTS_CSV, REPORT_JOINT_MOMENTS_JSON,
                                            REPORT_MUSCLES_CSV,  REPORT_MUSCLES_JSON,      REPORT_REACTIONS_CSV,
                                            REPORT_REACTIONS_JSON, REPORT_SUMMARY_JSON,    REPORT_COORDINATES_MOT,
                                            REPORT_INTERFACES_CSV,
                                            REPORT_INTERFACES_JSON, REPORT_CONTACT_NODES_CSV};
  enum { NALL = (int)(sizeof all / sizeof all[0]) };
  char paths[NALL][4096];
  const char *path[NALL];
  report_study_output what[NALL];
  int n = 0;
  hexi_status st = hexi_mkdir_p(dir, err);
  for (int i = 0; i < NALL && !st; i++) {
    if (OUTPUTS[all[i]].run_only && s->mode != STUDY_RUN) continue;
    if (OUTPUTS[all[i]].run_only == 2 && !s->contact) continue;
    if (snprintf(paths[n], sizeof paths[n], "%s/%s", dir, OUTPUTS[all[i]].name) >= (int)sizeof paths[n])
      st = hexi_fail(err, HEXI_EINPUT, "%s: the folder's path is too long", dir);
    path[n] = paths[n];
    what[n++] = all[i];
  }
  if (!st) st = report_study_outputs(s, n, what, path, err);
  if (!st)
    hexi_note("%s: %s of %d frame%s written", dir,
              s->mode == STUDY_RUN ? "inverse dynamics, muscles, reactions" : "inverse dynamics", s->nframe,
              s->nframe == 1 ? "" : "s");
  return st;
}
