/* fuzz_common.h — shared by the libFuzzer harnesses of fuzz/ (docs/reliability.md).
 * Most readers take a path: the input bytes are written to a file of the given name in
 * a private temporary folder made once per process, and the harness reads that file. */
#ifndef HEXI_FUZZ_COMMON_H
#define HEXI_FUZZ_COMMON_H

#include "cad_in/cad_in.h"
#include "core/core.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Path of `name` in the process's scratch folder, holding exactly data[0..size). Aborts
 * (a harness failure, not a reader's) when the file cannot be written. */
static inline const char *fuzz_write(const char *name, const uint8_t *data, size_t size) {
  static char dir[4096];
  static char path[4096 + 64];
  if (!dir[0]) {
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hexi-fuzz-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
      perror("fuzz: mkdtemp");
      abort();
    }
    hexi_log_set_quiet(1);
  }
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "wb");
  if (!fp || (size && fwrite(data, 1, size, fp) != size) || fclose(fp) != 0) {
    perror("fuzz: writing the input");
    abort();
  }
  return path;
}

/* With HEXI_FUZZ_VERBOSE set (running a harness on given files), say what the reader said. */
static inline void fuzz_report(const hexi_error *err) {
  static int verbose = -1;
  if (verbose < 0) verbose = getenv("HEXI_FUZZ_VERBOSE") != NULL;
  if (verbose) fprintf(stderr, "fuzz: status %d%s%s\n", (int)err->status, err->msg[0] ? ": " : "", err->msg);
}

/* A small closed ASCII STL (a tetrahedron, mm-sized as in CAD exports) for the mesh files
 * an exoskeleton description names: m.stl in the scratch folder. */
static inline void fuzz_write_stl(void) {
  static const char stl[] =
      "solid t\n"
      "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 40 0\nvertex 40 0 0\nendloop\nendfacet\n"
      "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 40 0 0\nvertex 0 0 40\nendloop\nendfacet\n"
      "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 40\nvertex 0 40 0\nendloop\nendfacet\n"
      "facet normal 1 1 1\nouter loop\nvertex 40 0 0\nvertex 0 40 0\nvertex 0 0 40\nendloop\nendfacet\n"
      "endsolid t\n";
  fuzz_write("m.stl", (const uint8_t *)stl, sizeof stl - 1);
}

/* Copy a file of the source tree (rel to the repository root) into the scratch folder as name. */
static inline void fuzz_copy(const char *rel, const char *name) {
  char src[4096];
  snprintf(src, sizeof src, "%s/%s", HEXI_FUZZ_SOURCE_DIR, rel);
  FILE *fp = fopen(src, "rb");
  if (!fp) {
    perror(src);
    abort();
  }
  static uint8_t buf[1 << 20];
  size_t n = fread(buf, 1, sizeof buf, fp);
  fclose(fp);
  fuzz_write(name, buf, n);
}

/* grf.mot in the scratch folder: three rows of two force plates (columns ground_force_v*,
 * ground_force_p*, ground_torque_* and the same with a 1_ prefix), as ExternalLoads name them. */
static inline void fuzz_write_grf(void) {
  static const char grf[] =
      "grf.mot\nversion=1\nnRows=3\nnColumns=19\ninDegrees=no\nendheader\n"
      "time\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\t"
      "ground_force_pz\tground_torque_x\tground_torque_y\tground_torque_z\t"
      "1_ground_force_vx\t1_ground_force_vy\t1_ground_force_vz\t1_ground_force_px\t1_ground_force_py\t"
      "1_ground_force_pz\t1_ground_torque_x\t1_ground_torque_y\t1_ground_torque_z\n"
      "0\t0\t350\t0\t0.1\t0\t0.1\t0\t0\t0\t0\t350\t0\t0.1\t0\t-0.1\t0\t0\t0\n"
      "0.5\t0\t360\t0\t0.1\t0\t0.1\t0\t0\t0\t0\t360\t0\t0.1\t0\t-0.1\t0\t0\t0\n"
      "1\t0\t370\t0\t0.1\t0\t0.1\t0\t0\t0\t0\t370\t0\t0.1\t0\t-0.1\t0\t0\t0\n";
  fuzz_write("grf.mot", (const uint8_t *)grf, sizeof grf - 1);
}

/* One exoskeleton file read by cadin_exo_read (the format from name's extension) and freed. */
static inline int fuzz_exo_read(const char *name, const uint8_t *data, size_t size) {
  const char *path = fuzz_write(name, data, size);
  cadin_exo *exo = NULL;
  hexi_error err = {0};
  cadin_exo_read(path, &exo, &err);
  fuzz_report(&err);
  cadin_exo_free(exo);
  return 0;
}

#endif
