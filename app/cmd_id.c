/* hexi id --model MODEL.osim --motion MOTION.mot [--external-loads LOADS.xml] -o OUT.sto:
 * inverse dynamics (net generalized forces per coordinate, no muscles) of a recorded motion,
 * in OpenSim's ID output format (docs/inverse-dynamics.md). The options become a study
 * specification in memory, run by study/ like a study file; the writers are reports/. The
 * study form, hexi id STUDY.yaml -o DIR, is dispatched to app/cmd_study.c when the first
 * positional argument is a .yaml/.yml. Argument parsing only. */
#include "app/cli.h"
#include "reports/reports.h"
#include "study/study.h"

#include <string.h>

/* The study the options describe. */
static hexi_status spec_of(cadin_study *sp, const char *model, const char *motion, const char *loads, double lowpass,
                           double t0, double t1, const char *method, hexi_error *err) {
  cadin_study_init(sp, motion);
  if ((model && snprintf(sp->model, sizeof sp->model, "%s", model) >= (int)sizeof sp->model) ||
      snprintf(sp->motion, sizeof sp->motion, "%s", motion) >= (int)sizeof sp->motion ||
      (loads && snprintf(sp->external_loads, sizeof sp->external_loads, "%s", loads) >= (int)sizeof sp->external_loads))
    return hexi_fail(err, HEXI_EINPUT, "a file path is longer than %zu characters", sizeof sp->model - 1);
  sp->lowpass_hz = lowpass;
  sp->t_from = t0;
  sp->t_to = t1;
  if (snprintf(sp->solver, sizeof sp->solver, "%s", method) >= (int)sizeof sp->solver)
    return hexi_fail(err, HEXI_EINPUT, "--solver '%s' is not fast or ipopt", method);
  return HEXI_OK;
}

