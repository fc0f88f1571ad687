/* The interface outputs of a study with contact elements (docs/contact.md, docs/study.md):
 * interfaces.csv/.json, contact_nodes.csv, and the variants' results.json. */
#include "reports/contact_private.h"
#include "reports/json_private.h"

#include <math.h>
#include <string.h>

static const char *KIND[] = {"cuff", "seat", "plane", "ground"};

/* The case or "" of frame f. */
static const char *case_of(const study *s, int f) { return s->ncase ? s->case_name[f] : ""; }

static void num(FILE *fp, double x) {
  if (isfinite(x)) fprintf(fp, ",%.9g", x);
  else fputs(",", fp);
}

int report_interfaces_csv(FILE *fp, const study *s) {
  const contact_model *c = s->contact;
  static const char *half[4] = {"anterior", "posterior", "medial", "lateral"};
  fputs("time_s,case,interface,kind,fx_N,fy_N,fz_N,mx_Nm,my_Nm,mz_Nm,normal_N,cop_along_m,cop_across_m,"
        "cop_angle_deg,cop_axial_m",
        fp);
  for (int h = 0; h < 4; h++) fprintf(fp, ",%s_normal_N,%s_cop_angle_deg,%s_cop_axial_m", half[h], half[h], half[h]);
  fputs(",peak_pressure_Pa,contact_area_m2,nodes_loaded,max_activation\n", fp);
  for (int f = 0; f < s->nframe; f++)
    for (int i = 0; i < c->ninterface; i++) {
      const contact_iface_result *r = s->iface + (size_t)f * (size_t)c->ninterface + i;
      int cuff = c->iface_kind[i] == CONTACT_CUFF;
      fprintf(fp, "%.9g,%s,%s,%s", s->time[f], case_of(s, f), c->iface_name[i], KIND[c->iface_kind[i]]);
      for (int k = 0; k < 3; k++) num(fp, r->force_local[k]);
      for (int k = 0; k < 3; k++) num(fp, r->moment_local[k]);
      num(fp, r->normal);
      num(fp, cuff ? NAN : r->cop[0]);
      num(fp, cuff ? NAN : r->cop[1]);
      num(fp, cuff ? r->cop[0] : NAN);
      num(fp, cuff ? r->cop[1] : NAN);
      for (int h = 0; h < 4; h++) {
        num(fp, cuff ? r->half_force[h] : NAN);
        num(fp, r->half_cop[h][0]);
        num(fp, r->half_cop[h][1]);
      }
      num(fp, r->peak_pressure);
      num(fp, r->contact_area);
      fprintf(fp, ",%d", r->nloaded);
      num(fp, r->max_activation);
      fputc('\n', fp);
    }
  return ferror(fp) ? -1 : 0;
}

int report_contact_nodes_csv(FILE *fp, const study *s) {
  const contact_model *c = s->contact;
  fputs("time_s,case,node,interface,normal_N,shear_N,pressure_Pa,activation,gap_m,sliding_speed_m_s,strength_N\n", fp);
  for (int f = 0; f < s->nframe; f++)
    for (int k = 0; k < c->nnode; k++) {
      const contact_node_result *r = s->node + (size_t)f * (size_t)c->nnode + k;
      fprintf(fp, "%.9g,%s,%s,%s", s->time[f], case_of(s, f), c->node_name[k], c->iface_name[c->node_iface[k]]);
      num(fp, r->normal);
      num(fp, r->shear);
      num(fp, r->pressure);
      num(fp, r->activation);
      num(fp, r->gap);
      num(fp, r->speed);
      num(fp, r->strength);
      fputc('\n', fp);
    }
  return ferror(fp) ? -1 : 0;
}

/* A number, or null when not finite. */
static cJSON *jnum(double x) { return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull(); }

static cJSON *jvec(const double *x, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; i < n; i++) cJSON_AddItemToArray(a, jnum(x[i]));
  return a;
}

