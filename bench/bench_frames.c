/* The frames benchmark (see bench.h). */
#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "bench/bench.h"
#include "bench/bench_internal.h"
#include "geom/geom.h"

#define BENCH_RADIUS 0.12      /* cuff inner radius, m */
#define BENCH_LENGTH 0.30      /* cuff length, m */
#define BENCH_THICKNESS 0.004  /* m */
#define BENCH_NSEG 1000        /* segments around */
#define BENCH_NRING 50         /* segments along: 2 x 2 x 1000 x 50 + rims = 204,000 triangles */
#define BENCH_SPACING 0.002    /* m */
#define BENCH_EVERY_DEG 0.09   /* 4000 lines x 150 frames */
#define BENCH_MAX_GAP 0.02     /* m */
#define BENCH_MAX_REPEAT 99

hexi_status bench_frames_run(int nthread, int repeat, bench_frames_result *r, hexi_error *err) {
  memset(r, 0, sizeof *r);
  if (nthread < 1 || repeat < 1 || repeat > BENCH_MAX_REPEAT)
    return hexi_fail(err, HEXI_EINPUT, "threads must be >= 1 and repeats in 1..%d", BENCH_MAX_REPEAT);
  geom_cuff_shape cs = {BENCH_RADIUS, BENCH_RADIUS, 1, 360, BENCH_LENGTH, BENCH_THICKNESS, 0, BENCH_NSEG, BENCH_NRING};
  geom_limb_cone lc = {{0, 0, 0.02}, {0, 0, -BENCH_LENGTH - 0.02}, BENCH_RADIUS - 0.005, BENCH_RADIUS - 0.015, 1, {1, 0, 0}};
  hexi_mesh *cuff = NULL, *limb = NULL;
  if (geom_shape_cuff(&cs, &cuff, err) || geom_shape_limb(&lc, BENCH_NSEG, BENCH_NRING, &limb, err)) {
    hexi_mesh_free(cuff);
    return err->status;
  }
  r->triangles = cuff->ntri;
  r->limb_triangles = limb->ntri;
  r->threads = nthread;
  r->repeat = repeat;
  double build[BENCH_MAX_REPEAT], cbuild[BENCH_MAX_REPEAT], sample[BENCH_MAX_REPEAT], rays[BENCH_MAX_REPEAT];
  hexi_status st = HEXI_OK;
  double *orig = NULL, *dir = NULL;
  geom_hit *hits = NULL;
  int *flags = NULL;
  /* Output storage is allocated and touched before timing, as a study would
   * allocate it once at compile time and reuse it (see DESIGN.md). */
  hexi_frameset set;
  hexi_frameset_init(&set);
  int expect = (int)(360 / BENCH_EVERY_DEG + 0.5) * (int)(BENCH_LENGTH / BENCH_SPACING + 0.5);
  if (!(set.frame = calloc((size_t)expect, sizeof *set.frame))) {
    hexi_mesh_free(cuff);
    hexi_mesh_free(limb);
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for %d frames", expect);
  }
  set.capacity = expect;
  memset(set.frame, 0, sizeof *set.frame * (size_t)expect);
  for (int rep = 0; rep < repeat && !st; rep++) {
    geom_scene *cs_scene = NULL, *limb_scene = NULL;
    set.nframe = 0;
    double t0 = hexi_now();
    st = geom_scene_create(cuff, &cs_scene, err);
    double t1 = hexi_now();
    if (!st) st = geom_scene_create(limb, &limb_scene, err);
    double t2 = hexi_now();
    cbuild[rep] = t1 - t0;
    build[rep] = t2 - t0;
    geom_cuff_options co = {"bench", {{0, 0, 0}, {0, 0, -1}}, 0, {0, 0, 0}, BENCH_EVERY_DEG, 0, 360, BENCH_SPACING,
                            nthread};
    geom_sample_stats stats;
    geom_limb lb = {limb_scene, NULL};
    int nmiss = 0, nfar = 0;
    double t3 = hexi_now();
    if (!st) st = geom_cuff_frames(cs_scene, &co, &set, &stats, err);
    if (!st) st = geom_limb_nodes(&lb, BENCH_MAX_GAP, nthread, &set, 0, &nmiss, &nfar, NULL, NULL, 0, err);
    double t4 = hexi_now();
    sample[rep] = t4 - t3;
    r->frames = set.nframe;
    /* baseline: one radial ray from the axis per frame position, nothing else */
    if (!st && !orig) {
      orig = malloc(sizeof(double) * 3 * (size_t)set.nframe);
      dir = malloc(sizeof(double) * 3 * (size_t)set.nframe);
      hits = malloc(sizeof(geom_hit) * (size_t)set.nframe);
      flags = malloc(sizeof(int) * (size_t)set.nframe);
      if (!orig || !dir || !hits || !flags) st = hexi_fail(err, HEXI_ECOMPUTE, "out of memory for the baseline rays");
      else memset(hits, 0, sizeof(geom_hit) * (size_t)set.nframe);
      for (int i = 0; !st && i < set.nframe; i++) {
        const double *o = set.frame[i].o;
        hexi_v3_set(orig + 3 * i, 0, 0, o[2]);
        hexi_v3_set(dir + 3 * i, o[0], o[1], 0);
        hexi_v3_normalize(dir + 3 * i);
      }
    }
    double t5 = hexi_now();
    if (!st) st = geom_ray_first_hits(cs_scene, set.nframe, orig, dir, INFINITY, nthread, hits, flags, err);
    double t6 = hexi_now();
    rays[rep] = set.nframe / (t6 - t5);
    geom_scene_destroy(cs_scene);
    geom_scene_destroy(limb_scene);
  }
  hexi_frameset_free(&set);
  free(orig);
  free(dir);
  free(hits);
  free(flags);
  hexi_mesh_free(cuff);
  hexi_mesh_free(limb);
  if (st) return st;
  r->build_s = bench_median(build, repeat);
  r->cuff_build_s = bench_median(cbuild, repeat);
  r->sample_s = bench_median(sample, repeat);
  r->frames_per_s = r->frames / r->sample_s;
  r->rays_per_s = bench_median(rays, repeat);
  r->ratio = r->frames_per_s / r->rays_per_s;
  return HEXI_OK;
}

