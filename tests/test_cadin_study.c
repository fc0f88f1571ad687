/* The study file reader (cadin_study_read): every key with its unit conversion, what is left
 * unset, bad input with its file and line; the contact keys and the pressure-map reader. (The
 * study compiled and run: test_study.c; the commands: test_cmd_study.c.) */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"

#define DEG HEXI_DEG
#define EXACT 1e-12     /* relative: numbers that are only converted */

/* Read text as a study and expect HEXI_EINPUT with "<file>:<line>:" and want in the message. */
static void read_bad(const char *text, int line, const char *want) {
  const char *path = test_tmp("bad.yaml");
  test_write_text(path, text);
  cadin_study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(cadin_study_read(path, &s, &err), HEXI_EINPUT);
  assert_null(s);
  char where[4200];
  snprintf(where, sizeof where, "%s:%d:", path, line);
  if (!strstr(err.msg, where) || !strstr(err.msg, want)) fprintf(stderr, "message: %s\nwanted %s ... %s\n", err.msg, where, want);
  assert_non_null(strstr(err.msg, where));
  assert_non_null(strstr(err.msg, want));
}

/* Every key, in millimetres: values converted once, rails applied, attachments resolved. */
static void reader_every_key(void **state) {
  (void)state;
  const char *exo_motion = test_tmp("exo.mot");
  test_write_text(exo_motion, "exo\nendheader\ntime\tknee\n0\t0\n1\t10\n");
  char text[8192];
  snprintf(text, sizeof text,
           "name: every_key\n"
           "length_unit: mm\n"
           "model: %s\n"
           "subject: {height: 1.62, mass: 58.5, fat: 0.31, sex: female}\n"
           "posture: {hip_flexion_r: 30, pelvis_ty: 900}\n"
           "motion:\n"
           "  file: %s\n"
           "  external_loads: %s\n"
           "  lowpass: 8\n"
           "  from: 0.5\n"
           "  to: 1.5\n"
           "loads:\n"
           "  - {name: toolbox, body: torso, mass: 5, point: [100, 300, 0]}\n"
           "  - {body: torso, force: [20, 0, -5], torque: [0, 1, 0], point: [0, 400, 0], frame: body}\n"
           "exoskeleton:\n"
           "  file: %s\n"
           "  placement: prescribed\n"
           "  motion: %s\n"
           "  rails: {shank_rail: 20}\n"
           "  attachments:\n"
           "    - frame: thigh_cuff_centre\n"
           "      body: femur_r\n"
           "      xyz: [50, -200, 0]\n"
           "      rpy: [-90, 0, 0]\n"
           "      misalignment: {xyz: [20, 0, 0], rpy: [0, 0, 5]}\n"
           "      constrain: [tx, rz]\n"
           "recruitment:\n"
           "  solver: ipopt\n"
           "  criterion: minmax\n"
           "  actuator_strength: 250\n"
           "  residuals: {force: 5, moment: 7, body: torso}\n",
           GAIT2392, SQUAT, SQUAT_LOADS, KNEE_EXO, exo_motion);
  cadin_study *s = test_read_study("every.yaml", text);
  assert_string_equal(s->name, "every_key");
  assert_string_equal(s->model, GAIT2392);
  assert_true(s->has_subject && s->female);
  assert_close(s->height_m, 1.62, 0);
  assert_close(s->mass_kg, 58.5, 0);
  assert_close(s->fat_fraction, 0.31, 0);
  assert_close(s->length_scale, 1e-3, 0);
  assert_int_equal(s->nposture, 2);
  assert_string_equal(s->posture[0].name, "hip_flexion_r");
  assert_close(s->posture[0].value_rad, 30 * DEG, EXACT);
  assert_close(s->posture[1].value_m, 0.9, EXACT);
  assert_int_equal(s->posture[1].line, 5);
  assert_string_equal(s->motion, SQUAT);
  assert_string_equal(s->external_loads, SQUAT_LOADS);
  assert_close(s->lowpass_hz, 8, 0);
  assert_close(s->t_from, 0.5, 0);
  assert_close(s->t_to, 1.5, 0);
  assert_int_equal(s->nload, 2);
  const cadin_study_load *l = s->load;
  assert_string_equal(l[0].name, "toolbox");
  assert_int_equal(l[0].type, CADIN_LOAD_POINT_MASS);
  assert_close(l[0].mass, 5, 0);
  assert_close(l[0].point[0], 0.1, EXACT);
  assert_close(l[0].point[1], 0.3, EXACT);
  assert_int_equal(l[0].line, 13);
  assert_string_equal(l[1].name, "load2");
  assert_int_equal(l[1].type, CADIN_LOAD_FORCE);
  assert_int_equal(l[1].in_ground, 0);
  assert_close(l[1].force[0], 20, 0);
  assert_close(l[1].force[2], -5, 0);
  assert_close(l[1].torque[1], 1, 0);
  assert_close(l[1].point[1], 0.4, EXACT);
  assert_non_null(s->exo);
  assert_string_equal(s->exo_file, KNEE_EXO);
  assert_int_equal(s->placement, CADIN_EXO_PRESCRIBED);
  assert_string_equal(s->exo_motion, exo_motion);
  int rail = -1;
  for (int j = 0; j < s->exo->njoint; j++)
    if (!strcmp(s->exo->joint[j].name, "shank_rail")) rail = j;
  assert_true(rail >= 0 && s->exo->joint[rail].locked);
  assert_close(s->exo->joint[rail].value, 0.020, EXACT);
  assert_int_equal(s->nattach, 1);
  const cadin_exo_attach *a = s->attach;
  assert_string_equal(a->name, "thigh_cuff_centre_to_femur_r");
  assert_string_equal(a->frame, "thigh_cuff_centre");
  assert_string_equal(a->body, "femur_r");
  assert_close(a->pose.p[0], 0.05, EXACT);
  assert_close(a->pose.p[1], -0.2, EXACT);
  /* rpy [-90, 0, 0]: H's y is the body's -z, H's z the body's y */
  assert_close(a->pose.R[5], 1.0, EXACT);
  assert_close(a->pose.R[7], -1.0, EXACT);
  assert_close(a->offset.p[0], 0.02, EXACT);
  assert_close(a->offset.R[3], sin(5 * DEG), EXACT);
  int want[6] = {1, 0, 0, 0, 0, 1};
  for (int d = 0; d < 6; d++) assert_int_equal(a->constrain[d], want[d]);
  assert_string_equal(s->solver, "ipopt");
  assert_string_equal(s->criterion, "minmax");
  assert_close(s->actuator_strength, 250, 0);
  assert_close(s->residual_force, 5, 0);
  assert_close(s->residual_moment, 7, 0);
  assert_string_equal(s->residual_body, "torso");
  cadin_study_free(s);
}

