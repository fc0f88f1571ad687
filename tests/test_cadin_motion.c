/* cad_in motions and external loads: .mot/.sto reading and its errors, ExternalLoads xml
 * with its force-plate file, the bundled squat's files. Every other file is written by the
 * test. (Filtering and differentiation: test_body_motion.c.) */
#include "support.h"

#include "cad_in/cad_in.h"

#include <stdlib.h>
#include <string.h>

#define PI HEXI_PI

static cadin_motion *read_ok(const char *path) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_motion *m = NULL;
  hexi_status st = cadin_motion_read(path, &m, &err);
  if (st) fprintf(stderr, "unexpected error: %s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_non_null(m);
  return m;
}

/* Reading text from a file must fail with HEXI_EINPUT naming the file and saying needle. */
static void read_fails(const char *name, const char *text, const char *needle) {
  const char *path = test_tmp(name);
  test_write_text(path, text);
  hexi_error err;
  hexi_error_clear(&err);
  cadin_motion *m = (cadin_motion *)&err;
  assert_int_equal(cadin_motion_read(path, &m, &err), HEXI_EINPUT);
  assert_null(m);
  if (!strstr(err.msg, path) || !strstr(err.msg, needle)) fprintf(stderr, "message: %s\n", err.msg);
  assert_non_null(strstr(err.msg, path));
  assert_non_null(strstr(err.msg, needle));
}

/* A motion in memory: one column sampled at fs from t0, values from fn. */
static const char *good_mot =
    "Coordinates\n"
    "version=1\n"
    "nRows=3\n"
    "nColumns=3\n"
    "inDegrees=yes\n"
    "\n"
    "Units are S.I. units (second, meters, Newtons, ...)\n"
    "endheader\n"
    "time\tknee_angle_r\tpelvis_tx\t\n"
    "      0.00000000\t     -10.00000000\t       0.5\n"
    "      0.01000000\t      20.00000000\t       0.6\n"
    "      0.02000000\t      90.00000000\t       0.7\n";

static void test_read_mot(void **state) {
  const char *path = test_tmp("good.mot");
  test_write_text(path, good_mot);
  cadin_motion *m = read_ok(path);
  assert_int_equal(m->nrow, 3);
  assert_int_equal(m->ncol, 2);
  assert_int_equal(m->in_degrees, 1);
  assert_int_equal(m->version, 1);
  assert_string_equal(m->col_name[0], "knee_angle_r");
  assert_string_equal(m->col_name[1], "pelvis_tx");
  assert_int_equal(cadin_motion_column(m, "pelvis_tx"), 1);
  assert_int_equal(cadin_motion_column(m, "hip_flexion_r"), -1);
  assert_true(fabs(m->time[2] - 0.02) < 1e-15);
  assert_true(fabs(m->value[2 * 2 + 0] - 90.0) < 1e-15);
  const char *need[] = {"pelvis_tx", "knee_angle_r"}, *more[] = {"knee_angle_r", "hip_flexion_r"};
  int col[2];
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(cadin_motion_columns(m, 2, need, col, &err), HEXI_OK);
  assert_true(col[0] == 1 && col[1] == 0);
  assert_int_equal(cadin_motion_columns(m, 2, more, col, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, path));
  assert_non_null(strstr(err.msg, "'hip_flexion_r'"));
  int rotational[2] = {1, 0};
  cadin_motion_to_radians(m, rotational);
  assert_int_equal(m->in_degrees, 0);
  assert_true(fabs(m->value[2 * 2 + 0] - PI / 2) < 1e-15);
  assert_true(fabs(m->value[2 * 2 + 1] - 0.7) < 1e-15);
  cadin_motion_to_radians(m, rotational); /* a second call changes nothing */
  assert_true(fabs(m->value[2 * 2 + 0] - PI / 2) < 1e-15);
  cadin_motion_free(m);

  /* Whitespace-separated .sto without inDegrees (OpenSim's default: no). */
  path = test_tmp("spaces.sto");
  test_write_text(path, "name\nendheader\ntime a b\n0 1 2\n1 3 4\n");
  m = read_ok(path);
  assert_int_equal(m->in_degrees, 0);
  assert_int_equal(m->ncol, 2);
  assert_true(m->value[3] == 4.0);
  cadin_motion_free(m);
}

