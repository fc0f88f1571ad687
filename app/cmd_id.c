/* hexi id --model MODEL.osim --motion MOTION.mot [--external-loads LOADS.xml] -o OUT.sto:
 * inverse dynamics (net generalized forces per coordinate, no muscles) of a recorded motion,
 * in OpenSim's ID output format (docs/inverse-dynamics.md). The study form, hexi id STUDY.yaml
 * -o DIR, is dispatched to app/cmd_study.c when the first positional argument is a .yaml/.yml. */
#include "app/cli.h"
#include "cad_in/cad_in.h"
#include "reports/reports.h"
#include "solver/solver.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>


typedef struct id_run {
  cadin_osim_model *spec;
  solver_model *model;
  solver_kin *kin;
  solver_dyn *dyn;
  cadin_motion *motion;
  cadin_motion_frames frames;
  cadin_external_loads *loads;
  int *load_map;      /* (nforce x 3) */
  solver_load *load;  /* (nforce) */
  int *col;           /* motion column of each coordinate, -1: default value (ncoord) */
  double *time;       /* frame times, s */
  double *q, *qd, *qdd;
} id_run;

static void id_free(id_run *r) {
  cadin_osim_free(r->spec);
  solver_dyn_destroy(r->dyn);
  solver_kin_destroy(r->kin);
  solver_model_destroy(r->model);
  cadin_motion_free(r->motion);
  cadin_motion_frames_free(&r->frames);
  cadin_external_loads_free(r->loads);
  free(r->load_map);
  free(r->load);
  free(r->col);
  free(r->time);
  free(r->q);
  free(r->qd);
  free(r->qdd);
}

/* Map coordinates to motion columns (dependent coordinates of couplers and locked ones may be
 * absent), convert degrees, and pick the frames in [t0, t1]. */
static hexi_status prepare_motion(id_run *r, const char *path, double t0, double t1, double lowpass, hexi_error *err) {
  const solver_model *m = r->model;
  cadin_motion *mo = r->motion;
  r->col = calloc((size_t)m->ncoord + 1, sizeof *r->col);
  r->time = calloc((size_t)mo->nrow, sizeof *r->time);
  if (!r->col || !r->time) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory reading %s", path);
  hexi_status st = solver_motion_columns(m, mo, NULL, r->col, err);
  if (st) return st;
  int n = 0;
  for (int i = 0; i < mo->nrow; i++)
    if (mo->time[i] >= t0 && mo->time[i] <= t1) r->time[n++] = mo->time[i];
  if (n == 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: no rows between --from %g s and --to %g s (the motion runs %g .. %g s)",
                     path, t0, t1, mo->time[0], mo->time[mo->nrow - 1]);
  return cadin_motion_frames_make(mo, r->time, n, lowpass, &r->frames, err);
}

static const double TIBIA_AXIS[3] = SOLVER_TIBIA_AXIS;

static void write_loads_header(FILE *fp, const solver_model *m) {
  static const char *comp[] = {"fx", "fy", "fz", "mx", "my", "mz"};
  fprintf(fp, "time_s");
  for (int j = 0; j < m->njoint; j++) {
    for (int c = 0; c < 6; c++) fprintf(fp, ",%s_%s_%s", m->joint_name[j], comp[c], c < 3 ? "N" : "Nm");
    if (solver_joint_tibia(m, j) >= 0) fprintf(fp, ",%s_tibia_compression_N", m->joint_name[j]);
  }
  fprintf(fp, "\n");
}

static void write_loads_row(FILE *fp, const id_run *r, double t) {
  const solver_model *m = r->model;
  fprintf(fp, "%.8f", t);
  for (int j = 0; j < m->njoint; j++) {
    for (int c = 0; c < 3; c++) fprintf(fp, ",%.10g", r->dyn->joint_force[3 * j + c]);
    for (int c = 0; c < 3; c++) fprintf(fp, ",%.10g", r->dyn->joint_moment[3 * j + c]);
    int tib = solver_joint_tibia(m, j);
    if (tib >= 0) fprintf(fp, ",%.10g", solver_joint_compression(r->kin, r->dyn, j, tib, TIBIA_AXIS));
  }
  fprintf(fp, "\n");
}

/* BODIES.csv: every body's origin and mass centre, then the whole body's mass centre (ground
 * axes, m). */