void bench_frames_print(FILE *fp, const bench_frames_result *r, int json) {
  if (!json) {
    fprintf(fp, "cuff %d triangles, limb %d triangles, %d threads, median of %d runs\n", r->triangles,
            r->limb_triangles, r->threads, r->repeat);
    fprintf(fp, "build      %.3f s (cuff alone %.3f s)\n", r->build_s, r->cuff_build_s);
    fprintf(fp, "frames     %d in %.3f s: %.0f frames/s (with limb nodes)\n", r->frames, r->sample_s, r->frames_per_s);
    fprintf(fp, "baseline   %.0f rays/s (first hits from the axis); frames/rays %.3f\n", r->rays_per_s, r->ratio);
    return;
  }
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "triangles", r->triangles);
  cJSON_AddNumberToObject(o, "frames", r->frames);
  cJSON_AddNumberToObject(o, "build_s", r->build_s);
  cJSON_AddNumberToObject(o, "frames_per_s", r->frames_per_s);
  cJSON_AddNumberToObject(o, "limb_triangles", r->limb_triangles);
  cJSON_AddNumberToObject(o, "cuff_build_s", r->cuff_build_s);
  cJSON_AddNumberToObject(o, "sample_s", r->sample_s);
  cJSON_AddNumberToObject(o, "threads", r->threads);
  cJSON_AddNumberToObject(o, "repeat", r->repeat);
  cJSON_AddNumberToObject(o, "baseline_rays_per_s", r->rays_per_s);
  cJSON_AddNumberToObject(o, "ratio_frames_to_rays", r->ratio);
  char *text = cJSON_PrintUnformatted(o);
  if (text) fprintf(fp, "%s\n", text);
  free(text);
  cJSON_Delete(o);
}
