/* hexi id straight from OpenSim files: OpenSim's ID .sto header and columns, the joint
 * loads, the body positions, --muscles (and --reactions) on squat frames whose residuals
 * carry exactly what inverse dynamics leaves at the pelvis, the balance of the bundled squat
 * (its ground reaction against gait2392's motion), a coordinate out of its range, and bad
 * input with nothing written. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "body/body.h"


/* An ExternalLoads file with only the right plate of the bundled squat, at path: the
 * motion is then out of balance by the left foot's load, which the pelvis residuals carry. */
static void write_right_plate_only(const char *path) {
  char buf[8192];
  snprintf(buf, sizeof buf,
           "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\"><ExternalLoads name=\"x\"><objects>\n"
           "<ExternalForce name=\"right\"><applied_to_body>calcn_r</applied_to_body>"
           "<force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body>"
           "<force_identifier>ground_force_v</force_identifier><point_identifier>ground_force_p</point_identifier>"
           "<torque_identifier>ground_torque_</torque_identifier>"
           "</ExternalForce></objects><datafile>%s/examples/motion/squat_grf.mot</datafile></ExternalLoads></OpenSimDocument>\n",
           HEXI_DATA_DIR);
  test_write_text(path, buf);
}

/* hexi id --muscles on three squat frames with the left plate left out (so that the
 * residuals have work to do): every frame optimal, and the pelvis residuals carry exactly
 * what inverse dynamics leaves at the pelvis (whole-body balance fixes them: muscles and
 * reactions are internal): forces = pelvis_tx/ty_force, moment about the pelvis mass centre
 * plus the lever of the force to the pelvis origin = pelvis_tilt_moment. The muscles and
 * reactions files are hexi run's (muscles.csv/.json, reactions.csv/.json). */