/* An empty map: every value unset (the study applies the defaults: test_study.c). */
static void reader_defaults(void **state) {
  (void)state;
  cadin_study *s = test_read_study("my_study.yml", "{}\n");
  assert_string_equal(s->name, "test_cadin_study-my_study");
  assert_string_equal(s->model, "");
  assert_false(s->has_subject);
  assert_true(isnan(s->fat_fraction));
  assert_int_equal(s->female, 0);
  assert_int_equal(s->nposture, 0);
  assert_string_equal(s->motion, "");
  assert_string_equal(s->external_loads, "");
  assert_true(isnan(s->lowpass_hz));
  assert_true(isinf(s->t_from) && s->t_from < 0);
  assert_true(isinf(s->t_to) && s->t_to > 0);
  assert_int_equal(s->nload, 0);
  assert_null(s->exo);
  assert_int_equal(s->placement, CADIN_EXO_ATTACHED);
  assert_string_equal(s->solver, "");
  assert_string_equal(s->criterion, "");
  assert_true(isnan(s->actuator_strength));
  assert_true(isnan(s->residual_force));
  assert_true(isnan(s->residual_moment));
  assert_string_equal(s->residual_body, "");
  assert_close(s->length_scale, 1, 0);
  cadin_study_free(s);
  /* an attachment with no constrain list constrains all six directions; load frame ground */
  char text[4096];
  snprintf(text, sizeof text,
           "loads:\n  - {body: torso, force: [0, -10, 0]}\n"
           "exoskeleton:\n  file: %s\n  attachments:\n    - {name: a, frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  s = test_read_study("attach_defaults.yaml", text);
  assert_int_equal(s->load[0].in_ground, 1);
  for (int d = 0; d < 6; d++) assert_int_equal(s->attach[0].constrain[d], 1);
  assert_close(s->attach[0].pose.R[0], 1.0, 0);
  assert_close(s->attach[0].offset.p[0], 0.0, 0);
  cadin_study_free(s);
}

/* Bad input: the message names the study file and the line, and says what is wrong. */
static void reader_errors(void **state) {
  (void)state;
  char text[4096];
  read_bad("name: x\nposture: {knee_angle_r: 10}\nlodas: []\n", 3, "unknown key 'lodas'");
  read_bad("motion:\n  file: no_such_motion.mot\n", 2, "not found");
  read_bad("motion:\n  file: " SQUAT "\n  lowpas: 6\n", 3, "unknown key 'lowpas'");
  read_bad("subject: {height: 1.7, mass: 70,\n          sex: unknown}\n", 2, "sex 'unknown' is not male or female");
  read_bad("loads:\n  - {body: torso, mass: 1}\n  - {body: torso, mass: 2, force: [0, 1, 0]}\n", 3, "not both");
  read_bad("loads:\n  - {body: torso}\n", 2, "not neither");
  read_bad("loads:\n  - {body: torso, mass: -2}\n", 2, "mass must be positive");
  read_bad("posture: {knee_angle_r: fast}\n", 1, "needs a finite number");
  read_bad("length_unit: furlong\n", 1, "length_unit 'furlong'");
  snprintf(text, sizeof text,
           "exoskeleton:\n  file: %s\n  rails:\n    shank_rail: 100\n  attachments:\n"
           "    - {frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  read_bad(text, 4, "outside the joint's limits");
  snprintf(text, sizeof text,
           "length_unit: mm\nexoskeleton:\n  file: %s\n  rails: {ankle_rail: 10}\n  attachments:\n"
           "    - {frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  read_bad(text, 4, "no joint 'ankle_rail'");
  snprintf(text, sizeof text, "exoskeleton:\n  file: %s\n  attachments:\n    - {frame: elbow, body: femur_r}\n", KNEE_EXO);
  read_bad(text, 4, "no frame 'elbow'");
  snprintf(text, sizeof text,
           "exoskeleton:\n  file: %s\n  attachments:\n    - frame: knee_axis\n      body: femur_r\n"
           "      constrain: [tx, twist]\n",
           KNEE_EXO);
  read_bad(text, 6, "'twist' is not one of");
  read_bad("exoskeleton:\n  file: missing_exo.urdf\n", 2, "exoskeleton file: file 'missing_exo.urdf' not found");
  read_bad("name: x\n...\n# a second one\nname: y\n", 4, "a second YAML document starts here");
  read_bad("name: x\nmotion:\n  file: /\n", 3, "motion file: file '/' is a directory, not a file");
  read_bad("name: x\nmotion:\n  file: /dev/null\n", 3, "is not a regular file");
}

/* ---------------------------------------------------------------- contact keys */

/* Files the contact keys name (the reader only checks that they exist): absolute paths, and the
 * frames CSV's name relative to the study file (both in the scratch folder). */
static char cuff_path[4096], seat_path[4096], limb_path[4096], map_path[4096], frames_path[4096];
static const char *frames_relative;

static void contact_files(void) {
  snprintf(cuff_path, sizeof cuff_path, "%s", test_tmp("cuff.stl"));
  snprintf(seat_path, sizeof seat_path, "%s", test_tmp("seat.stl"));
  snprintf(limb_path, sizeof limb_path, "%s", test_tmp("limb.stl"));
  snprintf(map_path, sizeof map_path, "%s", test_tmp("mat.csv"));
  snprintf(frames_path, sizeof frames_path, "%s", test_tmp("seat_frames.csv"));
  test_write_text(cuff_path, "solid cuff\nendsolid cuff\n");
  test_write_text(seat_path, "solid seat\nendsolid seat\n");
  test_write_text(limb_path, "solid limb\nendsolid limb\n");
  test_write_text(map_path, "0,1\n2,3\n");
  test_write_text(frames_path, "name,line,node\n");
  frames_relative = strrchr(frames_path, '/') + 1;
}

/* Every contact key in millimetres: lengths to m, speeds to m/s, pose angles to rad, sampling
 * angles kept in degrees, pressures to Pa. */
static void reader_contact_keys(void **state) {
  (void)state;
  contact_files();
  static char text[65536];
  snprintf(text, sizeof text,
           "name: contact_keys\n"                                                             /* 1 */
           "length_unit: mm\n"
           "posture: {knee_angle_r: -30}\n"
           "exoskeleton:\n"
           "  file: %s\n"                                                                     /* 5 */
           "  attachments:\n"
           "    - {frame: thigh_cuff_centre, body: femur_r}\n"
           "interfaces:\n"
           "  - name: thigh_cuff\n"
           "    kind: cuff\n"                                                                 /* 10 */
           "    segment: thigh_shell\n"
           "    body: femur_r\n"
           "    mesh: {file: %s, unit: mm, xyz: [10, 20, 30], rpy: [0, 0, 90]}\n"
           "    limb: {cone: {proximal: [0, 0, 0], distal: [0, -400, 0], radius: 80, radius_distal: 60, aspect: 1.2},"
           " frame: segment}\n"
           "    sampling: {every: 20, from: 10, to: 350, spacing: 15, axis: {point: [0, 0, -50], direction: [0, 0, -2]},"
           " front: [1, 0, 0], max_gap: 25}\n"                                                /* 15 */
           "    friction: 0.4\n"
           "    strength: 150\n"
           "    detection: {below: 100, above: 40, ramp_from: 0.7, ramp: cosine}\n"
           "    speed: {limit: 800, ramp_from: 0.2, ramp: linear}\n"
           "  - name: chair\n"                                                                /* 20 */
           "    kind: seat\n"
           "    segment: ground\n"
           "    body: femur_r\n"
           "    frames: %s\n"
           "    limb: {mesh: %s, unit: cm, xyz: [0, 5, 0], rpy: [90, 0, 0]}\n"                /* 25 */
           "    strength: {s0: 9, c1: 0.8, c2: 1.2}\n"
           "    pressure_map: {file: %s, threshold: 5, unit: mmHg, flip_rows: true, flip_columns: false}\n"
           "  - name: shank_strap\n"
           "    kind: strap\n"
           "    segment: shank_shell\n"                                                        /* 30 */
           "    body: tibia_r\n"
           "    mesh: %s\n"
           "    limb: %s\n"
           "    sampling: {every: 30}\n"
           "    strength: {bw_fraction: 0.1}\n"                                                /* 35 */
           "  - name: shin_plane\n"
           "    kind: plane\n"
           "    segment: shank_shell\n"
           "    body: tibia_r\n"
           "    plane: {xyz: [50, 0, 0], rpy: [0, 0, 180]}\n"                                  /* 40 */
           "    nodes: [[40, -100, 0], [40, -150, 0]]\n"
           "  - name: seat_grid\n"
           "    kind: seat\n"
           "    segment: ground\n"
           "    body: femur_l\n"                                                               /* 45 */
           "    mesh: %s\n"
           "    sampling: {grid: 40x20, up: [0, 1, 0], spacing: 20}\n"
           "    pressure_map: %s\n"
           "ground:\n"
           "  - name: floor_r\n"                                                               /* 50 */
           "    body: calcn_r\n"
           "    nodes: {heel: [0, -20, 0], toe: [200, -20, 0], width: 90, rows: 3, cols: 4, up: [0, 0, 1]}\n"
           "    floor: {point: [0, 10, 0], normal: [0, 2, 0]}\n"
           "    friction: 0.6\n"
           "    strength: {bw_fraction: 0.4}\n"                                                /* 55 */
           "  - name: exo_foot\n"
           "    body: shank_shell\n"
           "    nodes: {from: [0, -300, 0], to: [100, -300, 0], count: 11}\n"
           "  - {name: floor_l, body: calcn_l, nodes: {heel: [0, 0, 0], toe: [150, 0, 0], width: 80}}\n"
           "variants:\n"                                                                       /* 60 */
           "  - CM\n"
           "  - KJ\n"
           "  - {name: CMDS_attached, like: CMDS, placement: attached}\n"
           "  - {name: custom, kinetics: both, dummy_segments: true, ideal: false}\n"
           "contact: {friction_directions: normalised}\n"                                      /* 65 */
           "cases:\n"
           "  - name: low\n"
           "    posture: {knee_angle_r: -80, pelvis_ty: 800}\n"
           "    rails: {shank_rail: 20, knee: 10}\n"
           "  - {name: high}\n",                                                               /* 70 */
           KNEE_EXO, cuff_path, frames_relative, limb_path, map_path, cuff_path, limb_path, seat_path, map_path);
  cadin_study *s = test_read_study("contact.yaml", text);
  assert_int_equal(s->ninterface, 5);
  assert_int_equal(s->interfaces_line, 9);
  /* a cuff on a mesh map and a limb cone in the segment's frame */
  const cadin_interface *f = &s->interface[0];
  assert_string_equal(f->name, "thigh_cuff");
  assert_int_equal(f->kind, CADIN_INTERFACE_CUFF);
  assert_string_equal(f->segment, "thigh_shell");
  assert_string_equal(f->body, "femur_r");
  assert_int_equal(f->line, 9);
  assert_string_equal(f->mesh, cuff_path);
  assert_string_equal(f->mesh_unit, "mm");
  assert_string_equal(f->frames_file, "");
  assert_close(f->mesh_pose.p[0], 0.01, EXACT);
  assert_close(f->mesh_pose.p[2], 0.03, EXACT);
  assert_close(f->mesh_pose.R[3], 1.0, EXACT); /* rpy [0, 0, 90]: x to y */
  assert_close(f->mesh_pose.R[1], -1.0, EXACT);
  assert_true(f->has_limb_cone && f->limb_in_segment);
  assert_string_equal(f->limb_mesh, "");
  assert_close(f->cone_distal[1], -0.4, EXACT);
  assert_close(f->cone_radius_proximal, 0.08, EXACT);
  assert_close(f->cone_radius_distal, 0.06, EXACT);
  assert_close(f->cone_aspect, 1.2, 0);
  assert_close(f->every_deg, 20, 0);
  assert_close(f->from_deg, 10, 0);
  assert_close(f->to_deg, 350, 0);
  assert_close(f->spacing_m, 0.015, EXACT);
  assert_close(f->max_gap_m, 0.025, EXACT);
  assert_true(f->has_axis && f->has_front && !f->has_up);
  assert_close(f->axis_point[2], -0.05, EXACT);
  assert_close(f->axis_dir[2], -2, 0); /* as given */
  assert_close(f->front[0], 1, 0);
  assert_int_equal(f->rows, 0);
  assert_close(f->friction, 0.4, 0);
  assert_int_equal(f->strength.kind, CADIN_STRENGTH_CONSTANT);
  assert_close(f->strength.s0_n, 150, 0);
  assert_true(isnan(f->strength.c1) && isnan(f->strength.bw_fraction));
  assert_close(f->detection.below_m, 0.1, EXACT);
  assert_close(f->detection.above_m, 0.04, EXACT);
  assert_close(f->detection.ramp_from, 0.7, 0);
  assert_int_equal(f->detection.ramp, CADIN_RAMP_COSINE);
  assert_int_equal(f->detection.line, 18);
  assert_close(f->speed.limit_mps, 0.8, EXACT);
  assert_close(f->speed.ramp_from, 0.2, 0);
  assert_int_equal(f->speed.ramp, CADIN_RAMP_LINEAR);
  assert_string_equal(f->pressure_map.file, "");
  assert_true(isnan(f->pressure_map.unit_pa));
  /* a seat on a frames CSV (relative to the study file), a limb mesh map, a gradient and a pressure map */
  f = &s->interface[1];
  assert_int_equal(f->kind, CADIN_INTERFACE_SEAT);
  assert_string_equal(f->segment, "ground");
  assert_string_equal(f->frames_file, frames_path);
  assert_string_equal(f->mesh, "");
  assert_string_equal(f->limb_mesh, limb_path);
  assert_string_equal(f->limb_unit, "cm");
  assert_false(f->has_limb_cone || f->limb_in_segment);
  assert_close(f->limb_pose.p[1], 0.005, EXACT); /* xyz in length_unit, whatever the mesh's unit */
  assert_close(f->limb_pose.R[7], 1.0, EXACT);   /* rpy [90, 0, 0]: y to z */
  assert_close(f->limb_pose.R[5], -1.0, EXACT);
  assert_int_equal(f->strength.kind, CADIN_STRENGTH_GRADIENT);
  assert_close(f->strength.s0_n, 9, 0);
  assert_close(f->strength.c1, 0.8, 0);
  assert_close(f->strength.c2, 1.2, 0);
  assert_string_equal(f->pressure_map.file, map_path);
  assert_close(f->pressure_map.unit_pa, 133.322387415, 0);
  assert_close(f->pressure_map.threshold_pa, 5 * 133.322387415, EXACT);
  assert_true(f->pressure_map.flip_rows && !f->pressure_map.flip_columns);
  assert_int_equal(f->pressure_map.line, 27);
  assert_true(isnan(f->every_deg) && isnan(f->friction));
  /* a strap on a mesh file name: the format's unit, identity pose; a limb file name */
  f = &s->interface[2];
  assert_int_equal(f->kind, CADIN_INTERFACE_STRAP);
  assert_string_equal(f->mesh, cuff_path);
  assert_string_equal(f->mesh_unit, "");
  assert_close(f->mesh_pose.R[0], 1, 0);
  assert_close(f->mesh_pose.p[0], 0, 0);
  assert_string_equal(f->limb_mesh, limb_path);
  assert_string_equal(f->limb_unit, "");
  assert_close(f->every_deg, 30, 0);
  assert_true(isnan(f->from_deg) && isnan(f->spacing_m));
  assert_int_equal(f->strength.kind, CADIN_STRENGTH_BW_FRACTION);
  assert_close(f->strength.bw_fraction, 0.1, 0);
  assert_true(isnan(f->strength.s0_n));
  /* a plane with explicit nodes */
  f = &s->interface[3];
  assert_int_equal(f->kind, CADIN_INTERFACE_PLANE);
  assert_close(f->plane.p[0], 0.05, EXACT);
  assert_close(f->plane.R[0], -1.0, EXACT);
  assert_int_equal(f->nodes.npoint, 2);
  assert_false(f->nodes.has_line || f->nodes.has_box);
  assert_close(f->nodes.point[1], -0.1, EXACT);
  assert_close(f->nodes.point[4], -0.15, EXACT);
  assert_int_equal(f->nodes.line, 41);
  /* a seat mesh with a grid; a pressure map file name: kPa, no threshold */
  f = &s->interface[4];
  assert_int_equal(f->rows, 40);
  assert_int_equal(f->cols, 20);
  assert_true(f->has_up && !f->has_axis);
  assert_close(f->up[1], 1, 0);
  assert_close(f->spacing_m, 0.02, EXACT);
  assert_close(f->pressure_map.unit_pa, 1000, 0);
  assert_true(isnan(f->pressure_map.threshold_pa));
  /* ground zones: a box, a line, a box with the default rows, cols and up */
  assert_int_equal(s->nground, 3);
  assert_int_equal(s->ground_line, 50);
  const cadin_ground_zone *g = &s->ground[0];
  assert_string_equal(g->name, "floor_r");
  assert_string_equal(g->body, "calcn_r");
  assert_true(g->nodes.has_box && !g->nodes.has_line);
  assert_close(g->nodes.heel[1], -0.02, EXACT);
  assert_close(g->nodes.toe[0], 0.2, EXACT);
  assert_close(g->nodes.width_m, 0.09, EXACT);
  assert_int_equal(g->nodes.rows, 3);
  assert_int_equal(g->nodes.cols, 4);
  assert_close(g->nodes.up[2], 1, 0);
  assert_close(g->floor_point[1], 0.01, EXACT);
  assert_close(g->floor_normal[1], 1, 0); /* made unit */
  assert_close(g->floor_normal[0], 0, 0);
  assert_close(g->friction, 0.6, 0);
  assert_int_equal(g->strength.kind, CADIN_STRENGTH_BW_FRACTION);
  assert_close(g->strength.bw_fraction, 0.4, 0);
  assert_true(isnan(g->detection.below_m) && g->detection.ramp == CADIN_RAMP_UNSET);
  g = &s->ground[1];
  assert_true(g->nodes.has_line && !g->nodes.has_box);
  assert_close(g->nodes.from[1], -0.3, EXACT);
  assert_close(g->nodes.to[0], 0.1, EXACT);
  assert_int_equal(g->nodes.count, 11);
  assert_true(isnan(g->floor_point[0]) && isnan(g->floor_normal[1]) && isnan(g->friction));
  assert_int_equal(g->strength.kind, CADIN_STRENGTH_UNSET);
  g = &s->ground[2];
  assert_int_equal(g->nodes.rows, 5);
  assert_int_equal(g->nodes.cols, 5);
  assert_close(g->nodes.up[1], 1, 0);
  assert_int_equal(g->line, 59);
  /* variants: shorthands, a shorthand changed, a custom combination */
  assert_int_equal(s->nvariant, 4);
  assert_int_equal(s->variants_line, 61);
  const cadin_variant *v = s->variant;
  assert_string_equal(v[0].name, "CM");
  assert_int_equal(v[0].kinetics, CADIN_KINETICS_CONTACT);
  assert_int_equal(v[0].line, 61);
  assert_string_equal(v[1].name, "KJ");
  assert_int_equal(v[1].kinetics, CADIN_KINETICS_JOINTS);
  assert_string_equal(v[2].name, "CMDS_attached");
  assert_int_equal(v[2].kinetics, CADIN_KINETICS_CONTACT);
  assert_int_equal(v[2].placement, CADIN_EXO_ATTACHED);
  assert_int_equal(v[2].dummy_segments, 1);
  assert_string_equal(v[3].name, "custom");
  assert_int_equal(v[3].kinetics, CADIN_KINETICS_BOTH);
  assert_int_equal(v[3].placement, -1);
  assert_true(v[3].dummy_segments && !v[3].ideal);
  assert_int_equal(v[3].line, 64);
  assert_int_equal(s->friction_normalised, 1);
  /* static cases: both readings of posture and rail values */
  assert_int_equal(s->ncase, 2);
  assert_int_equal(s->cases_line, 67);
  const cadin_study_case *k = s->cases;
  assert_string_equal(k[0].name, "low");
  assert_int_equal(k[0].nposture, 2);
  assert_close(k[0].posture[0].value_rad, -80 * DEG, EXACT);
  assert_close(k[0].posture[1].value_m, 0.8, EXACT);
  assert_int_equal(k[0].nrail, 2);
  assert_string_equal(k[0].rail[0].name, "shank_rail");
  assert_close(k[0].rail[0].value_m, 0.02, EXACT);
  assert_close(k[0].rail[1].value_rad, 10 * DEG, EXACT);
  assert_int_equal(k[0].rail[1].line, 69);
  assert_string_equal(k[1].name, "high");
  assert_int_equal(k[1].nposture + k[1].nrail, 0);
  assert_int_equal(k[1].line, 70);
  /* the exoskeleton's own rail is not changed by a case */
  for (int j = 0; j < s->exo->njoint; j++)
    if (!strcmp(s->exo->joint[j].name, "shank_rail")) assert_close(s->exo->joint[j].value, 0.025, EXACT);
  cadin_study_free(s);
}

/* Without contact keys nothing is allocated and the friction directions are AnyBody's; an item
 * leaves unset what it does not give. */
static void reader_contact_unset(void **state) {
  (void)state;
  contact_files();
  cadin_study *s = test_read_study("no_contact.yaml", "{}\n");
  assert_int_equal(s->ninterface + s->nground + s->nvariant + s->ncase, 0);
  assert_null(s->interface);
  assert_null(s->ground);
  assert_null(s->variant);
  assert_null(s->cases);
  assert_int_equal(s->friction_normalised, 0);
  assert_int_equal(s->interfaces_line + s->ground_line + s->variants_line + s->cases_line, 0);
  cadin_study_free(s);
  char text[8192];
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: a, kind: seat, segment: ground, body: femur_r, mesh: %s}\n"
           "ground:\n  - {name: b, body: calcn_r, nodes: [[0, 0, 0]]}\n"
           "contact: {friction_directions: anybody}\n",
           seat_path);
  s = test_read_study("contact_unset.yaml", text);
  const cadin_interface *f = &s->interface[0];
  assert_true(isnan(f->friction) && isnan(f->every_deg) && isnan(f->from_deg) && isnan(f->to_deg));
  assert_true(isnan(f->spacing_m) && isnan(f->max_gap_m) && isnan(f->cone_radius_proximal) && isnan(f->cone_aspect));
  assert_int_equal(f->rows + f->cols + f->has_axis + f->has_front + f->has_up + f->has_limb_cone, 0);
  assert_int_equal(f->strength.kind, CADIN_STRENGTH_UNSET);
  assert_true(isnan(f->strength.s0_n) && isnan(f->strength.c2));
  assert_true(isnan(f->detection.below_m) && isnan(f->detection.above_m) && isnan(f->detection.ramp_from));
  assert_int_equal(f->detection.ramp, CADIN_RAMP_UNSET);
  assert_true(isnan(f->speed.limit_mps) && isnan(f->speed.ramp_from));
  assert_int_equal(f->speed.ramp, CADIN_RAMP_UNSET);
  assert_true(isnan(f->pressure_map.threshold_pa) && isnan(f->pressure_map.unit_pa));
  assert_string_equal(f->limb_mesh, "");
  assert_close(f->limb_pose.R[4], 1, 0);
  assert_close(f->plane.R[8], 1, 0);
  assert_int_equal(f->nodes.npoint + f->nodes.has_box + f->nodes.has_line, 0);
  assert_int_equal(f->nodes.count, -1);
  const cadin_ground_zone *g = &s->ground[0];
  assert_int_equal(g->nodes.npoint, 1);
  assert_true(isnan(g->floor_point[2]) && isnan(g->floor_normal[0]) && isnan(g->friction));
  assert_int_equal(s->friction_normalised, 0);
  cadin_study_free(s);
}

/* The variant shorthands of thesis Table 5. */
static void variant_shorthands(void **state) {
  (void)state;
  static const struct {
    const char *name;
    int kinetics, placement, dummy, ideal;
  } want[] = {
      {"CM", CADIN_KINETICS_CONTACT, -1, 0, 0},
      {"KJ", CADIN_KINETICS_JOINTS, -1, 0, 0},
      {"CMDS", CADIN_KINETICS_CONTACT, CADIN_EXO_PRESCRIBED, 1, 0},
      {"KJDS", CADIN_KINETICS_JOINTS, -1, 1, 0},
      {"CMKJDS", CADIN_KINETICS_BOTH, CADIN_EXO_ATTACHED, 1, 0},
      {"IA", CADIN_KINETICS_JOINTS, -1, 0, 1},
  };
  for (size_t i = 0; i < sizeof want / sizeof *want; i++) {
    cadin_variant v;
    memset(&v, 0x5a, sizeof v);
    assert_int_equal(cadin_variant_shorthand(want[i].name, &v), 0);
    assert_string_equal(v.name, want[i].name);
    assert_int_equal(v.kinetics, want[i].kinetics);
    assert_int_equal(v.placement, want[i].placement);
    assert_int_equal(v.dummy_segments, want[i].dummy);
    assert_int_equal(v.ideal, want[i].ideal);
  }
  cadin_variant v;
  assert_int_equal(cadin_variant_shorthand("cm", &v), -1);
  assert_int_equal(cadin_variant_shorthand("CMKJ", &v), -1);
}

/* Bad contact keys: the message names the study file, the line and the key. */
static void reader_contact_errors(void **state) {
  (void)state;
  contact_files();
  static char text[16384];
  const char *cuff = "interfaces:\n  - name: c\n    kind: cuff\n    segment: ground\n    body: femur_r\n";
#define CUFF_WITH(extra) snprintf(text, sizeof text, "%s    mesh: %s\n%s", cuff, cuff_path, extra)
  CUFF_WITH("    frictoin: 0.5\n");
  read_bad(text, 7, "interface: unknown key 'frictoin'");
  CUFF_WITH("    friction: 0\n");
  read_bad(text, 7, "friction must be positive");
  CUFF_WITH("    friction: lots\n");
  read_bad(text, 7, "'friction' needs a finite number");
  CUFF_WITH("    strength: -200\n");
  read_bad(text, 7, "strength must be positive");
  CUFF_WITH("    strength: {s0: 0, c1: 1}\n");
  read_bad(text, 7, "strength s0 must be positive");
  CUFF_WITH("    strength: {s0: 9,\n      c1: -1}\n");
  read_bad(text, 8, "c1 and c2 must be >= 0");
  CUFF_WITH("    strength: {bw_fraction: 0}\n");
  read_bad(text, 7, "bw_fraction must be positive");
  CUFF_WITH("    strength: {s0: 9, bw_fraction: 0.2}\n");
  read_bad(text, 7, "strength needs s0");
  CUFF_WITH("    detection: {below: -0.1}\n");
  read_bad(text, 7, "'below' must be positive");
  CUFF_WITH("    detection: {ramp_from: 1}\n");
  read_bad(text, 7, "'ramp_from' is a fraction");
  CUFF_WITH("    speed: {limit: 0.8, ramp: quadratic}\n");
  read_bad(text, 7, "ramp 'quadratic' is not one of linear, cosine");
  CUFF_WITH("    speed: {limit: 0}\n");
  read_bad(text, 7, "'limit' must be positive");
  CUFF_WITH("    pressure_map: {file: mat.csv}\n");
  read_bad(text, 7, "pressure_map is for seats");
  CUFF_WITH("    sampling: {grid: 40x20}\n");
  read_bad(text, 7, "sampling: 'grid' is for seats");
  CUFF_WITH("    sampling: {every: 0}\n");
  read_bad(text, 7, "'every' must be positive");
  CUFF_WITH("    limb: {cone: {proximal: [0, 0, 0], distal: [0, -1, 0], radius: 0.05}, mesh: x.stl}\n");
  read_bad(text, 7, "limb needs a mesh: (a file) or a cone");
  CUFF_WITH("    limb: {cone: {proximal: [0, 0, 0], distal: [0, -1, 0]}}\n");
  read_bad(text, 7, "a limb cone needs proximal, distal");
  CUFF_WITH("    limb: {mesh: no_limb.stl}\n");
  read_bad(text, 7, "limb mesh: file 'no_limb.stl' not found");
  CUFF_WITH("    limb: {frame: world, mesh: x.stl}\n");
  read_bad(text, 7, "limb frame 'world' is not one of body, segment");
  CUFF_WITH("    nodes: [[0, 0, 0]]\n");
  read_bad(text, 7, "plane: and nodes: are for kind plane");
  snprintf(text, sizeof text, "%s    mesh: {file: %s, unit: furlong}\n", cuff, cuff_path);
  read_bad(text, 6, "mesh unit 'furlong'");
  snprintf(text, sizeof text, "%s    mesh: no_such_cuff.stl\n", cuff);
  read_bad(text, 6, "mesh: file 'no_such_cuff.stl' not found");
  snprintf(text, sizeof text, "%s    friction: 0.5\n", cuff);
  read_bad(text, 2, "needs mesh: (the surface in the segment's frame) or frames:");
  snprintf(text, sizeof text, "%s    mesh: %s\n    frames: %s\n", cuff, cuff_path, frames_path);
  read_bad(text, 6, "not both");
  read_bad("interfaces:\n  - {name: c, kind: cuff, segment: ground}\n", 2, "an interface needs body:");
  read_bad("interfaces:\n  - {name: c, kind: disc, segment: ground, body: femur_r}\n", 2,
           "kind 'disc' is not one of cuff, seat, strap, plane");
  read_bad("interfaces:\n  - {name: p, kind: plane, segment: ground, body: femur_r,\n     plane: {xyz: [0, 0, 0]}}\n", 2,
           "kind plane needs plane: {xyz, rpy}");
  read_bad("interfaces:\n  - {name: p, kind: plane, segment: ground, body: femur_r, plane: {},\n     nodes: {count: 0, from: [0, 0, 0], to: [1, 0, 0]}}\n",
           3, "'count' must be a whole number >= 1");
  read_bad("interfaces:\n  - {name: t, kind: cuff, segment: thigh_shell, body: femur_r}\n", 2,
           "segment 'thigh_shell' needs an exoskeleton");
  snprintf(text, sizeof text, "exoskeleton:\n  file: %s\n  attachments:\n    - {frame: knee_axis, body: femur_r}\n"
           "interfaces:\n  - name: c\n    kind: cuff\n    segment: calf\n    body: tibia_r\n    mesh: %s\n", KNEE_EXO, cuff_path);
  read_bad(text, 8, "has no segment 'calf'; its segments: thigh_shell, shank_upper, shank_shell");
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: s, kind: seat, segment: ground, body: femur_r, mesh: %s,\n"
           "     sampling: {grid: 40by20}}\n", seat_path);
  read_bad(text, 3, "grid '40by20' must be ROWSxCOLS");
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: s, kind: seat, segment: ground, body: femur_r, mesh: %s,\n"
           "     sampling: {grid: 40x20, rows: 10}}\n", seat_path);
  read_bad(text, 3, "grid is given two ways");
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: s, kind: seat, segment: ground, body: femur_r, mesh: %s,\n"
           "     pressure_map: {file: %s, threshold: -1}}\n", seat_path, map_path);
  read_bad(text, 3, "threshold must be >= 0");
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: s, kind: seat, segment: ground, body: femur_r, mesh: %s,\n"
           "     pressure_map: {file: %s, unit: bar}}\n", seat_path, map_path);
  read_bad(text, 3, "pressure unit 'bar' is not one of Pa, kPa, mmHg, N/cm2, psi");
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: s, kind: seat, segment: ground, body: femur_r, mesh: %s,\n"
           "     pressure_map: {file: missing_mat.csv}}\n", seat_path);
  read_bad(text, 3, "pressure_map file: file 'missing_mat.csv' not found");
  /* ground zones */
  snprintf(text, sizeof text,
           "interfaces:\n  - {name: foot, kind: seat, segment: ground, body: femur_r, mesh: %s}\n"
           "ground:\n  - {name: foot, body: calcn_r, nodes: [[0, 0, 0]]}\n", seat_path);
  read_bad(text, 4, "name 'foot' is used twice (also the interface of line 2)");
  read_bad("ground:\n  - {name: f, body: calcn_r}\n", 2, "a ground zone needs name:, body:");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: {heel: [0, 0, 0], toe: [1, 0, 0], width: 0.1, count: 3}\n", 4,
           "nodes are given two ways");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: {heel: [0, 0, 0], toe: [1, 0, 0], width: 0.1, rows: 0}\n", 4,
           "'rows' must be a whole number >= 1");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: {heel: [0, 0, 0], toe: [1, 0, 0], width: 0.1, cols: 2.5}\n", 4,
           "'cols' must be a whole number >= 1");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: [[0, 0, 0]]\n    floor: {normal: [0, 0, 0]}\n", 5,
           "'normal' is a direction");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: []\n", 4, "the list of points is empty");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: [[0, 0, 0],\n            [1, 2]]\n", 5,
           "'nodes' needs three numbers");
  read_bad("ground:\n  - name: f\n    body: calcn_r\n    nodes: [[0, 0, 0]]\n    strength: {bw_fraction: -0.4}\n", 5,
           "bw_fraction must be positive");
  /* variants, contact, cases */
  read_bad("variants: [CM,\n  XY]\n", 2, "variant 'XY' is not one of CM, KJ, CMDS, KJDS, CMKJDS, IA");
  read_bad("variants: [CM, KJ,\n  CM]\n", 2, "variant name 'CM' is used twice (also line 1)");
  read_bad("variants:\n  - {name: stiff, placement: attached}\n", 2, "a variant map needs name: and kinetics:");
  read_bad("variants:\n  - {name: stiff, like: XX}\n", 2, "variant like 'XX' is not one of");
  read_bad("variants:\n  - {name: stiff, kinetics: springs}\n", 2, "kinetics 'springs' is not one of contact, joints, both");
  read_bad("variants: []\n", 1, "variants: [] lists no variant");
  read_bad("contact: {friction_directions: unit}\n", 1, "friction_directions 'unit' is not one of anybody, normalised");
  read_bad("contact: {friction: 0.5}\n", 1, "contact: unknown key 'friction'");
  read_bad("motion:\n  file: " SQUAT "\ncases:\n  - {name: low}\n", 4, "give cases or motion, not both");
  read_bad("cases:\n  - {name: low}\n  - {name: low}\n", 3, "case name 'low' is used twice (also line 2)");
  read_bad("cases:\n  - {posture: {knee_angle_r: 10}}\n", 2, "a case needs name:");
  read_bad("cases:\n  - name: low\n    posture: {knee_angle_r: 10,\n              hip_flexion_r: x}\n", 4,
           "'hip_flexion_r' needs a finite number");
  read_bad("cases:\n  - {name: low, rails: {shank_rail: 10}}\n", 2, "rails are exoskeleton joints; the study has no exoskeleton");
  snprintf(text, sizeof text, "exoskeleton:\n  file: %s\n  attachments:\n    - {frame: knee_axis, body: femur_r}\n"
           "cases:\n  - name: low\n    rails:\n      shank_rail: 0.03\n      knee: 200\n", KNEE_EXO);
  read_bad(text, 9, "rails: knee = 200 deg is outside the joint's limits");