static void write_bodies_header(FILE *fp, const solver_model *m) {
  fprintf(fp, "time_s");
  for (int b = 1; b < m->nbody; b++) {
    const char *n = m->body_name[b];
    fprintf(fp, ",%s_x_m,%s_y_m,%s_z_m,%s_com_x_m,%s_com_y_m,%s_com_z_m", n, n, n, n, n, n);
  }
  fprintf(fp, ",body_com_x_m,body_com_y_m,body_com_z_m\n");
}

static void write_bodies_row(FILE *fp, const id_run *r, double t) {
  const solver_model *m = r->model;
  double mass = 0, com[3] = {0, 0, 0};
  fprintf(fp, "%.8f", t);
  for (int b = 1; b < m->nbody; b++) {
    const double *o = r->kin->body_p + 3 * b, *c = r->dyn->com_pos + 3 * b;
    fprintf(fp, ",%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", o[0], o[1], o[2], c[0], c[1], c[2]);
    mass += m->body_mass[b];
    for (int k = 0; k < 3; k++) com[k] += m->body_mass[b] * c[k];
  }
  for (int k = 0; k < 3; k++) fprintf(fp, ",%.10g", mass > 0 ? com[k] / mass : 0.0);
  fprintf(fp, "\n");
}

static void write_muscles_header(FILE *fp, const solver_eq *eq) {
  const solver_problem *p = eq->prob;
  fprintf(fp, "time_s,status,objective");
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) fprintf(fp, ",%s_N", p->name[i]);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) fprintf(fp, ",%s_activation", p->name[i]);
  const solver_model *m = eq->model;
  for (int j = 0; j < m->njoint; j++) {
    if (eq->joint_nmobile[j] == 6) continue;
    fprintf(fp, ",%s_reaction_fx_N,%s_reaction_fy_N,%s_reaction_fz_N", m->joint_name[j], m->joint_name[j],
            m->joint_name[j]);
    if (solver_joint_tibia(m, j) >= 0) fprintf(fp, ",%s_reaction_tibia_compression_N", m->joint_name[j]);
  }
  fprintf(fp, "\n");
}

static void write_muscles_row(FILE *fp, const solver_eq *eq, const solver_kin *kin, const solver_result *res, double t) {
  const solver_problem *p = eq->prob;
  fprintf(fp, "%.8f,%s,%.10g", t, solver_status_name(res->status), res->objective);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) fprintf(fp, ",%.10g", res->f[i]);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) fprintf(fp, ",%.10g", res->activation[i]);
  const solver_model *m = eq->model;
  for (int j = 0; j < m->njoint; j++) {
    if (eq->joint_nmobile[j] == 6) continue;
    double F[3], M[3];
    solver_eq_joint_reaction(eq, res->f, j, F, M);
    fprintf(fp, ",%.10g,%.10g,%.10g", F[0], F[1], F[2]);
    int tib = solver_joint_tibia(m, j);
    if (tib >= 0) fprintf(fp, ",%.10g", solver_axial_compression(kin, F, tib, TIBIA_AXIS));
  }
  fprintf(fp, "\n");
}

/* JSON form of MUSCLES: a header object with the unknowns, then one object per frame. */
static void write_muscles_json_header(FILE *fp, const solver_eq *eq) {
  const solver_problem *p = eq->prob;
  cJSON *names = cJSON_CreateArray(), *strength = cJSON_CreateArray();
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) {
      cJSON_AddItemToArray(names, cJSON_CreateString(p->name[i]));
      cJSON_AddItemToArray(strength, cJSON_CreateNumber(p->strength[i]));
    }
  char *a = cJSON_PrintUnformatted(names), *b = cJSON_PrintUnformatted(strength);
  fprintf(fp, "{\"model\": \"%s\",\n\"criterion\": \"poly:3\",\n\"unknowns\": %s,\n\"strength_N\": %s,\n\"frames\": [",
          eq->model->name, a ? a : "[]", b ? b : "[]");
  free(a);
  free(b);
  cJSON_Delete(names);
  cJSON_Delete(strength);
}