static void id_muscles(void **state) {
  const char *out = test_tmp("squat_rec.sto"), *csv = test_tmp("squat_rec.csv"), *log = test_tmp("squat_rec.log"),
             *bod = test_tmp("squat_rec_bodies.csv"), *loads = test_tmp("squat_right_only.xml");
  write_right_plate_only(loads);
  char args[8192];
  const char *rcsv = test_tmp("squat_rec_reactions.csv");
  snprintf(args, sizeof args,
           "id --motion %s --external-loads %s --from 1 --to 1.02 -o %s --muscles %s --bodies %s --reactions %s", SQUAT,
           loads, out, csv, bod, rcsv);
  assert_int_equal(test_run_hexi(args, log), 0);
  size_t len;
  char *text = test_read_file(csv, &len);
  assert_non_null(text);
  int rows = 0, optimal = 0;
  for (char *p = strchr(text, '\n'); p && p[1]; p = strchr(p + 1, '\n')) {
    rows++;
    optimal += strncmp(strchr(p + 1, ',') + 1, "optimal,", 8) == 0;
  }
  assert_int_equal(rows, 3);
  assert_int_equal(optimal, 3);
  free(text);
  text = test_read_file(out, &len);
  char *row = strstr(text, "\n1.00000000\t");
  assert_non_null(row);
  double tau[7];
  char *p = row + 1;
  for (int i = 0; i < 7; i++) tau[i] = strtod(p, &p);
  free(text);
  double fx = test_csv_first(csv, "residual_pelvis_FX+_N") - test_csv_first(csv, "residual_pelvis_FX-_N");
  double fy = test_csv_first(csv, "residual_pelvis_FY+_N") - test_csv_first(csv, "residual_pelvis_FY-_N");
  double mz = test_csv_first(csv, "residual_pelvis_MZ+_Nm") - test_csv_first(csv, "residual_pelvis_MZ-_Nm");
  assert_true(test_csv_first(csv, "vas_lat_r_N") > 0.0);
  assert_close(fx, tau[4], 1e-6 * fabs(tau[4]) + 1e-6);
  assert_close(fy, tau[5], 1e-6 * fabs(tau[5]) + 1e-6);
  /* lever from the pelvis origin to its mass centre (the pelvis leans forward in the squat) */
  double cx = test_csv_first(bod, "pelvis_com_x_m") - test_csv_first(bod, "pelvis_x_m");
  double cy = test_csv_first(bod, "pelvis_com_y_m") - test_csv_first(bod, "pelvis_y_m");
  assert_true(fabs(cy) > 1e-3);
  assert_true(fabs(fy) > 100.0); /* the left foot's share of the weight */
  assert_close(mz + cx * fy - cy * fx, tau[1], 1e-6 * fabs(tau[1]));
  /* the knee's reaction with the muscles presses harder than the net joint load */
  assert_true(test_csv_first(rcsv, "knee_r_tibia_compression_N") > test_csv_first(rcsv, "knee_r_net_tibia_compression_N"));
  /* the same frames as JSON: the unknowns once, then forces and activations per frame */
  const char *js = test_tmp("squat_rec.json"), *rjs = test_tmp("squat_rec_reactions.json");
  snprintf(args, sizeof args, "id --motion %s --external-loads %s --from 1 --to 1.02 -o %s --muscles %s --reactions %s --quiet",
           SQUAT, loads, out, js, rjs);
  assert_int_equal(test_run_hexi(args, log), 0);
  text = test_read_file(js, &len);
  cJSON *doc = cJSON_Parse(text);
  free(text);
  assert_non_null(doc);
  cJSON *frames = cJSON_GetObjectItem(doc, "frames"), *names = cJSON_GetObjectItem(doc, "unknowns");
  assert_int_equal(cJSON_GetArraySize(frames), 3);
  cJSON *first = cJSON_GetArrayItem(frames, 0);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(first, "force")), cJSON_GetArraySize(names));
  assert_string_equal(cJSON_GetObjectItem(first, "status")->valuestring, "optimal");
  int mu = -1;
  for (int i = 0; i < cJSON_GetArraySize(names); i++)
    if (strcmp(cJSON_GetObjectItem(cJSON_GetArrayItem(names, i), "name")->valuestring, "vas_lat_r") == 0) mu = i;
  assert_true(mu >= 0);
  assert_close(cJSON_GetArrayItem(cJSON_GetObjectItem(first, "force"), mu)->valuedouble, test_csv_first(csv, "vas_lat_r_N"),
               1e-6);
  cJSON_Delete(doc);
  text = test_read_file(rjs, &len);
  doc = cJSON_Parse(text);
  free(text);
  assert_non_null(doc);
  cJSON *knee = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "frames"), 0), "joints"),
                                    "knee_r");
  assert_non_null(cJSON_GetObjectItem(knee, "tibia_compression_N"));
  /* --reactions without --muscles is a usage error, nothing written */
  const char *lone = test_tmp("lone_reactions.csv");
  snprintf(args, sizeof args, "id --motion %s -o %s --reactions %s", SQUAT, out, lone);
  assert_int_equal(test_run_hexi(args, log), 2);
  assert_false(test_file_exists(lone));
  cJSON_Delete(doc);
}

/* hexi id on the bundled squat: OpenSim's ID header and columns, one row per motion row in
 * [--from, --to], and a model lacking a loads body is bad input with nothing written. */