static void test_read_errors(void **state) {
  read_fails("nan.mot", "x\nendheader\ntime\tq\n0\t1\n0.01\tnan\n0.02\t3\n", ":5:");
  read_fails("nan2.mot", "x\nendheader\ntime\tq\n0\t1\n0.01\tNaN\n", "not a finite number");
  read_fails("notime.mot", "x\nendheader\nt\tq\n0\t1\n1\t2\n", "'time'");
  read_fails("order.mot", "x\nendheader\ntime\tq\n0\t1\n0.02\t1\n0.01\t1\n", ":6:");
  read_fails("order2.mot", "x\nendheader\ntime\tq\n0\t1\n0\t1\n", "strictly increasing");
  read_fails("cols.mot", "x\nendheader\ntime\tq\tr\n0\t1\t2\n0.01\t1\n", ":5: 2 values");
  read_fails("twice.mot", "x\nendheader\ntime\tq\tq\n0\t1\t2\n1\t2\t3\n", ":3: column 'q' appears twice");
  read_fails("onerow.mot", "x\nendheader\ntime\tq\n0\t1\n", "at least 2");
  read_fails("noend.mot", "x\ntime\tq\n0\t1\n1\t2\n", "endheader");
  read_fails("deg.mot", "inDegrees=maybe\nendheader\ntime\tq\n0\t1\n1\t2\n", ":1:");
  hexi_error err;
  hexi_error_clear(&err);
  cadin_motion *m = NULL;
  assert_int_equal(cadin_motion_read(test_tmp("does-not-exist.mot"), &m, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "does-not-exist.mot"));
}

/* ---------------------------------------------------------------- external loads */

static const char *grf_mot =
    "subject01_walk1_grf.mot\nversion=1\nnRows=3\nnColumns=10\ninDegrees=no\nendheader\n"
    "time\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\tground_force_pz\t"
    "ground_torque_x\tground_torque_y\tground_torque_z\n"
    "0.0\t10\t700\t-5\t0.1\t0\t0.2\t0\t1.5\t0\n"
    "0.1\t12\t710\t-4\t0.12\t0\t0.2\t0\t1.6\t0\n"
    "0.2\t14\t720\t-3\t0.14\t0\t0.2\t0\t1.7\t0\n";

static void write_loads(const char *xml_name, const char *datafile, const char *torque_id) {
  char text[4096];
  snprintf(text, sizeof text,
           "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
           "<OpenSimDocument Version=\"30000\">\n"
           "  <ExternalLoads name=\"loads\">\n"
           "    <objects>\n"
           "      <ExternalForce name=\"right\">\n"
           "        <isDisabled>false</isDisabled>\n"
           "        <applied_to_body>calcn_r</applied_to_body>\n"
           "        <force_expressed_in_body>ground</force_expressed_in_body>\n"
           "        <point_expressed_in_body>ground</point_expressed_in_body>\n"
           "        <force_identifier>ground_force_v</force_identifier>\n"
           "        <point_identifier>ground_force_p</point_identifier>\n"
           "        <torque_identifier>%s</torque_identifier>\n"
           "        <data_source_name>Unassigned</data_source_name>\n"
           "      </ExternalForce>\n"
           "      <ExternalForce name=\"off\">\n"
           "        <isDisabled>true</isDisabled>\n"
           "        <applied_to_body>calcn_l</applied_to_body>\n"
           "        <force_identifier>l_ground_force_v</force_identifier>\n"
           "      </ExternalForce>\n"
           "    </objects>\n"
           "    <groups />\n"
           "    <datafile>%s</datafile>\n"
           "    <lowpass_cutoff_frequency_for_load_kinematics>6</lowpass_cutoff_frequency_for_load_kinematics>\n"
           "  </ExternalLoads>\n"
           "</OpenSimDocument>\n",
           torque_id, datafile);
  test_write_text(test_tmp(xml_name), text);
}