#undef CUFF_WITH
}

/* ---------------------------------------------------------------- pressure maps */

/* Read text as a pressure map in unit_pa, expecting success. */
static void map_read(const char *text, double unit_pa, cadin_pressure_grid *grid) {
  const char *path = test_tmp("map.csv");
  test_write_text(path, text);
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_pressure_map_read(path, unit_pa, grid, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_string_equal(grid->source, path);
}

/* Read text as a pressure map and expect HEXI_EINPUT with "<file>:<line>:" (line 0: "<file>:") and want. */
static void map_bad(const char *text, int line, const char *want) {
  const char *path = test_tmp("bad_map.csv");
  test_write_text(path, text);
  cadin_pressure_grid grid;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(cadin_pressure_map_read(path, 1000, &grid, &err), HEXI_EINPUT);
  assert_null(grid.pa);
  assert_int_equal(grid.rows, 0);
  char where[4200];
  if (line) snprintf(where, sizeof where, "%s:%d:", path, line);
  else snprintf(where, sizeof where, "%s:", path);
  if (!strstr(err.msg, where) || !strstr(err.msg, want)) fprintf(stderr, "message: %s\nwanted %s ... %s\n", err.msg, where, want);
  assert_non_null(strstr(err.msg, where));
  assert_non_null(strstr(err.msg, want));
}

/* A mat export: header lines, a header entry per line, a row label column, semicolons, decimal commas. */
static void pressure_map_export(void **state) {
  (void)state;
  cadin_pressure_grid grid;
  map_read("Tekscan export;;;\n"
           "ROWS;3\n"
           "COLS;4\n"
           "UNITS;kPa\n"
           "\n"
           "Frame 1\n"
           "Row 1;0;1,5;2;3\n"
           "Row 2;4;5;6;7;\n"
           "Row 3;8;9;10;11\n"
           "\n",
           1000, &grid);
  assert_int_equal(grid.rows, 3);
  assert_int_equal(grid.cols, 4);
  assert_close(grid.pa[0], 0, 0);
  assert_close(grid.pa[1], 1500, 0);
  assert_close(grid.pa[1 * 4 + 3], 7000, 0);
  assert_close(grid.pa[2 * 4 + 0], 8000, 0);
  cadin_pressure_grid_free(&grid);
  assert_null(grid.pa);
  cadin_pressure_grid_free(&grid); /* twice, and NULL */
  cadin_pressure_grid_free(NULL);
  /* commas, a header of column numbers, a label column; in mmHg */
  map_read("Sensel,1,2,3,4\nR1,10,20,30,40\nR2, 0, 0, 5, 0\n", cadin_pressure_unit("mmHg"), &grid);
  assert_int_equal(grid.rows, 2);
  assert_int_equal(grid.cols, 4);
  assert_close(grid.pa[0], 1333.22387415, 1e-9);
  assert_close(grid.pa[6], 5 * 133.322387415, 1e-9);
  cadin_pressure_grid_free(&grid);
  /* tabs, then spaces, no header */
  map_read("1\t2\n3\t4\n", 1, &grid);
  assert_int_equal(grid.rows * 10 + grid.cols, 22);
  assert_close(grid.pa[3], 4, 0);
  cadin_pressure_grid_free(&grid);
  map_read("  1 2 3\n4   5 6  \n", cadin_pressure_unit("psi"), &grid);
  assert_int_equal(grid.rows * 10 + grid.cols, 23);
  assert_close(grid.pa[5], 6 * 6894.757293168, 1e-9);
  cadin_pressure_grid_free(&grid);
  assert_close(cadin_pressure_unit("Pa"), 1, 0);
  assert_close(cadin_pressure_unit("N/cm2"), 1e4, 0);
  assert_close(cadin_pressure_unit("kpa"), 0, 0);
}

static void pressure_map_errors(void **state) {
  (void)state;
  map_bad("header\n1,2,3\n4,5\n", 3, "2 numbers in this row, 3 in the rows above (from line 2)");
  map_bad("1;2\n3;-4\n", 2, "column 2 holds -4, a negative pressure");
  map_bad("r1,1,2\nr2,3,nan\n", 2, "column 3 holds nan, not a finite number");
  map_bad("Frame 1\n1,2\n3,4\nFrame 2\n5,6\n", 5, "a second block of numbers: the grid of line 2 ended at line 4");
  map_bad("a header\nUNITS,kPa\n\n", 0, "no row of numbers");
  map_bad("", 0, "no row of numbers");
  cadin_pressure_grid grid;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(cadin_pressure_map_read(test_tmp("no_such_map.csv"), 1000, &grid, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "cannot open the pressure map"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(reader_every_key),
      cmocka_unit_test(reader_defaults),
      cmocka_unit_test(reader_errors),
      cmocka_unit_test(reader_contact_keys),
      cmocka_unit_test(reader_contact_unset),
      cmocka_unit_test(variant_shorthands),
      cmocka_unit_test(reader_contact_errors),
      cmocka_unit_test(pressure_map_export),
      cmocka_unit_test(pressure_map_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
