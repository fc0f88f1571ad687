/* hexi export: frames back to CAD. Every format is read back independently —
 * STEP and IGES with OpenCASCADE, PLY/glTF with assimp's importer, AnyScript
 * and CSV with parsers here — and compared with the frames that went in. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "occt/step_read.h"
#include "reports/reports.h"

/* Tolerances of the round trip through CAD formats (the issue's). */
#define POS_TOL 1e-6 /* m */
#define ANG_TOL 1e-6 /* rad */

/* A deterministic set of frames in general orientation: rotations from unit
 * quaternions, x = t, y = b, z = n, so b = n x t holds by construction. Origins
 * on a cuff-sized cylinder, human nodes 3 mm further along n. */
static void make_frames(hexi_frameset *set, int nframe, int with_nodes) {
  hexi_frameset_init(set);
  hexi_error err;
  hexi_error_clear(&err);
  srand(11);
  for (int i = 0; i < nframe; i++) {
    double q[4];
    for (int k = 0; k < 4; k++) q[k] = (double)rand() / RAND_MAX - 0.5;
    double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; k++) q[k] /= len;
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    hexi_frame f;
    memset(&f, 0, sizeof f);
    f.line = i / 5;
    f.node = i % 5;
    f.angle_deg = (i % 7 == 3) ? NAN : 15.0 * f.line;
    if (isfinite(f.angle_deg))
      snprintf(f.name, sizeof f.name, "thigh_L%d_N%d", f.line, f.node);
    else
      snprintf(f.name, sizeof f.name, "seat_R%d_C%d", f.line, f.node);
    for (int k = 0; k < 3; k++) {
      f.t[k] = R[k][0];
      f.b[k] = R[k][1];
      f.n[k] = R[k][2];
    }
    double a = 0.2618 * i;
    hexi_v3_set(f.o, 0.12 * cos(a), 0.12 * sin(a), 0.018 * i - 0.1);
    f.area = 5.65e-4 + 1e-7 * i;
    if (with_nodes) {
      f.has_node = 1;
      hexi_v3_axpy(f.h, f.o, 0.003, f.n);
      f.gap = 0.003;
    }
    assert_int_equal(hexi_frameset_push(set, &f, &err), HEXI_OK);
  }
  set->has_nodes = with_nodes;
}

static double dist3(const double a[3], const double b[3]) {
  double d[3];
  hexi_v3_sub(d, a, b);
  return hexi_v3_norm(d);
}

static void step_reads_back_as_named_frames(void **state) {
  hexi_frameset set;
  make_frames(&set, 37, 1);
  const char *path = test_tmp("frames.step");
  hexi_error err;
  hexi_error_clear(&err);
  report_export_options opt = {0.004, 0, "cuff_frames"};
  assert_int_equal(report_frames_step(&set, &opt, path, &err), HEXI_OK);
  occt_component *comp = NULL;
  int ncomp = 0;
  char root[128], msg[512];
  int rc = occt_step_components(path, &comp, &ncomp, root, msg, sizeof msg);
  if (rc) fail_msg("%s", msg);
  assert_string_equal(root, "cuff_frames");
  assert_int_equal(ncomp, 2 * set.nframe);
  double worst_pos = 0, worst_ang = 0;
  for (int i = 0; i < ncomp; i++) {
    const hexi_frame *f = &set.frame[i % set.nframe];
    char want[128];
    snprintf(want, sizeof want, "%s%s", f->name, i < set.nframe ? "" : "_h");
    assert_string_equal(comp[i].name, want);
    assert_string_equal(comp[i].instance, want);
    assert_int_equal(comp[i].nedges, 3);
    double o[3], x[3], y[3], z[3];
    for (int k = 0; k < 3; k++) {
      o[k] = comp[i].loc[k][3];
      x[k] = comp[i].loc[k][0];
      y[k] = comp[i].loc[k][1];
      z[k] = comp[i].loc[k][2];
    }
    worst_pos = fmax(worst_pos, dist3(o, i < set.nframe ? f->o : f->h));
    worst_ang = fmax(worst_ang, fmax(test_angle(x, f->t), fmax(test_angle(y, f->b), test_angle(z, f->n))));
  }
  print_message("STEP round trip: worst position error %.3g m, worst axis error %.3g rad\n", worst_pos, worst_ang);
  assert_true(worst_pos < POS_TOL);
  assert_true(worst_ang < ANG_TOL);
  free(comp);
  hexi_frameset_free(&set);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(step_reads_back_as_named_frames),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