static void write_muscles_json_row(FILE *fp, const solver_eq *eq, const solver_kin *kin, const solver_result *res,
                                   double t, int first) {
  const solver_problem *p = eq->prob;
  const solver_model *m = eq->model;
  cJSON *o = cJSON_CreateObject(), *force = cJSON_CreateArray(), *act = cJSON_CreateArray(),
        *reac = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "time_s", t);
  cJSON_AddStringToObject(o, "status", solver_status_name(res->status));
  cJSON_AddNumberToObject(o, "objective", res->objective);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) {
      cJSON_AddItemToArray(force, cJSON_CreateNumber(res->f[i]));
      cJSON_AddItemToArray(act, cJSON_CreateNumber(res->activation[i]));
    }
  cJSON_AddItemToObject(o, "force_N", force);
  cJSON_AddItemToObject(o, "activation", act);
  for (int j = 0; j < m->njoint; j++) {
    if (eq->joint_nmobile[j] == 6) continue;
    double F[3], M[3];
    solver_eq_joint_reaction(eq, res->f, j, F, M);
    cJSON *e = cJSON_AddObjectToObject(reac, m->joint_name[j]);
    cJSON_AddItemToObject(e, "force_N", cJSON_CreateDoubleArray(F, 3));
    int tib = solver_joint_tibia(m, j);
    if (tib >= 0) cJSON_AddNumberToObject(e, "tibia_compression_N", solver_axial_compression(kin, F, tib, TIBIA_AXIS));
  }
  cJSON_AddItemToObject(o, "reactions", reac);
  char *text = cJSON_PrintUnformatted(o);
  fprintf(fp, "%s\n%s", first ? "" : ",", text ? text : "{}");
  free(text);
  cJSON_Delete(o);
}

/* One frame: coordinates, kinematics, loads, inverse dynamics. */
static hexi_status id_frame(id_run *r, int f, hexi_error *err) {
  const solver_model *m = r->model;
  const cadin_motion_frames *fr = &r->frames;
  for (int c = 0; c < m->ncoord; c++) {
    int col = r->col[c];
    size_t at = (size_t)f * fr->ncol + (size_t)col;
    r->q[c] = col >= 0 ? fr->q[at] : m->coord_default[c];
    r->qd[c] = col >= 0 ? fr->qd[at] : 0.0;
    r->qdd[c] = col >= 0 ? fr->qdd[at] : 0.0;
  }
  hexi_status st = solver_kinematics(m, r->q, r->kin, err);
  if (!st) st = solver_dynamics(m, r->kin, r->qd, r->qdd, r->dyn, err);
  if (st) return st;
  int nload = r->loads ? r->loads->nforce : 0;
  if (nload) solver_loads_at(m, r->kin, r->loads, r->load_map, fr->time[f], r->load);
  solver_inverse_dynamics(m, r->kin, r->dyn, nload, r->load);
  return HEXI_OK;
}