/* The centre of pressure of one result as the interface's kind states it. */
static cJSON *jcop(const contact_model *c, int i, const contact_iface_result *r) {
  cJSON *o = cJSON_CreateObject();
  if (c->iface_kind[i] == CONTACT_CUFF) {
    static const char *half[4] = {"anterior", "posterior", "medial", "lateral"};
    cJSON_AddItemToObject(o, "angle_deg", jnum(r->cop[0]));
    cJSON_AddItemToObject(o, "axial_m", jnum(r->cop[1]));
    for (int h = 0; h < 4; h++) {
      cJSON *x = cJSON_AddObjectToObject(o, half[h]);
      cJSON_AddItemToObject(x, "normal_N", jnum(r->half_force[h]));
      cJSON_AddItemToObject(x, "angle_deg", jnum(r->half_cop[h][0]));
      cJSON_AddItemToObject(x, "axial_m", jnum(r->half_cop[h][1]));
    }
  } else {
    cJSON_AddItemToObject(o, "along_m", jnum(r->cop[0]));
    cJSON_AddItemToObject(o, "across_m", jnum(r->cop[1]));
    cJSON_AddItemToObject(o, "ground_m", jvec(r->cop_ground, 3));
  }
  return o;
}

int report_interfaces_json(FILE *fp, const study *s) {
  const contact_model *c = s->contact;
  const body_model *m = s->model;
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "study", s->in.name);
  cJSON_AddStringToObject(o, "variant", s->variant.name);
  cJSON *u = cJSON_AddObjectToObject(o, "units");
  cJSON_AddStringToObject(u, "force", "N");
  cJSON_AddStringToObject(u, "moment", "N m");
  cJSON_AddStringToObject(u, "pressure", "Pa");
  cJSON_AddStringToObject(u, "length", "m");
  cJSON_AddStringToObject(u, "angle", "deg");
  cJSON *list = cJSON_AddArrayToObject(o, "interfaces");
  for (int i = 0; i < c->ninterface; i++) {
    cJSON *x = cJSON_CreateObject();
    cJSON_AddStringToObject(x, "name", c->iface_name[i]);
    cJSON_AddStringToObject(x, "kind", KIND[c->iface_kind[i]]);
    cJSON_AddStringToObject(x, "segment", c->iface_segment[i] > 0 ? m->body_name[c->iface_segment[i]] : "ground");
    cJSON_AddStringToObject(x, "body", m->body_name[c->iface_body[i]]);
    cJSON_AddNumberToObject(x, "nodes", c->iface_node[i + 1] - c->iface_node[i]);
    cJSON_AddNumberToObject(x, "friction", c->iface_friction[i]);
    cJSON_AddItemToObject(x, "area_m2", jnum(c->iface_area[i]));
    cJSON_AddItemToObject(x, "frame_origin_m", jvec(c->iface_frame + 12 * i, 3));
    cJSON_AddItemToArray(list, x);
  }
  cJSON *frames = cJSON_AddArrayToObject(o, "frames");
  for (int f = 0; f < s->nframe; f++) {
    cJSON *fr = cJSON_CreateObject();
    cJSON_AddNumberToObject(fr, "time_s", s->time[f]);
    if (s->ncase) cJSON_AddStringToObject(fr, "case", s->case_name[f]);
    cJSON *by = cJSON_AddObjectToObject(fr, "interfaces");
    for (int i = 0; i < c->ninterface; i++) {
      const contact_iface_result *r = s->iface + (size_t)f * (size_t)c->ninterface + i;
      cJSON *x = cJSON_AddObjectToObject(by, c->iface_name[i]);
      cJSON_AddItemToObject(x, "force_local_N", jvec(r->force_local, 3));
      cJSON_AddItemToObject(x, "moment_local_Nm", jvec(r->moment_local, 3));
      cJSON_AddItemToObject(x, "normal_N", jnum(r->normal));
      cJSON_AddItemToObject(x, "cop", jcop(c, i, r));
      cJSON_AddItemToObject(x, "peak_pressure_pa", jnum(r->peak_pressure));
      cJSON_AddItemToObject(x, "contact_area_m2", jnum(r->contact_area));
      cJSON_AddNumberToObject(x, "nodes_loaded", r->nloaded);
      cJSON_AddItemToObject(x, "max_activation", jnum(r->max_activation));
    }
    cJSON_AddItemToArray(frames, fr);
  }
  return report_put_json(fp, o);
}

/* ------------------------------------------------------------ results.json */

/* x[f * stride] over the frames: a number for one frame, else an array. */
static cJSON *over_frames(const study *s, const double *x, size_t stride) {
  if (s->nframe == 1) return jnum(x[0]);
  cJSON *a = cJSON_CreateArray();
  for (int f = 0; f < s->nframe; f++) cJSON_AddItemToArray(a, jnum(x[(size_t)f * stride]));
  return a;
}

