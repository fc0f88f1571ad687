/* bench.h — benchmarks run by `hexi bench NAME` and by the executables in
 * build/bench/. Each measures against a baseline taken in the same run (a
 * ratio), because absolute times on a shared machine are noise. */
#ifndef HEXI_BENCH_H
#define HEXI_BENCH_H

#include <stdio.h>

#include "core/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Frames benchmark: a full cuff shell of >= 200,000 triangles sampled at 2 mm
 * along the axis and every 0.09 deg (600,000 frames), each projected onto a
 * 100,000-triangle limb cone mesh. Times are medians over the repeats. */
typedef struct bench_frames_result {
  int triangles;        /* cuff mesh triangles */
  int limb_triangles;   /* limb mesh triangles */
  int frames;           /* frames sampled (each with its human node) */
  int threads;          /* sampling threads */
  int repeat;           /* runs the medians are taken over */
  double build_s;       /* building both scenes (Embree BVH + normals), s */
  double cuff_build_s;  /* building the cuff's scene alone, s */
  double sample_s;      /* cuff frames + limb nodes, s */
  double frames_per_s;  /* frames / sample_s */
  double rays_per_s;    /* baseline: first-hit rays from the axis to the cuff, same threads, per s */
  double ratio;         /* frames_per_s / rays_per_s */
} bench_frames_result;

hexi_status bench_frames_run(int nthread, int repeat, bench_frames_result *result, hexi_error *err);

/* Print the result as one JSON object (json) or as lines for a person. */
void bench_frames_print(FILE *fp, const bench_frames_result *result, int json);

#ifdef __cplusplus
}
#endif
#endif
