/* hexi bench interface: the contact model against the kinematic-joint model on the knee
 * exoskeleton, per time frame, and the curved seat's recruitment against Ipopt (bench.h). */
#include "bench/bench.h"
#include "bench/bench_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Index of the variant named name in spec, -1 when absent. */
static int variant_index(const cadin_study *spec, const char *name) {
  for (int k = 0; k < study_variant_count(spec); k++) {
    study_variant v;
    int declared;
    study_variant_get(spec, k, &v, &declared);
    if (!strcmp(v.name, name)) return k;
  }
  return -1;
}

/* Median time per frame of `repeat` runs of variant k, ms; the study (run) into *out. */
static hexi_status time_variant(const cadin_study *spec, int k, const char *model, int repeat, study **out,
                                double *ms, hexi_error *err) {
  hexi_status st = study_create_variant(spec, k, STUDY_RUN, model, out, err);
  double *t = st ? NULL : calloc((size_t)repeat, sizeof *t);
  if (!st && !t) st = hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  for (int r = 0; r < repeat && !st; r++) {
    double t0 = hexi_now();
    st = study_run(*out, err);
    t[r] = 1e3 * (hexi_now() - t0) / (*out)->nframe;
  }
  if (!st) *ms = bench_median(t, repeat);
  free(t);
  return st;
}

/* The variant named name, else the first whose kinetics is `kinetics` (contact: CMDS for CM), not ideal. */
static hexi_status need_variant(const cadin_study *spec, const char *name, int kinetics, int *k, hexi_error *err) {
  if ((*k = variant_index(spec, name)) >= 0) return HEXI_OK;
  for (*k = 0; *k < study_variant_count(spec); (*k)++) {
    study_variant v;
    int declared;
    study_variant_get(spec, *k, &v, &declared);
    if (v.kinetics == kinetics && !v.ideal) return HEXI_OK;
  }
  return hexi_fail(err, HEXI_EINPUT, "%s: the study has no variant %s, nor one with %s kinetics; add %s to variants:",
                   spec->source, name, kinetics == CADIN_KINETICS_CONTACT ? "contact" : "joint", name);
}

hexi_status bench_interface_run(const bench_interface_options *opt, bench_interface_result *r, hexi_error *err) {
  memset(r, 0, sizeof *r);
  r->knee_study = opt->knee_study;
  r->seat_study = opt->seat_study;
  int repeat = opt->repeat > 0 ? opt->repeat : 5, quiet = hexi_log_quiet();
  cadin_study *knee = NULL, *seat = NULL;
  study *cm = NULL, *kj = NULL, *sc = NULL;
  int kcm, kkj, ksc;
  char tmp[4300];
  hexi_status st = cadin_study_read(opt->knee_study, &knee, err);
  if (!st) st = need_variant(knee, "CM", CADIN_KINETICS_CONTACT, &kcm, err);
  if (!st) st = need_variant(knee, "KJ", CADIN_KINETICS_JOINTS, &kkj, err);
  if (!st) st = cadin_study_read(opt->seat_study, &seat, err);
  if (!st) st = need_variant(seat, "CM", CADIN_KINETICS_CONTACT, &ksc, err);
  hexi_log_set_quiet(1);
  if (!st) st = time_variant(knee, kcm, opt->model, repeat, &cm, &r->cm_ms_per_frame, err);
  if (!st) st = time_variant(knee, kkj, opt->model, repeat, &kj, &r->kj_ms_per_frame, err);
  if (!st) st = time_variant(seat, ksc, opt->model, repeat, &sc, &r->seat_ms_per_frame, err);
  hexi_log_set_quiet(quiet);
  if (!st) {
    snprintf(r->cm_variant, sizeof r->cm_variant, "%s", cm->variant.name);
    snprintf(r->kj_variant, sizeof r->kj_variant, "%s", kj->variant.name);
    r->knee_frames = cm->nframe;
    r->cm_elements = cm->contact ? cm->contact->nextra : 0;
    r->cm_over_kj = r->cm_ms_per_frame / r->kj_ms_per_frame;
    r->seat_frames = sc->nframe;
    r->seat_elements = sc->contact ? sc->contact->nextra : 0;
    /* the seat's first frame as a problem file, timed against Ipopt as hexi bench recruit --problem does */
    snprintf(tmp, sizeof tmp, "%s", opt->tmp_dir && *opt->tmp_dir ? opt->tmp_dir : "/tmp");
    size_t len = strlen(tmp);
    snprintf(tmp + len, sizeof tmp - len, "/hexi-bench-seat-%ld.json", (long)getpid());
    study_run_begin(sc);
    st = study_run_frame(sc, 0, err);
    if (!st) st = solver_problem_write_json(study_frame_problem(sc), tmp, err);
    bench_recruit_problem_options po = {opt->seat_repeat, opt->seat_repeat};
    bench_recruit_problem_result pr;
    if (!st) {
      hexi_log_set_quiet(1);
      st = bench_recruit_problem_run(tmp, &po, &pr, err);
      hexi_log_set_quiet(quiet);
      remove(tmp);
    }
    if (!st) {
      r->seat_fast_ms = pr.fast_cold_ms;
      r->seat_fast_warm_ms = pr.fast_warm_ms;
      r->seat_ipopt_ms = pr.ipopt_ms;
      r->seat_ipopt_over_fast = pr.ipopt_over_fast_cold;
      r->seat_ipopt_over_fast_warm = pr.ipopt_over_fast_warm;
      r->seat_objective_rel_diff = pr.objective_rel_diff;
    }
  }
  study_destroy(cm);
  study_destroy(kj);
  study_destroy(sc);
  cadin_study_free(knee);
  cadin_study_free(seat);
  return st;
}