static cJSON *variant_json(const study *s, double seconds) {
  const body_model *m = s->model;
  const body_eq *eq = s->eq;
  size_t nf = (size_t)s->nframe, nc = (size_t)m->ncoord, n = (size_t)s->neq_unknown;
  cJSON *v = cJSON_CreateObject();
  cJSON_AddItemToObject(v, "bw_share_exo", over_frames(s, s->bw_share_exo, 1));
  cJSON_AddItemToObject(v, "bw_share_residual", over_frames(s, s->bw_share_residual, 1));
  cJSON *list = cJSON_AddArrayToObject(v, "interfaces");
  const contact_model *c = s->contact;
  double peak_res_f = 0, peak_res_m = 0;
  for (size_t f = 0; f < nf; f++) {
    peak_res_f = fmax(peak_res_f, s->residual_force[f]);
    peak_res_m = fmax(peak_res_m, s->residual_moment[f]);
  }
  for (int i = 0; c && i < c->ninterface; i++) {
    cJSON *x = cJSON_CreateObject();
    cJSON_AddStringToObject(x, "name", c->iface_name[i]);
    cJSON_AddStringToObject(x, "kind", KIND[c->iface_kind[i]]);
    cJSON *F = cJSON_CreateArray(), *M = cJSON_CreateArray(), *P = cJSON_CreateArray(), *cop = cJSON_CreateArray();
    for (size_t f = 0; f < nf; f++) {
      const contact_iface_result *r = s->iface + f * (size_t)c->ninterface + (size_t)i;
      cJSON_AddItemToArray(F, jvec(r->force_local, 3));
      cJSON_AddItemToArray(M, jvec(r->moment_local, 3));
      cJSON_AddItemToArray(P, jnum(r->peak_pressure));
      cJSON_AddItemToArray(cop, jcop(c, i, r));
    }
    if (nf == 1) {
      cJSON_AddItemToObject(x, "resultant_force_local", cJSON_DetachItemFromArray(F, 0));
      cJSON_AddItemToObject(x, "resultant_moment_local", cJSON_DetachItemFromArray(M, 0));
      cJSON_AddItemToObject(x, "cop", cJSON_DetachItemFromArray(cop, 0));
      cJSON_AddItemToObject(x, "peak_pressure_pa", cJSON_DetachItemFromArray(P, 0));
      cJSON_Delete(F);
      cJSON_Delete(M);
      cJSON_Delete(cop);
      cJSON_Delete(P);
    } else {
      cJSON_AddItemToObject(x, "resultant_force_local", F);
      cJSON_AddItemToObject(x, "resultant_moment_local", M);
      cJSON_AddItemToObject(x, "cop", cop);
      cJSON_AddItemToObject(x, "peak_pressure_pa", P);
    }
    cJSON_AddItemToArray(list, x);
  }
  cJSON_AddNumberToObject(v, "max_contact_activation", s->max_contact_activation);
  cJSON_AddNumberToObject(v, "max_residual_force_n", peak_res_f);
  cJSON_AddNumberToObject(v, "max_residual_moment_nm", peak_res_m);
  cJSON *jm = cJSON_AddObjectToObject(v, "joint_moments_nm");
  for (size_t k = 0; k < nc; k++)
    if (!isnan(s->recruit_tau[k]) && m->coord_motion[k] != BODY_TRANSLATIONAL)
      cJSON_AddItemToObject(jm, m->coord_name[k], over_frames(s, s->recruit_tau + k, nc));
  cJSON *act = cJSON_AddObjectToObject(v, "muscle_activation");
  for (int mu = 0; mu < eq->nmuscle; mu++)
    cJSON_AddItemToObject(act, m->muscle_name[mu], over_frames(s, s->activation + eq->col_muscle + mu, n));
  cJSON *fr = cJSON_AddArrayToObject(v, "frames");
  for (size_t f = 0; f < nf; f++) cJSON_AddItemToArray(fr, cJSON_CreateNumber(s->time[f]));
  if (s->ncase) {
    cJSON *cases = cJSON_AddArrayToObject(v, "cases");
    for (int f = 0; f < s->ncase; f++) cJSON_AddItemToArray(cases, cJSON_CreateString(s->case_name[f]));
  }
  cJSON_AddNumberToObject(v, "time_per_frame_ms", 1e3 * seconds / (double)(nf ? nf : 1));
  cJSON_AddNumberToObject(v, "frames_not_optimal", s->nnot_optimal);
  cJSON_AddNumberToObject(v, "worst_equation_residual", s->worst_eq_residual);
  return v;
}