int cmd_id(int argc, char **argv) {
  if (cli_study_form(argc, argv)) return cmd_id_study(argc, argv);
  const char *model_path = NULL, *motion_path = NULL, *loads_path = NULL, *out_path = NULL, *joint_path = NULL,
             *body_path = NULL, *muscle_path = NULL, *method_text = "fast";
  double lowpass = CADIN_MOTION_LOWPASS_HZ, t0 = -INFINITY, t1 = INFINITY;
  char default_model[4096];
  cli_default_model(default_model, sizeof default_model);
  const cli_opt opts[] = {
      {"model", CLI_STRING, &model_path, 0, "MODEL.osim", NULL, "the bundled gait2392", "OpenSim model"},
      {"motion", CLI_STRING, &motion_path, 0, "MOTION.mot", NULL, NULL,
       "coordinates over time (.mot/.sto, columns named after the coordinates; required)"},
      {"external-loads", CLI_STRING, &loads_path, 0, "LOADS.xml", NULL, "none",
       "OpenSim ExternalLoads (its datafile is relative to the xml)"},
      {"lowpass", CLI_DOUBLE, &lowpass, 0, "HZ", "Hz", "6",
       "cut-off of the zero-lag 4th-order Butterworth on the coordinates; 0: no filter"},
      {"from", CLI_DOUBLE, &t0, 0, "T0", "s", "first row", "first time to analyse"},
      {"to", CLI_DOUBLE, &t1, 0, "T1", "s", "last row", "last time to analyse"},
      {"output", CLI_STRING, &out_path, 0, "OUT.sto", NULL, NULL, "where to write the generalized forces (required)",
       NULL, "o"},
      {"joint-loads", CLI_STRING, &joint_path, 0, "LOADS.csv", NULL, "none",
       "also write each joint's force and moment (parent on child, ground axes) and the tibia compression"},
      {"bodies", CLI_STRING, &body_path, 0, "BODIES.csv", NULL, "none",
       "also write each body's origin and mass centre and the whole body's mass centre (ground, m)"},
      {"muscles", CLI_STRING, &muscle_path, 0, "MUSCLES.csv|.json", NULL, "none",
       "also recruit the muscles each frame (C f = d, polynomial p = 3) and write forces, activations, reactions"},
      {"solver", CLI_STRING, &method_text, 0, "fast|ipopt", NULL, "fast",
       "recruitment solver for --muscles; frames the fast path does not finish are solved by Ipopt"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("id", "--motion MOTION.mot [--model MODEL.osim] [--external-loads LOADS.xml] -o OUT.sto\n"
                     "       hexi id STUDY.yaml -o DIR   (a study file: 'hexi id STUDY.yaml --help', docs/study.md)",
                     "Inverse dynamics of a motion: the net generalized force of every coordinate (N m for\n"
                     "rotational, N for translational) that the motion, gravity and the external loads need,\n"
                     "at every row of the motion in [--from, --to], in OpenSim's ID .sto layout\n"
                     "(<coordinate>_moment, <coordinate>_force). With --muscles, also the muscle recruitment\n"
                     "of every frame (forces, activations, joint reactions).",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  if (!motion_path || !out_path) {
    fprintf(stderr, "hexi id: missing %s; see 'hexi id --help'\n", !motion_path ? "--motion MOTION.mot" : "-o OUT.sto");
    return 2;
  }
  if (!model_path) model_path = default_model;
  if (t1 < t0) {
    fprintf(stderr, "hexi id: --from %g s is after --to %g s; give T0 <= T1\n", t0, t1);
    return 2;
  }
  id_run r;
  memset(&r, 0, sizeof r);
  hexi_outfile out, jout, bout, mout;
  solver_eq *eq = NULL;
  solver_workspace *ws = NULL;
  int nbad = 0, nfallback = 0;
  solver_options sopt = solver_options_default();
  hexi_status st = hexi_output_path_check(out_path, &err);
  if (!st && joint_path) st = hexi_output_path_check(joint_path, &err);
  if (!st && body_path) st = hexi_output_path_check(body_path, &err);
  if (!st && muscle_path) st = hexi_output_path_check(muscle_path, &err);
  if (!st) st = cadin_osim_read(model_path, &r.spec, &err);
  if (!st) st = solver_model_compile(r.spec, &r.model, &err);
  if (!st) st = cadin_motion_read(motion_path, &r.motion, &err);
  if (!st) st = prepare_motion(&r, motion_path, t0, t1, lowpass, &err);
  if (!st && loads_path) st = cadin_external_loads_read(loads_path, &r.loads, &err);
  if (st) goto done;
  const solver_model *m = r.model;
  int nforce = r.loads ? r.loads->nforce : 0;
  r.kin = solver_kin_create(m);
  r.dyn = solver_dyn_create(m);
  r.load_map = calloc(3 * (size_t)nforce + 1, sizeof *r.load_map);
  r.load = calloc((size_t)nforce + 1, sizeof *r.load);
  r.q = calloc((size_t)m->ncoord + 1, sizeof *r.q);
  r.qd = calloc((size_t)m->ncoord + 1, sizeof *r.qd);
  r.qdd = calloc((size_t)m->ncoord + 1, sizeof *r.qdd);
  if (!r.kin || !r.dyn || !r.load_map || !r.load || !r.q || !r.qd || !r.qdd) {
    st = hexi_fail(&err, HEXI_ECOMPUTE, "out of memory for inverse dynamics of %s", motion_path);
    goto done;
  }
  if (r.loads && (st = solver_loads_map(m, r.loads, r.load_map, &err))) goto done;
  solver_motion_warn_ranges(m, &r.frames, r.col, motion_path);
  if (muscle_path) {
    if ((st = solver_method_parse(method_text, &sopt.method, &err))) goto done;
    eq = solver_eq_create(m, NULL, &err);
    ws = eq ? solver_workspace_create(eq->prob, &err) : NULL;
    if (!ws) {
      st = err.status ? err.status : HEXI_ECOMPUTE;
      goto done;
    }
  }
  if ((st = hexi_outfile_open(&out, out_path, &err))) goto done;
  if (joint_path && (st = hexi_outfile_open(&jout, joint_path, &err))) {
    hexi_outfile_abort(&out);
    goto done;
  }
  if (body_path && (st = hexi_outfile_open(&bout, body_path, &err))) {
    hexi_outfile_abort(&out);
    if (joint_path) hexi_outfile_abort(&jout);
    goto done;
  }
  if (muscle_path && (st = hexi_outfile_open(&mout, muscle_path, &err))) {
    hexi_outfile_abort(&out);
    if (joint_path) hexi_outfile_abort(&jout);
    if (body_path) hexi_outfile_abort(&bout);
    goto done;
  }
  report_id_sto_header(out.fp, m, r.frames.nframe);
  if (joint_path) write_loads_header(jout.fp, m);
  if (body_path) write_bodies_header(bout.fp, m);
  char ext[16];
  int json = muscle_path && strcmp(hexi_path_ext(muscle_path, ext, sizeof ext), "json") == 0;
  if (muscle_path && json) write_muscles_json_header(mout.fp, eq);
  else if (muscle_path) write_muscles_header(mout.fp, eq);
  hexi_progress prog;
  if (muscle_path) hexi_progress_begin(&prog, "recruiting frames", r.frames.nframe);
  for (int f = 0; f < r.frames.nframe && !st; f++) {
    if (muscle_path) hexi_progress_update(&prog, f);
    st = id_frame(&r, f, &err);
    if (st) break;
    report_id_sto_row(out.fp, r.frames.time[f], m->ncoord, r.dyn->tau);
    if (joint_path) write_loads_row(jout.fp, &r, r.frames.time[f]);
    if (body_path) write_bodies_row(bout.fp, &r, r.frames.time[f]);
    if (muscle_path) {
      solver_result res;
      solver_eq_fill(eq, r.kin, r.dyn, r.loads ? r.loads->nforce : 0, r.load);
      int fell_back = 0;
      st = solver_solve_frame(eq->prob, &sopt, ws, &res, &fell_back, &err);
      if (st) break;
      nfallback += fell_back;
      nbad += res.status != SOLVER_OPTIMAL;
      if (json) write_muscles_json_row(mout.fp, eq, r.kin, &res, r.frames.time[f], f == 0);
      else write_muscles_row(mout.fp, eq, r.kin, &res, r.frames.time[f]);
    }
  }
  if (muscle_path) hexi_progress_end(&prog);
  if (json && !st) fprintf(mout.fp, "\n]}\n");
  hexi_outfile *files[4] = {&out, joint_path ? &jout : NULL, body_path ? &bout : NULL, muscle_path ? &mout : NULL};
  for (int i = 0; i < 4; i++) {
    if (!files[i]) continue;
    if (st) hexi_outfile_abort(files[i]);
    else st = hexi_outfile_commit(files[i], &err);
  }
  if (!st)
    hexi_note("%s: %d frames of %d coordinates, %g .. %g s, coordinates low-passed at %g Hz%s", out_path,
              r.frames.nframe, m->ncoord, r.frames.time[0], r.frames.time[r.frames.nframe - 1], lowpass,
              lowpass > 0 ? "" : " (no filter)");
  if (!st && nfallback)
    hexi_note("%s: %d of %d frames solved by Ipopt after the fast path did not finish", muscle_path, nfallback,
              r.frames.nframe);
  if (!st && eq && eq->warnings)
    hexi_warn("%s: in %d frames a joint's mobilities were degenerate (a coordinate whose axes do not move the "
              "joint there); its actuator and coupler columns are zero in those frames", muscle_path, eq->warnings);
  if (!st && nbad)
    hexi_warn("%s: %d of %d frames were not solved to optimality (status column); the muscles, actuators and "
              "residuals could not balance them", muscle_path, nbad, r.frames.nframe);
done:
  solver_workspace_destroy(ws);
  solver_eq_destroy(eq);
  id_free(&r);
  return st ? cli_report("id", &err) : 0;
}
