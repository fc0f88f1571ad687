/* hexi run STUDY.yaml -o DIR and hexi id STUDY.yaml -o DIR: a study file (docs/study.md) run
 * frame by frame — inverse dynamics through the equations, and for run the muscle
 * recruitment — with the per-frame results written into DIR. Argument parsing only: the
 * runner is study/ (study_create, study_run), the writers report_study_write (reports/). */
#include "app/cli.h"
#include "reports/reports.h"
#include "study/study.h"

#include <string.h>

static const char *const DESCRIPTION_ID =
    "Inverse dynamics of a study (docs/study.md): for every frame of its posture or motion,\n"
    "the net generalized force of every coordinate (N m rotational, N translational) that the\n"
    "motion, gravity, the external loads and the study's upper-body loads need, from the\n"
    "equilibrium equations C f = d without muscles. Writes into DIR (created when missing):\n"
    "inverse_dynamics.sto (OpenSim's ID layout, <coordinate>_moment / _force), joint_moments.csv\n"
    "and .json (with the equation residual, N or N m, per frame) and summary.json.";

static const char *const DESCRIPTION_RUN =
    "Run a study (docs/study.md): for every frame of its posture or motion, the net joint\n"
    "moments (as hexi id STUDY), the muscle recruitment (forces N, activations, actuators N m,\n"
    "residuals), the joint reactions (N, N m) with the compression along the tibia at knees and\n"
    "ankles (N), the solver status and KKT residuals. Writes into DIR (created when missing):\n"
    "inverse_dynamics.sto, joint_moments.csv/.json, muscles.csv/.json, reactions.csv/.json,\n"
    "summary.json. Nothing is written when a frame fails.";

static int study_command(const char *command, study_mode mode, int argc, char **argv) {
  const char *out_dir = NULL;
  const cli_opt opts[] = {
      CLI_OPT_OUTPUT(&out_dir, "DIR", NULL, "folder for the results (required; created when missing)"),
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse(command, "STUDY.yaml -o DIR", mode == STUDY_RUN ? DESCRIPTION_RUN : DESCRIPTION_ID, opts,
                     argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  if (!out_dir || !*out_dir) {
    fprintf(stderr, "hexi %s: missing -o DIR; see 'hexi %s --help'\n", command, command);
    return 2;
  }
  hexi_error err;
  hexi_error_clear(&err);
  char default_model[4096];
  cli_default_model(default_model, sizeof default_model);
  cadin_study *spec = NULL;
  study *study = NULL;
  hexi_status st = cadin_study_read(pos[0], &spec, &err);
  if (!st) st = study_create(spec, mode, default_model, &study, &err);
  if (!st) st = study_run(study, &err);
  if (!st) st = report_study_write(study, out_dir, &err);
  if (!st && study->nfallback)
    hexi_note("%s: %d of %d frames solved by Ipopt after the fast path did not finish", pos[0], study->nfallback,
              study->nframe);
  if (!st && study->degenerate_frames)
    hexi_warn("%s: in %d frames a joint's mobilities were degenerate (a coordinate whose axes do not move the joint "
              "there); its actuator and coupler columns are zero in those frames", pos[0], study->degenerate_frames);
  if (!st && study->nnot_optimal)
    hexi_warn("%s: %d of %d frames were not solved to optimality (status in muscles.csv); the muscles, actuators "
              "and residuals could not balance them", pos[0], study->nnot_optimal, study->nframe);
  study_destroy(study);
  cadin_study_free(spec);
  return st ? cli_report(command, &err) : 0;
}

int cmd_run(int argc, char **argv) { return study_command("run", STUDY_RUN, argc, argv); }

int cmd_id_study(int argc, char **argv) { return study_command("id", STUDY_ID, argc, argv); }

int cli_study_form(int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (a[0] == '-') {
      if (strcmp(a, "--quiet") && strcmp(a, "--help") && strcmp(a, "-h") && !strchr(a, '=')) i++; /* its value */
      continue;
    }
    char ext[8];
    hexi_path_ext(a, ext, sizeof ext);
    return !strcmp(ext, "yaml") || !strcmp(ext, "yml");
  }
  return 0;
}