static void test_external_loads(void **state) {
  /* The data file is named relative to the xml: give only its base name. */
  const char *grf = test_tmp("grf.mot");
  test_write_text(grf, grf_mot);
  const char *base = strrchr(grf, '/') + 1;
  write_loads("loads.xml", base, "ground_torque_");
  cadin_external_loads *l = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_external_loads_read(test_tmp("loads.xml"), &l, &err);
  if (st) fprintf(stderr, "unexpected error: %s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_int_equal(l->nforce, 1);
  const cadin_external_force *f = &l->force[0];
  assert_string_equal(f->name, "right");
  assert_string_equal(f->applied_to_body, "calcn_r");
  assert_string_equal(f->point_expressed_in_body, "ground");
  assert_true(l->lowpass_hz == 6.0);
  assert_int_equal(l->data->nrow, 3);
  /* Columns: vx vy vz px py pz tx ty tz are 0..8 after time. */
  for (int k = 0; k < 3; k++) {
    assert_int_equal(f->col_force[k], k);
    assert_int_equal(f->col_point[k], 3 + k);
    assert_int_equal(f->col_torque[k], 6 + k);
  }
  assert_true(l->data->value[2 * l->data->ncol + f->col_force[1]] == 720.0);
  const char *bodies[] = {"pelvis", "calcn_r"};
  hexi_error_clear(&err);
  assert_int_equal(cadin_external_loads_check_bodies(l, 2, bodies, &err), HEXI_OK);
  assert_int_equal(cadin_external_loads_check_bodies(l, 1, bodies, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "calcn_r"));
  assert_non_null(strstr(err.msg, "loads.xml:5:"));
  cadin_external_loads_free(l);

  /* Missing data file. */
  write_loads("nodata.xml", "missing_grf.mot", "ground_torque_");
  hexi_error_clear(&err);
  assert_int_equal(cadin_external_loads_read(test_tmp("nodata.xml"), &l, &err), HEXI_EINPUT);
  assert_null(l);
  assert_non_null(strstr(err.msg, "nodata.xml"));
  assert_non_null(strstr(err.msg, "missing_grf.mot"));
  /* Identifier whose columns the data lacks. */
  write_loads("noid.xml", base, "moment_");
  hexi_error_clear(&err);
  assert_int_equal(cadin_external_loads_read(test_tmp("noid.xml"), &l, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "noid.xml:5:"));
  assert_non_null(strstr(err.msg, "moment_x"));
  /* Not XML. */
  test_write_text(test_tmp("bad.xml"), "<ExternalLoads><objects>\n");
  hexi_error_clear(&err);
  assert_int_equal(cadin_external_loads_read(test_tmp("bad.xml"), &l, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "bad.xml"));
}

/* ---------------------------------------------------------------- bundled squat */

#define SQUAT_MASS 75.1646 /* kg, gait2392 unscaled (sum of its body masses) */
#define SQUAT_G 9.80665   /* m/s^2, ditto */

static void test_bundled_squat(void **state) {
  /* Every column of the bundled motion is a coordinate of the bundled model. */
  cadin_motion *m = read_ok(HEXI_DATA_DIR "/examples/motion/squat.mot");
  assert_int_equal(m->nrow, 401);
  assert_int_equal(m->ncol, 23);
  assert_int_equal(m->in_degrees, 1);
  char *osim = test_read_file(HEXI_DATA_DIR "/models/gait2392_thelen2003muscle.osim", NULL);
  assert_non_null(osim);
  for (int c = 0; c < m->ncol; c++) {
    char tag[CADIN_LABEL_MAX + 32];
    snprintf(tag, sizeof tag, "<Coordinate name=\"%s\"", m->col_name[c]);
    assert_non_null(strstr(osim, tag));
  }
  free(osim);

  cadin_external_loads *l = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_external_loads_read(HEXI_DATA_DIR "/examples/motion/squat_external_loads.xml", &l, &err);
  if (st) fprintf(stderr, "unexpected error: %s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_int_equal(l->nforce, 2);
  const char *bodies[] = {"pelvis", "calcn_r", "calcn_l"};
  assert_int_equal(cadin_external_loads_check_bodies(l, 3, bodies, &err), HEXI_OK);
  /* Over the whole (periodic) squat, which starts and ends at rest, the vertical ground
   * force averages m g (measured 4e-7 relative: the wrench comes from accelerations by
   * differences at 1 kHz, summed here over the 100 Hz rows). */
  const cadin_motion *d = l->data;
  double sum = 0;
  for (int r = 0; r + 1 < d->nrow; r++)
    for (int k = 0; k < l->nforce; k++) sum += d->value[(size_t)r * d->ncol + l->force[k].col_force[1]];
  assert_true(fabs(sum / (d->nrow - 1) - SQUAT_MASS * SQUAT_G) < 1e-6 * SQUAT_MASS * SQUAT_G);
  /* The plates as scripts/make-example-motion builds them: half the load on each foot, the
   * centres of pressure on the floor (y = 0) mirrored about the mid-sagittal plane, free
   * moments vertical. (That the loads balance the model's motion needs the model:
   * tests/test_cmd_id.c, id_squat_consistent.) */
  for (int r = 0; r < d->nrow; r++) {
    const double *row = d->value + (size_t)r * d->ncol;
    const cadin_external_force *a = &l->force[0], *b = &l->force[1];
    for (int c = 0; c < 3; c++) assert_true(fabs(row[a->col_force[c]] - row[b->col_force[c]]) < 1e-12);
    assert_true(fabs(row[a->col_point[0]] - row[b->col_point[0]]) < 1e-12);
    assert_true(fabs(row[a->col_point[1]]) < 1e-12 && fabs(row[b->col_point[1]]) < 1e-12);
    assert_true(fabs(row[a->col_point[2]] + row[b->col_point[2]]) < 1e-12 && row[a->col_point[2]] > 0.05);
    for (int c = 0; c < 3; c += 2) assert_true(fabs(row[a->col_torque[c]]) < 1e-12 && fabs(row[b->col_torque[c]]) < 1e-12);
  }
  cadin_external_loads_free(l);
  cadin_motion_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_read_mot),
      cmocka_unit_test(test_read_errors),
      cmocka_unit_test(test_external_loads),
      cmocka_unit_test(test_bundled_squat),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
