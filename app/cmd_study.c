/* hexi run STUDY.yaml -o DIR and hexi id STUDY.yaml -o DIR: a study file (docs/study.md) run
 * frame by frame — inverse dynamics through the equations, and for run the muscle
 * recruitment — with the per-frame results written into DIR. Argument parsing only: the
 * runner is study/ (study_create, study_run), the writers report_study_write (reports/). */
#include "app/cli.h"
#include "reports/reports.h"
#include "study/study.h"

#include <stdlib.h>
#include <string.h>

static const char *const DESCRIPTION_ID =
    "Inverse dynamics of a study (docs/study.md): for every frame of its posture or motion,\n"
    "the net generalized force of every coordinate (N m rotational, N translational) that the\n"
    "motion, gravity, the external loads and the study's upper-body loads need, from the\n"
    "equilibrium equations C f = d without muscles. Writes into DIR (created when missing):\n"
    "inverse_dynamics.sto (OpenSim's ID layout, <coordinate>_moment / _force), joint_moments.csv\n"
    "and .json (with the equation residual, N or N m, per frame), summary.json and coordinates.mot.";

static const char *const DESCRIPTION_RUN =
    "Run a study (docs/study.md): for every frame of its posture or motion, the net joint\n"
    "moments (as hexi id STUDY), the muscle recruitment (forces N, activations, actuators N m,\n"
    "residuals), the joint reactions (N, N m) with the compression along the tibia at knees and\n"
    "ankles (N), the solver status and KKT residuals. Writes into DIR (created when missing):\n"
    "inverse_dynamics.sto, joint_moments.csv/.json, muscles.csv/.json, reactions.csv/.json,\n"
    "summary.json, coordinates.mot. A study with interfaces, ground zones or variants\n"
    "(docs/contact.md) runs each interface model (CM, KJ, CMDS, KJDS, CMKJDS, IA, ...) into\n"
    "DIR/<variant>/ with interfaces.csv/.json and contact_nodes.csv (forces N, pressures Pa,\n"
    "centres of pressure), and DIR/results.json. Nothing is written when a frame fails.";

/* The notes and warnings of a finished run. */
static void run_notes(const char *source, const study *s) {
  const char *v = s->variants_declared ? s->variant.name : "";
  if (s->nfallback)
    hexi_note("%s%s%s: %d of %d frames solved by Ipopt after the fast path did not finish", source, *v ? ": " : "", v,
              s->nfallback, s->nframe);
  if (s->degenerate_frames)
    hexi_warn("%s: in %d frames a joint's mobilities were degenerate (a coordinate whose axes do not move the joint "
              "there); its actuator and coupler columns are zero in those frames", source, s->degenerate_frames);
}

/* Write the recruitment problem of time frame `frame` of s into path (hexi solve's JSON): the
 * frames up to it are run again (each starts from the one before), then the worker's problem
 * is written. */
static hexi_status dump_problem(study *s, int frame, const char *path, hexi_error *err) {
  if (frame < 0 || frame >= s->nframe)
    return hexi_fail(err, HEXI_EINPUT, "--dump-problem %d: the study has time frames 0 .. %d", frame, s->nframe - 1);
  study_run_begin(s);
  hexi_status st = HEXI_OK;
  for (int f = 0; f <= frame && !st; f++) st = study_run_frame(s, f, err);
  return st ? st : solver_problem_write_json(study_frame_problem(s), path, err);
}

static int study_command(const char *command, study_mode mode, int argc, char **argv) {
  const char *out_dir = NULL;
  int dump = -1;
  const cli_opt run_opts[] = {
      CLI_OPT_OUTPUT(&out_dir, "DIR", NULL, "folder for the results (required; created when missing)"),
      {"dump-problem", CLI_INT, &dump, 0, "T", NULL, "none",
       "also write the recruitment problem of time frame T (0 = the first) of every variant as "
       "DIR[/VARIANT]/problem_frame<T>.json, in hexi solve's JSON format"},
      {0}};
  const cli_opt *opts = run_opts;
  cli_opt id_opts[2] = {run_opts[0], {0}};
  if (mode != STUDY_RUN) opts = id_opts;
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
  cli_study_set set;
  hexi_status st = cli_study_run(pos[0], mode, out_dir, dump, &set, &err);
  cli_study_set_free(&set);
  return st ? cli_report(command, &err) : 0;
}

void cli_study_set_free(cli_study_set *set) {
  for (int k = 0; k < set->n; k++) study_destroy(set->study[k]);
  free(set->study);
  free(set->seconds);
  memset(set, 0, sizeof *set);
}

hexi_status cli_study_run(const char *source, study_mode mode, const char *out_dir, int dump, cli_study_set *set,
                          hexi_error *err) {
  memset(set, 0, sizeof *set);
  char default_model[4096];
  cli_default_model(default_model, sizeof default_model);
  cadin_study *spec = NULL;
  hexi_status st = cadin_study_read(source, &spec, err);
  int nv = st ? 0 : study_variant_count(spec);
  set->study = nv ? calloc((size_t)nv, sizeof *set->study) : NULL;
  set->seconds = nv ? calloc((size_t)nv, sizeof *set->seconds) : NULL;
  if (!st && (!set->study || !set->seconds)) st = hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  if (!st) set->n = nv;
  /* every variant is compiled and run before anything is written: a failure writes nothing */
  for (int k = 0; k < nv && !st; k++) {
    st = study_create_variant(spec, k, mode, default_model, &set->study[k], err);
    if (!st && nv > 1) hexi_note("%s: variant %s (%d of %d)", source, set->study[k]->variant.name, k + 1, nv);
    double t1 = hexi_now();
    if (!st) st = study_run(set->study[k], err);
    set->seconds[k] = hexi_now() - t1;
  }
  cadin_study_free(spec);
  char dir[4200], path[4300];
  hexi_outfile_batch_begin(); /* every variant's files and results.json appear together, or none */
  for (int k = 0; k < nv && !st; k++) {
    study *s = set->study[k];
    if (s->variants_declared) snprintf(dir, sizeof dir, "%s/%s", out_dir, s->variant.name);
    else snprintf(dir, sizeof dir, "%s", out_dir);
    st = report_study_write(s, dir, err);
    if (!st && dump >= 0 && mode == STUDY_RUN) {
      snprintf(path, sizeof path, "%s/problem_frame%d.json", dir, dump);
      st = dump_problem(s, dump, path, err);
    }
    if (!st) run_notes(source, s);
  }
  if (!st && nv && mode == STUDY_RUN) {
    snprintf(path, sizeof path, "%s/results.json", out_dir);
    st = report_results_json((const study *const *)set->study, set->seconds, nv, path, err);
  }
  /* frames that did not reach the recruitment's optimum: written (their status says so) but a
   * computation that failed, exit 1 as hexi solve does */
  int bad = 0, total = 0;
  const char *first = NULL;
  for (int k = 0; k < nv && !st; k++) {
    bad += set->study[k]->nnot_optimal;
    total += set->study[k]->nframe;
    if (!first && set->study[k]->nnot_optimal) first = set->study[k]->variant.name;
  }
  st = hexi_outfile_batch_end(st, err);
  if (!st && bad)
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: %d of %d frames were not solved to optimality%s%s; the results are written "
                   "(status and method per frame in muscles.csv) but those frames' forces are not the recruitment's "
                   "optimum: the muscles, actuators and residuals could not balance them", source, bad, total,
                   first && nv > 1 ? ", first in variant " : "", first && nv > 1 ? first : "");
  return st;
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