hexi_status report_results_json(const study *const *studies, const double *seconds, int n, const char *path,
                                hexi_error *err) {
  hexi_outfile out;
  hexi_status st = hexi_outfile_open(&out, path, err);
  if (st) return st;
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "study", n ? studies[0]->in.name : "");
  cJSON_AddStringToObject(o, "source", n ? studies[0]->in.source : "");
  cJSON *u = cJSON_AddObjectToObject(o, "units");
  cJSON_AddStringToObject(u, "bw_share_exo", "fraction of body weight");
  cJSON_AddStringToObject(u, "force", "N");
  cJSON_AddStringToObject(u, "moment", "N m");
  cJSON_AddStringToObject(u, "peak_pressure_pa", "Pa");
  cJSON_AddStringToObject(u, "frames", "s");
  cJSON *vs = cJSON_AddObjectToObject(o, "variants");
  for (int i = 0; i < n; i++) cJSON_AddItemToObject(vs, studies[i]->variant.name, variant_json(studies[i], seconds[i]));
  if (report_put_json(out.fp, o)) {
    hexi_outfile_abort(&out);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory writing it", path);
  }
  return hexi_outfile_commit(&out, err);
}

/* ------------------------------------------------------------ the summary table */

void report_variants_table(FILE *fp, const study *const *studies, int n) {
  fprintf(fp, "%-10s %6s  %-22s %10s %12s %12s\n", "variant", "frames", "exo share of BW [%]", "max contact",
          "residual [N]", "resid. [N m]");
  for (int v = 0; v < n; v++) {
    const study *s = studies[v];
    if (s->mode != STUDY_RUN) {
      fprintf(fp, "%-10s %6d  (inverse dynamics only: no recruitment to summarise)\n", s->variant.name, s->nframe);
      continue;
    }
    double lo = INFINITY, hi = -INFINITY, mean = 0, rf = 0, rm = 0;
    for (int f = 0; f < s->nframe; f++) {
      lo = fmin(lo, s->bw_share_exo[f]);
      hi = fmax(hi, s->bw_share_exo[f]);
      mean += s->bw_share_exo[f] / s->nframe;
      rf = fmax(rf, s->residual_force[f]);
      rm = fmax(rm, s->residual_moment[f]);
    }
    char share[64];
    if (s->nframe > 1) snprintf(share, sizeof share, "%.1f (%.1f .. %.1f)", 100 * mean, 100 * lo, 100 * hi);
    else snprintf(share, sizeof share, "%.1f", 100 * mean);
    fprintf(fp, "%-10s %6d  %-22s %10.4f %12.2f %12.2f\n", s->variant.name, s->nframe, share,
            s->max_contact_activation, rf, rm);
    const contact_model *c = s->contact;
    for (int i = 0; c && i < c->ninterface; i++) {
      double normal = 0, peak = 0, best = -1;
      int at = 0;
      for (int f = 0; f < s->nframe; f++) {
        const contact_iface_result *r = s->iface + (size_t)f * (size_t)c->ninterface + i;
        normal += r->normal / s->nframe;
        if (isfinite(r->peak_pressure)) peak = fmax(peak, r->peak_pressure);
        if (r->normal > best) best = r->normal, at = f;
      }
      const contact_iface_result *r = s->iface + (size_t)at * (size_t)c->ninterface + i;
      char cop[64] = "-";
      if (isfinite(r->cop[0]))
        snprintf(cop, sizeof cop, c->iface_kind[i] == CONTACT_CUFF ? "%.0f deg, %.1f mm" : "%.1f mm, %.1f mm",
                 c->iface_kind[i] == CONTACT_CUFF ? r->cop[0] : 1e3 * r->cop[0], 1e3 * r->cop[1]);
      char pk[48] = "-";
      if (!isnan(c->iface_area[i])) snprintf(pk, sizeof pk, "%.1f kPa", 1e-3 * peak);
      fprintf(fp, "    %-18s normal %8.1f N  CoP %-22s peak pressure %s\n", c->iface_name[i], normal, cop, pk);
    }
  }
}