static void id_sto(void **state) {
  const char *out = test_tmp("squat_id.sto"), *log = test_tmp("squat_id.log");
  char args[8192];
  snprintf(args, sizeof args, "id --motion %s --external-loads %s --from 1 --to 2 -o %s", SQUAT, SQUAT_LOADS, out);
  assert_int_equal(test_run_hexi(args, log), 0);
  size_t len;
  char *text = test_read_file(out, &len);
  assert_non_null(text);
  assert_true(strncmp(text, "Inverse Dynamics Generalized Forces\nversion=1\nnRows=101\nnColumns=24\ninDegrees=no\n"
                            "endheader\ntime\tpelvis_tilt_moment\t",
                      strlen("Inverse Dynamics Generalized Forces\nversion=1\nnRows=101\nnColumns=24\ninDegrees=no\n"
                             "endheader\ntime\tpelvis_tilt_moment\t")) == 0);
  assert_non_null(strstr(text, "\tpelvis_tx_force\tpelvis_ty_force\tpelvis_tz_force\thip_flexion_r_moment\t"));
  assert_non_null(strstr(text, "\tknee_angle_r_moment\t"));
  int lines = 0;
  for (char *p = text; *p; p++) lines += *p == '\n';
  assert_int_equal(lines, 7 + 101);
  /* the vertical residual force at the pelvis is small: the plates carry m g and the
   * accelerations (id_squat_consistent checks every frame and every residual tightly) */
  char *row = strstr(text, "\n1.50000000\t");
  assert_non_null(row);
  double v[24];
  char *p = row + 1;
  for (int i = 0; i < 24; i++) v[i] = strtod(p, &p);
  double mg = 75.1646 * 9.80665;
  assert_true(fabs(v[5]) < 0.05 * mg);
  free(text);
  /* joint loads: standing at t = 0 the right ankle pushes the tibia up with the plate's
   * 368.556 N less the foot's weight (talus, calcaneus, toes 1.5666 kg), within what the
   * filtered foot accelerations add */
  const char *jl = test_tmp("squat_joint_loads.csv");
  snprintf(args, sizeof args, "id --motion %s --external-loads %s --to 0.5 -o %s --joint-loads %s", SQUAT, SQUAT_LOADS,
           out, jl);
  assert_int_equal(test_run_hexi(args, log), 0);
  text = test_read_file(jl, &len);
  assert_non_null(text);
  char *hdr_end = strchr(text, '\n');
  assert_non_null(hdr_end);
  *hdr_end = 0;
  int col = -1, ncol = 0;
  for (char *tok = strtok(text, ","); tok; tok = strtok(NULL, ","), ncol++)
    if (strcmp(tok, "ankle_r_tibia_compression_N") == 0) col = ncol;
  assert_true(col > 0);
  assert_non_null(strstr(hdr_end + 1, "\n"));
  p = hdr_end + 1;
  for (int i = 0; i <= col; i++) {
    v[0] = strtod(p, &p);
    if (*p == ',') p++;
  }
  assert_close(v[0], 368.55643865 - 1.5666 * 9.80665, 1.0);
  free(text);
  /* a loads file naming a body the model lacks */
  const char *xml = test_tmp("bad_loads.xml"), *bad_out = test_tmp("bad.sto");
  char buf[8192];
  snprintf(buf, sizeof buf,
           "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\"><ExternalLoads name=\"x\"><objects>\n"
           "<ExternalForce name=\"right\"><applied_to_body>nobody</applied_to_body>"
           "<force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body>"
           "<force_identifier>ground_force_v</force_identifier><point_identifier>ground_force_p</point_identifier>"
           "</ExternalForce></objects><datafile>%s/examples/motion/squat_grf.mot</datafile></ExternalLoads></OpenSimDocument>\n",
           HEXI_DATA_DIR);
  test_write_text(xml, buf);
  snprintf(args, sizeof args, "id --motion %s --external-loads %s -o %s", SQUAT, xml, bad_out);
  assert_int_equal(test_run_hexi(args, log), 2);
  assert_false(test_file_exists(bad_out));
}

/* A table of numbers from a CSV file or an OpenSim .sto (tab-separated after "endheader");
 * a cell that is not a number (the status column) reads as NAN. */
typedef struct table {
  int ncol, nrow;
  char *text;   /* the file, cut into the names */
  char **name;  /* (ncol) */
  double *v;    /* row by row (nrow x ncol) */
} table;

static void table_read(const char *path, table *t) {
  size_t len;
  t->text = test_read_file(path, &len);
  assert_non_null(t->text);
  char *p = strstr(t->text, "endheader\n");
  p = p ? p + strlen("endheader\n") : t->text;
  const char *sep = strchr(p, '\t') && strchr(p, '\t') < strchr(p, '\n') ? "\t" : ",";
  char *end = strchr(p, '\n');
  assert_non_null(end);
  *end = 0;
  t->ncol = 1;
  for (char *c = p; *c; c++) t->ncol += *c == *sep;
  t->name = calloc((size_t)t->ncol, sizeof *t->name);
  assert_non_null(t->name);
  int k = 0;
  for (char *tok = strtok(p, sep); tok && k < t->ncol; tok = strtok(NULL, sep)) t->name[k++] = tok;
  t->nrow = 0;
  for (char *c = end + 1; *c; c++) t->nrow += *c == '\n';
  t->v = calloc((size_t)t->nrow * (size_t)t->ncol + 1, sizeof *t->v);
  assert_non_null(t->v);
  char *q = end + 1;
  for (int r = 0; r < t->nrow; r++)
    for (int c = 0; c < t->ncol; c++) {
      char *after;
      double x = strtod(q, &after);
      t->v[(size_t)r * t->ncol + c] = after == q ? NAN : x;
      q = after + strcspn(after, ",\t\n");
      if (*q) q++;
    }
}