void bench_interface_print(FILE *fp, const bench_interface_result *r, int json) {
  if (json) {
    fprintf(fp,
            "{\"knee_study\": \"%s\", \"seat_study\": \"%s\", \"cm_variant\": \"%s\", \"kj_variant\": \"%s\", \"knee_frames\": %d, \"cm_contact_elements\": %d, "
            "\"cm_ms_per_frame\": %.6g, \"kj_ms_per_frame\": %.6g, \"cm_over_kj\": %.6g, \"seat_frames\": %d, "
            "\"seat_contact_elements\": %d, \"seat_ms_per_frame\": %.6g, \"seat_recruit_fast_cold_ms\": %.6g, "
            "\"seat_recruit_fast_warm_ms\": %.6g, \"seat_recruit_ipopt_ms\": %.6g, \"seat_ipopt_over_fast_cold\": %.6g, "
            "\"seat_ipopt_over_fast_warm\": %.6g, \"seat_objective_rel_diff\": %.3g}\n",
            r->knee_study, r->seat_study, r->cm_variant, r->kj_variant, r->knee_frames, r->cm_elements, r->cm_ms_per_frame, r->kj_ms_per_frame,
            r->cm_over_kj, r->seat_frames, r->seat_elements, r->seat_ms_per_frame, r->seat_fast_ms,
            r->seat_fast_warm_ms, r->seat_ipopt_ms, r->seat_ipopt_over_fast, r->seat_ipopt_over_fast_warm,
            r->seat_objective_rel_diff);
    return;
  }
  fprintf(fp, "knee exoskeleton (%s, %d time frames; medians per time frame, whole frame: placement, kinematics, "
              "equations, recruitment)\n", r->knee_study, r->knee_frames);
  fprintf(fp, "  %-6s %9.3f ms per frame (%d contact elements)\n", r->cm_variant, r->cm_ms_per_frame, r->cm_elements);
  fprintf(fp, "  %-6s %9.3f ms per frame\n", r->kj_variant, r->kj_ms_per_frame);
  fprintf(fp, "  CM / KJ  %.2f (AnyBody: more than 3)\n", r->cm_over_kj);
  fprintf(fp, "curved seat (%s, %d contact elements, %d time frame%s)\n", r->seat_study, r->seat_elements,
          r->seat_frames, r->seat_frames == 1 ? "" : "s");
  fprintf(fp, "  whole frame %.3f ms; its recruitment: fast cold %.3f ms, warm %.3f ms, Ipopt %.1f ms\n",
          r->seat_ms_per_frame, r->seat_fast_ms, r->seat_fast_warm_ms, r->seat_ipopt_ms);
  fprintf(fp, "  Ipopt / fast  %.0f x cold, %.0f x warm (objectives differ by %.2g relative)\n",
          r->seat_ipopt_over_fast, r->seat_ipopt_over_fast_warm, r->seat_objective_rel_diff);
}
