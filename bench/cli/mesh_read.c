/* build/bench/mesh_read [--repeat N] FILE...: milliseconds to read each mesh with
 * cadin_mesh_load in hexi's own process (HEXI_MESH_IN_PROCESS=1) and in the child
 * process hexi uses by default, median of N reads each (docs/performance.md, "Mesh
 * reading in a child process"). The two ways alternate, so drift hits both alike. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* One read in ms; -1 on error (printed). */
static double read_ms(const char *path, int in_process) {
  if (in_process)
    setenv("HEXI_MESH_IN_PROCESS", "1", 1);
  else
    unsetenv("HEXI_MESH_IN_PROCESS");
  hexi_error err;
  hexi_error_clear(&err);
  hexi_mesh *m = NULL;
  double t0 = hexi_now();
  hexi_status st = cadin_mesh_load(path, NULL, &m, &err);
  double ms = 1000 * (hexi_now() - t0);
  hexi_mesh_free(m);
  if (st) {
    fprintf(stderr, "mesh_read: error: %s\n", err.msg);
    return -1;
  }
  return ms;
}

int main(int argc, char **argv) {
  int repeat = 21, first = 1;
  if (argc > 2 && !strcmp(argv[1], "--repeat")) {
    repeat = atoi(argv[2]);
    first = 3;
  }
  if (first >= argc || repeat < 1) {
    fprintf(stderr, "usage: mesh_read [--repeat N (21)] FILE...\n");
    return 2;
  }
  hexi_log_set_quiet(1);
  double *in = malloc(sizeof(double) * (size_t)repeat), *child = malloc(sizeof(double) * (size_t)repeat);
  if (!in || !child) return 1;
  printf("%-28s %10s %10s %10s %10s\n", "file", "triangles", "in-proc ms", "child ms", "extra ms");
  for (int f = first; f < argc; f++) {
    hexi_error err;
    hexi_error_clear(&err);
    hexi_mesh *m = NULL;
    if (cadin_mesh_load(argv[f], NULL, &m, &err)) {
      fprintf(stderr, "mesh_read: error: %s\n", err.msg);
      return err.status;
    }
    int ntri = m->ntri;
    hexi_mesh_free(m);
    for (int r = 0; r < repeat; r++) {
      if ((in[r] = read_ms(argv[f], 1)) < 0 || (child[r] = read_ms(argv[f], 0)) < 0) return 2;
    }
    double a = median(in, repeat), b = median(child, repeat);
    const char *base = strrchr(argv[f], '/');
    printf("%-28s %10d %10.2f %10.2f %10.2f\n", base ? base + 1 : argv[f], ntri, a, b, b - a);
  }
  free(in);
  free(child);
  return 0;
}