static int table_col(const table *t, const char *name) {
  for (int c = 0; c < t->ncol; c++)
    if (strcmp(t->name[c], name) == 0) return c;
  fail_msg("no column %s", name);
  return -1;
}

static double table_at(const table *t, int row, const char *name) {
  return t->v[(size_t)row * t->ncol + table_col(t, name)];
}

static void table_free(table *t) {
  free(t->text);
  free(t->name);
  free(t->v);
}

/* The bundled squat's ground reaction balances gait2392's motion: scripts/make-example-motion
 * builds it from the wrench that hexi id needs at the pelvis with no loads (motion sampled at
 * 1 kHz, no filter). Run as users run it — 100 Hz rows, the default 6 Hz filter — the six
 * pelvis residuals stay below SQUAT_RESIDUAL_N and SQUAT_RESIDUAL_NM over the whole record
 * (measured 0.28 N and 0.017 N m; the squat bundled before had 22 N and 176 N m). Not zero:
 * the filter takes a little off the motion's harmonics, and differences at 100 Hz are not
 * those at 1 kHz (0.02 N without the filter). Every centre of pressure lies between the heel
 * (calcn origin) and the metatarsophalangeal joint (toes origin) of its foot (--bodies), and
 * at the bottom of the squat the muscles carry the load within their strength: every frame
 * optimal, residual activations below SQUAT_RESIDUAL_N / BODY_RESIDUAL_FORCE (measured 0.0016). */
#define SQUAT_RESIDUAL_N 1.0   /* N, pelvis_t*_force: 1.4e-3 of body weight */
#define SQUAT_RESIDUAL_NM 0.1  /* N m, pelvis rotational moments */
static void id_squat_consistent(void **state) {
  const char *out = test_tmp("squat_all.sto"), *bod = test_tmp("squat_bodies.csv"), *log = test_tmp("squat_all.log");
  char args[8192];
  snprintf(args, sizeof args, "id --motion %s --external-loads %s -o %s --bodies %s", SQUAT, SQUAT_LOADS, out, bod);
  assert_int_equal(test_run_hexi(args, log), 0);
  table id, b, grf;
  table_read(out, &id);
  table_read(bod, &b);
  table_read(HEXI_DATA_DIR "/examples/motion/squat_grf.mot", &grf);
  assert_int_equal(id.nrow, 401);
  assert_int_equal(b.nrow, 401);
  assert_int_equal(grf.nrow, 401);
  static const char *const force[] = {"pelvis_tx_force", "pelvis_ty_force", "pelvis_tz_force"};
  static const char *const moment[] = {"pelvis_tilt_moment", "pelvis_list_moment", "pelvis_rotation_moment"};
  double f_worst = 0, m_worst = 0, fy_min = INFINITY;
  for (int r = 0; r < id.nrow; r++) {
    for (int k = 0; k < 3; k++) {
      f_worst = fmax(f_worst, fabs(table_at(&id, r, force[k])));
      m_worst = fmax(m_worst, fabs(table_at(&id, r, moment[k])));
    }
    /* the centres of pressure under the feet */
    static const char *const side[2][3] = {{"ground_force_px", "calcn_r_x_m", "toes_r_x_m"},
                                           {"1_ground_force_px", "calcn_l_x_m", "toes_l_x_m"}};
    for (int s = 0; s < 2; s++) {
      double x = table_at(&grf, r, side[s][0]);
      assert_true(x > table_at(&b, r, side[s][1]) && x < table_at(&b, r, side[s][2]));
    }
    fy_min = fmin(fy_min, table_at(&grf, r, "ground_force_vy"));
  }
  const double weight = 75.1646 * 9.80665; /* N, gait2392 */
  assert_true(fy_min > 0.3 * weight / 2);   /* each plate carries a share of the body: the test is not empty */
  assert_true(f_worst < SQUAT_RESIDUAL_N);
  assert_true(m_worst < SQUAT_RESIDUAL_NM);
  table_free(&id);
  table_free(&b);
  table_free(&grf);
  /* the bottom of the squat with the muscles */
  const char *mus = test_tmp("squat_bottom.csv");
  snprintf(args, sizeof args, "id --motion %s --external-loads %s --from 1.98 --to 2.02 -o %s --muscles %s", SQUAT,
           SQUAT_LOADS, out, mus);
  assert_int_equal(test_run_hexi(args, log), 0);
  table m;
  table_read(mus, &m);
  assert_int_equal(m.nrow, 5);
  size_t len;
  char *text = test_read_file(mus, &len);
  int optimal = 0;
  for (char *p = strstr(text, ",optimal,"); p; p = strstr(p + 1, ",optimal,")) optimal++;
  free(text);
  assert_int_equal(optimal, 5);
  double res_max = 0, mus_max = 0;
  for (int r = 0; r < m.nrow; r++)
    for (int c = 0; c < m.ncol; c++) {
      const char *n = m.name[c];
      size_t nl = strlen(n);
      if (nl < 11 || strcmp(n + nl - 11, "_activation")) continue;
      double a = m.v[(size_t)r * m.ncol + c];
      if (strncmp(n, "residual_", 9) == 0) res_max = fmax(res_max, a);
      else mus_max = fmax(mus_max, a);
    }
  table_free(&m);
  assert_true(res_max < SQUAT_RESIDUAL_N / BODY_RESIDUAL_FORCE);
  assert_true(mus_max > 0.1 && mus_max < 1.0); /* the muscles work, within strength: measured 0.81 (quadratus femoris) */
}