int cmd_id(int argc, char **argv) {
  if (cli_study_form(argc, argv)) return cmd_id_study(argc, argv);
  const char *model_path = NULL, *motion_path = NULL, *loads_path = NULL, *out_path = NULL, *joint_path = NULL,
             *body_path = NULL, *muscle_path = NULL, *reaction_path = NULL, *method_text = "";
  double lowpass = NAN, t0 = -INFINITY, t1 = INFINITY; /* unset: the study applies its defaults */
  int allow_unbalanced = 0;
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
      CLI_OPT_OUTPUT(&out_path, "OUT.sto", NULL, "where to write the generalized forces (required)"),
      {"joint-loads", CLI_STRING, &joint_path, 0, "LOADS.csv", NULL, "none",
       "also write each joint's force and moment (parent on child, ground axes) and the tibia compression"},
      {"bodies", CLI_STRING, &body_path, 0, "BODIES.csv", NULL, "none",
       "also write each body's origin and mass centre and the whole body's mass centre (ground, m)"},
      {"muscles", CLI_STRING, &muscle_path, 0, "MUSCLES.csv|.json", NULL, "none",
       "also recruit the muscles each frame (C f = d, polynomial p = 3) and write forces and activations "
       "(the columns of hexi run's muscles.csv/.json)"},
      {"reactions", CLI_STRING, &reaction_path, 0, "REACTIONS.csv|.json", NULL, "none",
       "with --muscles: also write the joint reactions with the muscles and the tibia compression (as hexi run's "
       "reactions.csv/.json)"},
      {"solver", CLI_STRING, &method_text, 0, "fast|ipopt", NULL, "fast",
       "recruitment solver for --muscles; frames the fast path does not finish are solved by Ipopt"},
      {"allow-unbalanced", CLI_FLAG, &allow_unbalanced, 0, NULL, NULL, "off",
       "with --muscles: finish with a warning when the pelvis residuals carry more than half the body weight (no "
       "force plates: the recruitment then describes a model that did not balance); without it that is an error"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("id", "--motion MOTION.mot [--model MODEL.osim] [--external-loads LOADS.xml] -o OUT.sto\n"
                     "       hexi id STUDY.yaml -o DIR   (a study file: 'hexi id STUDY.yaml --help', docs/study.md)",
                     "Inverse dynamics of a motion: the net generalized force of every coordinate (N m for\n"
                     "rotational, N for translational) that the motion, gravity and the external loads need,\n"
                     "at every row of the motion in [--from, --to], in OpenSim's ID .sto layout\n"
                     "(<coordinate>_moment, <coordinate>_force). With --muscles, also the muscle recruitment\n"
                     "of every frame (forces, activations, and with --reactions the joint reactions).",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  if (!motion_path || !out_path) {
    fprintf(stderr, "hexi id: missing %s; see 'hexi id --help'\n", !motion_path ? "--motion MOTION.mot" : "-o OUT.sto");
    return 2;
  }
  if (t1 < t0) {
    fprintf(stderr, "hexi id: --from %g s is after --to %g s; give T0 <= T1\n", t0, t1);
    return 2;
  }
  if (reaction_path && !muscle_path) {
    fprintf(stderr, "hexi id: --reactions needs --muscles (the reactions come from the recruitment)\n");
    return 2;
  }
  char ext[16];
  report_study_output what[5];
  const char *path[5];
  int nout = 0;
  what[nout] = REPORT_ID_STO, path[nout++] = out_path;
  if (joint_path) what[nout] = REPORT_JOINT_LOADS_CSV, path[nout++] = joint_path;
  if (body_path) what[nout] = REPORT_BODIES_CSV, path[nout++] = body_path;
  if (muscle_path) {
    int json = strcmp(hexi_path_ext(muscle_path, ext, sizeof ext), "json") == 0;
    what[nout] = json ? REPORT_MUSCLES_JSON : REPORT_MUSCLES_CSV, path[nout++] = muscle_path;
  }
  if (reaction_path) {
    int json = strcmp(hexi_path_ext(reaction_path, ext, sizeof ext), "json") == 0;
    what[nout] = json ? REPORT_REACTIONS_JSON : REPORT_REACTIONS_CSV, path[nout++] = reaction_path;
  }
  cadin_study spec;
  study *s = NULL;
  hexi_status st = HEXI_OK;
  const char *inputs[] = {model_path, motion_path, loads_path};
  st = hexi_output_paths_check(path, nout, inputs, 3, &err);
  if (!st) st = spec_of(&spec, model_path, motion_path, loads_path, lowpass, t0, t1, method_text, &err);
  spec.allow_unbalanced = allow_unbalanced;
  if (!st) st = study_create(&spec, muscle_path ? STUDY_RUN : STUDY_ID, default_model, &s, &err);
  if (!st) st = study_run(s, &err);
  if (!st) st = report_study_outputs(s, nout, what, path, &err);
  if (!st)
    hexi_note("%s: %d frames of %d coordinates, %g .. %g s, coordinates low-passed at %g Hz%s", out_path, s->nframe,
              s->model->ncoord, s->time[0], s->time[s->nframe - 1], s->lowpass_hz, s->lowpass_hz > 0 ? "" : " (no filter)");
  if (!st && s->nfallback)
    hexi_note("%s: %d of %d frames solved by Ipopt after the fast path did not finish", muscle_path, s->nfallback,
              s->nframe);
  if (!st && muscle_path && s->degenerate_frames)
    hexi_warn("%s: in %d frames a joint's mobilities were degenerate (a coordinate whose axes do not move the joint "
              "there); its actuator and coupler columns are zero in those frames", muscle_path, s->degenerate_frames);
  if (!st && s->nnot_optimal)
    hexi_warn("%s: %d of %d frames were not solved to optimality (status column); the muscles, actuators and "
              "residuals could not balance them", muscle_path, s->nnot_optimal, s->nframe);
  study_destroy(s);
  return st ? cli_report("id", &err) : 0;
}