/* A knee angle outside gait2392's range (-120 .. 10 deg) is a warning naming the
 * coordinate; the output is still written. */
static void id_range_warning(void **state) {
  body_model *m = test_load_model(GAIT2392, NULL);
  static char text[16384];
  size_t at = (size_t)snprintf(text, sizeof text, "range\nversion=1\nnRows=5\nnColumns=%d\ninDegrees=yes\nendheader\ntime",
                               m->ncoord + 1);
  for (int c = 0; c < m->ncoord; c++) at += (size_t)snprintf(text + at, sizeof text - at, "\t%s", m->coord_name[c]);
  for (int r = 0; r < 5; r++) {
    at += (size_t)snprintf(text + at, sizeof text - at, "\n%g", 0.01 * r);
    for (int c = 0; c < m->ncoord; c++)
      at += (size_t)snprintf(text + at, sizeof text - at, "\t%g", strcmp(m->coord_name[c], "knee_angle_r") ? 0.0 : 30.0);
  }
  snprintf(text + at, sizeof text - at, "\n");
  body_model_destroy(m);
  const char *mot = test_tmp("range.mot"), *out = test_tmp("range.sto"), *log = test_tmp("range.log");
  test_write_text(mot, text);
  char args[8192];
  snprintf(args, sizeof args, "id --motion %s -o %s", mot, out);
  assert_int_equal(test_run_hexi(args, log), 0);
  size_t len;
  char *msg = test_read_file(log, &len);
  assert_non_null(msg);
  assert_non_null(strstr(msg, "coordinate 'knee_angle_r' reaches 30 .. 30 deg, outside its range"));
  assert_null(strstr(msg, "inDegrees"));
  free(msg);
  assert_true(test_file_exists(out));
  /* the same numbers without the inDegrees line: radians (OpenSim's default), 30 rad = 1719 deg,
   * and a hint that they look like degrees; with inDegrees=no said outright, no hint */
  for (int said = 1; said >= 0; said--) {
    char *hdr = strstr(text, said ? "inDegrees=yes\n" : "inDegrees=no \n");
    if (said) memcpy(hdr, "inDegrees=no \n", 14);
    else memmove(hdr, hdr + 14, strlen(hdr + 14) + 1);
    test_write_text(mot, text);
    remove(out);
    assert_int_equal(test_run_hexi(args, log), 0);
    msg = test_read_file(log, NULL);
    assert_non_null(strstr(msg, "coordinate 'knee_angle_r' reaches 1719 .. 1719 deg, outside its range"));
    if (said) {
      assert_null(strstr(msg, "look like degrees"));
    } else if (!strstr(msg, "has no inDegrees line, so its angles are read as radians (OpenSim's default), but "
                       "these look like degrees: add inDegrees=yes")) {
      fail_msg("no hint in '%s'", msg);
    }
    free(msg);
    assert_true(test_file_exists(out));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(id_sto),
      cmocka_unit_test(id_muscles),
      cmocka_unit_test(id_range_warning),
      cmocka_unit_test(id_squat_consistent),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
