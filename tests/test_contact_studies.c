/* Physics the contact model must reproduce (docs/contact.md; thesis ch. 3–5),
 * on studies written by the tests:
 *   - a seated person on inclined plane seats: fixed in the world, the seat needs friction
 *     mu >= tan(angle) to push straight up and the floor's friction braces the person below it; on a
 *     chair that stands on the floor (the thesis' Chairless Chair, an exoskeleton with a foot) the
 *     seat carries nothing below mu = tan(angle) and most of the weight above it, whatever the floor;
 *   - a curved seat sampled on a 40 x 20 grid: support grows and saturates with the strength, the
 *     centre of pressure moves to the rear at high strength, a strength gradient moves it forward;
 *   - ideal assistance (IA) against contact (CM) and dummy segments (CM_DS, KJDS) with a massless
 *     exoskeleton: equal muscle activations where statics says they must be;
 *   - kinematic joints (KJ) reproducing a weld's reactions on one segment by hand;
 *   - a misaligned exoskeleton knee under strong contact: CM unloads the vasti, dummy segments
 *     bring them back to IA.
 * Each test states what it checks and why its tolerances are what they are. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "contact/contact.h"
#include "study/study.h"

#define G0 9.80665        /* m/s^2: gait2392's gravity */
#define CONE_TOL 1e-9     /* relative: shear <= mu normal (the pyramid is exact in the elements' directions) */
#define BALANCE_RTOL 1e-6 /* relative to the weight: sums of external forces (the recruitment's ||C f - d|| is
                             below 1e-6 N on these studies) */

/* ------------------------------------------------------------ helpers */

/* Variant k of the study text (named name in messages), compiled and run (RUN). */
static study *run_variant(const char *name, const char *text, int k) {
  cadin_study *spec = test_read_study(name, text);
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = study_create_variant(spec, k, STUDY_RUN, GAIT2392, &s, &err);
  cadin_study_free(spec);
  if (!st) st = study_run(s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_int_equal(s->nnot_optimal, 0);
  return s;
}

/* The model of the subject in the posture (an ID-mode study): its kinematics, for placing seats,
 * floors and limbs. Free both with pose_free. */
typedef struct pose {
  study *s;
  body_kin *kin;
} pose;

static pose pose_of(const char *subject_and_posture) {
  char text[2048];
  snprintf(text, sizeof text, "name: pose\n%s", subject_and_posture);
  cadin_study *spec = test_read_study("pose.yaml", text);
  pose p = {NULL, NULL};
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(study_create(spec, STUDY_ID, GAIT2392, &p.s, &err), HEXI_OK);
  cadin_study_free(spec);
  p.kin = body_kin_create(p.s->model);
  assert_non_null(p.kin);
  assert_int_equal(body_kinematics(p.s->model, p.s->frame_q, p.kin, &err), HEXI_OK);
  assert_int_equal(study_run(p.s, &err), HEXI_OK); /* mass centres and origins of the bodies */
  return p;
}

static void pose_free(pose *p) {
  body_kin_destroy(p->kin);
  study_destroy(p->s);
}

/* Point x of body name in ground at the pose. */
static void to_ground(const pose *p, const char *name, const double x[3], double g[3]) {
  int b = body_model_body(p->s->model, name);
  assert_true(b > BODY_GROUND);
  hexi_m3_vec(g, p->kin->body_R + 9 * b, x);
  hexi_v3_add(g, g, p->kin->body_p + 3 * b);
}

/* Ground zones under both feet (5 x 5 nodes on the calcaneus from 1 to 18 cm, 8 cm wide, 1 cm below
 * its origin), the floor at the lowest of them at the pose, friction mu, into text at *at. */
#define FOOT_HEEL "[0.01, -0.01, 0]"
#define FOOT_TOE "[0.18, -0.01, 0]"
static double floor_height(const pose *p) {
  static const double corner[4][3] = {{0.01, -0.01, -0.04}, {0.01, -0.01, 0.04}, {0.18, -0.01, -0.04}, {0.18, -0.01, 0.04}};
  const char *foot[2] = {"calcn_r", "calcn_l"};
  double y = INFINITY, g[3];
  for (int side = 0; side < 2; side++)
    for (int k = 0; k < 4; k++) {
      to_ground(p, foot[side], corner[k], g);
      y = fmin(y, g[1]);
    }
  return y;
}

static void feet_zones(char *text, size_t size, int *at, double floor_y, double mu) {
  const char *foot[2] = {"calcn_r", "calcn_l"};
  for (int side = 0; side < 2; side++)
    *at += snprintf(text + *at, size - (size_t)*at,
                    "  - name: floor_%c\n    body: %s\n    nodes: {heel: " FOOT_HEEL ", toe: " FOOT_TOE ", width: 0.08}\n"
                    "    floor: {point: [0, %.17g, 0], normal: [0, 1, 0]}\n    friction: %.17g\n"
                    "    strength: {bw_fraction: 0.4}\n",
                    side ? 'l' : 'r', foot[side], floor_y, mu);
}

/* Activation of muscle name in frame 0. */
static double activation(const study *s, const char *name) {
  const body_eq *eq = s->eq;
  for (int j = 0; j < eq->nmuscle; j++)
    if (!strcmp(eq->col_name[eq->col_muscle + j], name)) return s->activation[eq->col_muscle + j];
  fail_msg("no muscle %s", name);
  return NAN;
}

/* Largest |activation difference| over all muscles of two studies of one model. */
static double muscles_apart(const study *a, const study *b) {
  assert_int_equal(a->eq->nmuscle, b->eq->nmuscle);
  double worst = 0.0;
  for (int j = 0; j < a->eq->nmuscle; j++) {
    assert_string_equal(a->eq->col_name[a->eq->col_muscle + j], b->eq->col_name[b->eq->col_muscle + j]);
    worst = fmax(worst, fabs(a->activation[a->eq->col_muscle + j] - b->activation[b->eq->col_muscle + j]));
  }
  return worst;
}

/* ------------------------------------------------------------ 1. inclined seats (thesis ch. 3) */

/* A 1.63 m, 73.8 kg subject (the thesis') sitting deep and leaning forward (the thesis' "working at
 * elbow height" on a Chairless Chair): hips 85 deg, knees 115 deg, ankles 30 deg dorsiflexed so the
 * feet are flat, trunk 50 deg forward. The whole-body mass centre is then 16 cm in front of the hip
 * centres, 2.5 cm in front of the thighs' front nodes and 8 mm in front of the heels' nodes: the person
 * can stand on the feet alone, or sit. */
static const char *SITTING =
    "subject: {height: 1.63, mass: 73.8, sex: male}\n"
    "posture: {hip_flexion_r: 85, hip_flexion_l: 85, knee_angle_r: -115, knee_angle_l: -115, ankle_angle_r: 30,\n"
    "          ankle_angle_l: 30, lumbar_extension: -50}\n";

/* 21 nodes along the underside of each femur (7 cm behind its axis, the femur frame's -x, which points
 * down when the hip is flexed), from 6 cm above the hip centre (under the buttock) to 14 cm towards
 * the knee. */
#define THIGH_NODES 21
#define THIGH_FROM "[-0.07, 0.06, 0]"
#define THIGH_TO "[-0.07, -0.14, 0]"
#define SEAT_POINT_NODE 14 /* the plane touches the thigh one third of the way from the front (thesis) */

typedef struct seat_geometry {
  double node[2][THIGH_NODES][3]; /* thigh nodes in ground at the posture, rear to front */
  double floor_y;                 /* floor height, m */
  double weight;                  /* body weight, N */
} seat_geometry;

static void seat_geometry_make(seat_geometry *G) {
  pose p = pose_of(SITTING);
  const char *thigh[2] = {"femur_r", "femur_l"};
  for (int side = 0; side < 2; side++)
    for (int k = 0; k < THIGH_NODES; k++) {
      double x[3] = {-0.07, 0.06 - 0.20 * k / (THIGH_NODES - 1), 0};
      to_ground(&p, thigh[side], x, G->node[side][k]);
    }
  G->floor_y = floor_height(&p);
  G->weight = p.s->body_weight_n;
  /* the mass centre lies over the feet (between heel and toe nodes) */
  double m = 0.0, cx = 0.0, heel[3], toe[3];
  static const double heel_node[3] = {0.01, -0.01, 0}, toe_node[3] = {0.18, -0.01, 0};
  for (int b = 1; b < p.s->model->nbody; b++) {
    m += p.s->model->body_mass[b];
    cx += p.s->model->body_mass[b] * p.s->body_com[3 * b];
  }
  cx /= m;
  to_ground(&p, "calcn_r", heel_node, heel);
  to_ground(&p, "calcn_r", toe_node, toe);
  assert_true(cx > heel[0] && cx < toe[0]);
  pose_free(&p);
}

#define CHAIR_MASS 1.0  /* kg */
#define CHAIR_LEAN 0.001 /* m: the chair's mass centre in front of its foot: it leans on the sitter's thigh */

/* The seats: a plane under each thigh through its node SEAT_POINT_NODE, the normal (into the thigh)
 * tilted forward from straight up by theta about the lateral axis: n = (sin, cos, 0), the plane's y
 * (along the seat, to the rear) (-cos, sin, 0), z lateral: rpy [0, 0, 90 - theta]. chair = 0: fixed in
 * the world (segment: ground). chair = 1: each plane on a chair of its own, an exoskeleton segment of
 * 1 kg whose foot is a line of 11 nodes across (6 cm, no pitching moment) on the floor right under the
 * thigh's front node, its mass centre 1 mm in front of the foot (so the chair needs a little push from the
 * thigh behind its foot and the recruitment always has a strictly feasible point); its attachment to the
 * ground only places it (CM). */
static study *seated(const seat_geometry *G, double theta_deg, double mu_seat, double mu_floor, int chair) {
  static char text[16384];
  int at = snprintf(text, sizeof text, "name: seated\n%s", SITTING);
  if (chair) {
    const char *exo = test_tmp("chairs.yaml");
    char et[2048];
    int n = snprintf(et, sizeof et, "name: chairs\nsegments:\n");
    for (int side = 0; side < 2; side++) {
      const double *front = G->node[side][THIGH_NODES - 1];
      n += snprintf(et + n, sizeof et - (size_t)n,
                    "  - {name: chair_%c, mass: %g, com: [%.17g, 0.5, %.17g], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}\n",
                    side ? 'l' : 'r', CHAIR_MASS, front[0] + CHAIR_LEAN, front[2]);
    }
    snprintf(et + n, sizeof et - (size_t)n, "frames:\n  - {name: base_r, segment: chair_r}\n  - {name: base_l, segment: chair_l}\n");
    test_write_text(exo, et);
    at += snprintf(text + at, sizeof text - (size_t)at,
                   "exoskeleton:\n  file: %s\n  attachments:\n    - {frame: base_r, body: ground}\n"
                   "    - {frame: base_l, body: ground}\n", exo);
  }
  at += snprintf(text + at, sizeof text - (size_t)at, "interfaces:\n");
  for (int side = 0; side < 2; side++) {
    const double *P = G->node[side][SEAT_POINT_NODE];
    at += snprintf(text + at, sizeof text - (size_t)at,
                   "  - name: seat_%c\n    kind: plane\n    segment: %s%s\n    body: femur_%c\n"
                   "    plane: {xyz: [%.17g, %.17g, %.17g], rpy: [0, 0, %.17g]}\n"
                   "    nodes: {from: " THIGH_FROM ", to: " THIGH_TO ", count: %d}\n"
                   "    friction: %.17g\n    strength: {bw_fraction: 0.4}\n",
                   side ? 'l' : 'r', chair ? "chair_" : "ground", chair ? (side ? "l" : "r") : "", side ? 'l' : 'r', P[0],
                   P[1], P[2], 90.0 - theta_deg, THIGH_NODES, mu_seat);
  }
  at += snprintf(text + at, sizeof text - (size_t)at, "ground:\n");
  feet_zones(text, sizeof text, &at, G->floor_y, mu_floor);
  for (int side = 0; chair && side < 2; side++) {
    const double *front = G->node[side][THIGH_NODES - 1];
    at += snprintf(text + at, sizeof text - (size_t)at,
                   "  - name: chair_foot_%c\n    body: chair_%c\n"
                   "    nodes: {from: [%.17g, %.17g, %.17g], to: [%.17g, %.17g, %.17g], count: 11}\n"
                   "    floor: {point: [0, %.17g, 0], normal: [0, 1, 0]}\n    friction: %.17g\n"
                   "    strength: {bw_fraction: 0.4}\n",
                   side ? 'l' : 'r', side ? 'l' : 'r', front[0], G->floor_y, front[2] - 0.03, front[0], G->floor_y,
                   front[2] + 0.03, G->floor_y, mu_floor);
  }
  return run_variant("seated.yaml", text, 0);
}

/* Net horizontal (x) force of the pelvis residuals, N. */
static double residual_x(const study *s) {
  const body_eq *eq = s->eq;
  double x = 0.0;
  for (int i = eq->col_residual; i < eq->col_residual + eq->nresidual; i++)
    if (eq->col_ref[i] == 0) x += eq->col_sign[i] * s->force[i];
  return x;
}

/* Seat friction swept at two seat angles and two floor frictions. */
static const double SEAT_MU[] = {0.1, 0.15, 0.2, 0.3, 0.4, 0.45, 0.5, 0.6, 0.8};
#define NSEAT_MU ((int)(sizeof SEAT_MU / sizeof *SEAT_MU))
static const double SEAT_THETA[2] = {10.0, 25.0}; /* deg: tan = 0.176, 0.466 */
static const double FLOOR_MU[2] = {0.3, 0.8};

/* Seats fixed in the world. Statics: the seat's resultant on the person lies in its friction pyramid
 * about n, so it can be vertical only for mu >= tan(theta); below, it tilts forward by at least
 * theta - atan(mu) and the floor must push the feet back by as much. Measured (share = 1 - feet / weight,
 * floor 0.3 | 0.8):
 *   theta 10: mu 0.1 0.569 | 0.573, 0.15 0.599 | 0.602, 0.2 0.614 | 0.619, >= 0.3 0.643-0.656 | 0.629-0.641;
 *   theta 25: mu 0.1 0.335 | 0.339, 0.2 0.377 | 0.389, 0.3 0.499 | 0.517, 0.4 0.589 | 0.593,
 *             >= 0.5 0.620-0.669 | 0.630-0.651.
 * So above tan(theta) the share is stable and hardly depends on the floor; below it the share falls,
 * gradually, but not to zero: the floor's friction braces the feet and the person stays on the slippery
 * seat (the thesis' sharp drop needs the seat's own support to be limited: the chair test below). */
static void inclined_seat_in_the_world(void **state) {
  (void)state;
  seat_geometry G;
  seat_geometry_make(&G);
  double W = G.weight, share[2][2][NSEAT_MU];
  for (int a = 0; a < 2; a++)
    for (int f = 0; f < 2; f++)
      for (int i = 0; i < NSEAT_MU; i++) {
        double theta = SEAT_THETA[a] * HEXI_DEG, mu = SEAT_MU[i];
        study *s = seated(&G, SEAT_THETA[a], mu, FLOOR_MU[f], 0);
        const contact_model *c = s->contact;
        assert_int_equal(c->ninterface, 4);
        share[a][f][i] = s->bw_share_exo[0];
        /* every seat node inside its pyramid; the nodes see the seat (full strength) */
        for (int k = c->iface_node[0]; k < c->iface_node[2]; k++) {
          assert_true(s->node[k].shear <= mu * s->node[k].normal * (1 + CONE_TOL) + CONE_TOL);
          assert_close(s->node[k].strength, 0.4 * W, 1e-9 * W);
        }
        double seat_x = 0.0, feet_x = s->iface[2].force[0] + s->iface[3].force[0];
        for (int side = 0; side < 2; side++) {
          const double *F = s->iface[side].force;
          seat_x += F[0];
          if (mu < tan(theta) && F[1] > 0.01 * W)
            /* the resultant cannot be steeper than the pyramid's edge: tilted forward by theta - atan(mu) */
            assert_true(F[0] / F[1] >= tan(theta - atan(mu)) * (1 - 1e-6));
        }
        /* static balance of the horizontal forces on the person: seats + floor + residuals = 0 */
        assert_close(seat_x + feet_x + residual_x(s), 0.0, BALANCE_RTOL * W);
        if (mu < tan(theta)) {
          /* the seats push the person forward, the floor holds the feet back */
          assert_true(seat_x > 0);
          assert_true(feet_x < 0);
        }
        assert_true(s->residual_force[0] < 0.01 * W);
        study_destroy(s);
      }
  for (int a = 0; a < 2; a++) {
    double tn = tan(SEAT_THETA[a] * HEXI_DEG);
    for (int f = 0; f < 2; f++) {
      const double *sh = share[a][f], top = sh[NSEAT_MU - 1];
      assert_true(top > 0.6 && top < 0.75); /* the thesis' Chairless Chair carried 66 % */
      for (int i = 0; i < NSEAT_MU; i++) {
        /* stable above the threshold: within 0.06 of the share at mu 0.8, against a fall of 0.33 below it
         * (AnyBody's friction directions are not normalised, so the cost of an element changes with mu and
         * moves the optimum even where friction does not limit: measured up to 0.049) */
        if (SEAT_MU[i] > tn + 0.02) assert_close(sh[i], top, 0.06);
        /* ... and the floor hardly matters there: measured <= 0.018 */
        if (SEAT_MU[i] > tn + 0.02) assert_close(share[a][0][i], share[a][1][i], 0.04);
      }
      /* below it the steep seat loses support, but the floor's grip keeps it well above zero */
      if (a == 1) {
        assert_true(sh[0] < top - 0.25);
        assert_true(sh[0] > 0.2);
      }
    }
  }
  /* the more horizontal seat needs less friction: at mu 0.1 it loses far less than the steep one */
  for (int f = 0; f < 2; f++)
    assert_true(share[0][f][NSEAT_MU - 1] - share[0][f][0] < 0.5 * (share[1][f][NSEAT_MU - 1] - share[1][f][0]));
}

/* Seats on chairs standing on the floor, as the thesis modelled the Chairless Chair (the seat is part
 * of an exoskeleton whose feet stand on the ground). Statics of each chair (its own weight goes through its
 * foot but for a 1 mm lean: nearly a two-force member): its foot takes no pitching moment, so the
 * person's push on the seat must pass through the foot, which
 * lies right under the thigh's front node: the push is vertical (its CoP on the front node) or tilted
 * backwards (further back) — never forward. The seat can give a vertical push only with
 * mu >= tan(theta) (0.176 at 10 deg, 0.466 at 25 deg): below that the chairs carry nothing at all and the
 * person stands on the feet (the chairs' 1 mm lean costs them 0.1-2 N of push); above it they carry most of
 * the weight. Measured share (floor 0.3 | 0.8):
 *   theta 10: mu 0.1, 0.15: 0.004-0.006 | 0.004-0.006; mu 0.2 ... 0.8: 0.647-0.737 | 0.645-0.708;
 *   theta 25: mu 0.1 ... 0.45: 0.003-0.009 | 0.003-0.009; mu 0.5 ... 0.8: 0.683-0.713 | 0.670-0.713.
 * The threshold is the same for both floors: the floor's friction moves the share above it by up to 0.057
 * (the chairs' feet then allow a more or less tilted push), never across it. */
static void inclined_seat_on_a_chair(void **state) {
  (void)state;
  seat_geometry G;
  seat_geometry_make(&G);
  /* every thigh node lies behind (or at) the chair's foot, so no push through the foot tilts forward */
  for (int side = 0; side < 2; side++)
    for (int k = 0; k < THIGH_NODES; k++) assert_true(G.node[side][k][0] <= G.node[side][THIGH_NODES - 1][0] + 1e-12);
  double W = G.weight, share[2][2][NSEAT_MU];
  for (int a = 0; a < 2; a++)
    for (int f = 0; f < 2; f++)
      for (int i = 0; i < NSEAT_MU; i++) {
        double tn = tan(SEAT_THETA[a] * HEXI_DEG), mu = SEAT_MU[i];
        study *s = seated(&G, SEAT_THETA[a], mu, FLOOR_MU[f], 1);
        const contact_model *c = s->contact;
        assert_int_equal(c->ninterface, 6); /* two seats, two feet, two chair feet */
        share[a][f][i] = s->bw_share_exo[0];
        for (int side = 0; side < 2; side++) {
          const contact_iface_result *seat = &s->iface[side], *foot = &s->iface[4 + side];
          /* the floor holds the chair against the push on its seat and its weight */
          for (int d = 0; d < 3; d++)
            assert_close(foot->force[d], seat->force[d] + (d == 1 ? CHAIR_MASS * G0 : 0.0), BALANCE_RTOL * W);
          if (seat->normal > CONTACT_COP_MIN_N) {
            /* ... and the foot takes no pitching moment: about its line, the push on the seat balances the
             * chair's weight 1 mm in front of it ((c - b) x m g; 1e-4 N m: the balance is exact to 1e-6, a
             * 1 mm shift of a 250 N push would be 0.25 N m) */
            double b[3] = {G.node[side][THIGH_NODES - 1][0], G.floor_y, 0}, r[3], m[3];
            double lean[3] = {CHAIR_LEAN, 0, 0}, weight[3] = {0, -CHAIR_MASS * G0, 0}, mw[3];
            hexi_v3_sub(r, seat->cop_ground, b);
            hexi_v3_cross(m, r, seat->force);
            hexi_v3_cross(mw, lean, weight);
            assert_close(m[2], mw[2], 1e-4);
          }
        }
        if (mu < tn - 0.01) {
          /* the chairs carry nothing; the feet carry the person, and the model balances (no residual) */
          for (int side = 0; side < 2; side++) assert_true(s->iface[side].normal < 2 * CHAIR_MASS * G0);
          assert_true(share[a][f][i] < 0.03); /* measured <= 0.009: the lean, and the residuals' 2.3 N */
          assert_true(s->residual_force[0] < 0.01 * W);
        } else if (mu > tn + 0.01) {
          assert_true(share[a][f][i] > 0.6);
          assert_true(s->residual_force[0] < 0.01 * W);
        }
        study_destroy(s);
      }
  /* the jump is between the same two frictions for both floors, and at a lower friction for the more
   * horizontal seat (mu 0.15 -> 0.2 at 10 deg, 0.45 -> 0.5 at 25 deg) */
  for (int a = 0; a < 2; a++) {
    int jump = -1;
    for (int i = 1; i < NSEAT_MU; i++)
      if (share[a][0][i] - share[a][0][i - 1] > 0.5) jump = i;
    assert_true(jump > 0);
    assert_true(SEAT_MU[jump - 1] < tan(SEAT_THETA[a] * HEXI_DEG) && SEAT_MU[jump] > tan(SEAT_THETA[a] * HEXI_DEG));
    assert_true(share[a][1][jump] - share[a][1][jump - 1] > 0.5);
    for (int i = 0; i < NSEAT_MU; i++) assert_close(share[a][0][i], share[a][1][i], 0.08); /* against the 0.64 jump */
  }
}

/* ------------------------------------------------------------ 2. a curved seat (thesis ch. 4) */

/* data/examples/seat.stl (205 x 115 mm, curved along and across, mm; front +x, top +z) fixed in the
 * world under the right thigh with the thigh of seat_thigh.stl (its axis 62 mm above the seat's centre,
 * hip end 200 mm behind it) given in the same (segment) frame: both placed so that the thigh's axis
 * runs along the femur, hip centre to knee, in the sitting posture above; ground zones under both feet.
 * The seat: mesh x along the femur, z up: rpy [-90, 0, -phi], phi the femur's fall towards the knee. */
typedef struct curved_seat {
  char mesh_pose[256];    /* "xyz: [...], rpy: [...]" */
  double up[3], front[3]; /* the seat's up and front in ground */
  double floor_y, weight;
} curved_seat;

#define SEAT_LENGTH 0.205 /* m, front to rear (data/examples/README.md) */
#define SEAT_ROWS 40

static void curved_seat_make(curved_seat *C) {
  pose p = pose_of(SITTING);
  static const double zero[3] = {0, 0, 0};
  double hip[3], knee[3], d[3];
  to_ground(&p, "femur_r", zero, hip);
  to_ground(&p, "tibia_r", zero, knee);
  hexi_v3_sub(d, knee, hip);
  double phi = atan2(-d[1], d[0]), rpy[3] = {-HEXI_PI / 2, 0, -phi}, R[9], axis_hip[3] = {-0.2, 0, 0.062}, a[3], o[3];
  hexi_m3_from_rpy(rpy, R);
  hexi_m3_vec(a, R, axis_hip);
  hexi_v3_sub(o, hip, a); /* the thigh's hip end on the hip centre */
  snprintf(C->mesh_pose, sizeof C->mesh_pose, "xyz: [%.17g, %.17g, %.17g], rpy: [-90, 0, %.17g]", o[0], o[1], o[2],
           -phi / HEXI_DEG);
  hexi_v3_set(C->up, R[2], R[5], R[8]);
  hexi_v3_set(C->front, R[0], R[3], R[6]);
  C->floor_y = floor_height(&p);
  C->weight = p.s->body_weight_n;
  pose_free(&p);
}

static study *curved(const curved_seat *C, double s0, double c1, double c2) {
  static char text[8192];
  int at = snprintf(text, sizeof text,
                    "name: curved_seat\n%s"
                    "interfaces:\n  - name: seat\n    kind: seat\n    segment: ground\n    body: femur_r\n"
                    "    mesh: {file: %s/examples/seat.stl, unit: mm, %s}\n"
                    "    limb: {mesh: %s/examples/seat_thigh.stl, unit: mm, %s, frame: segment}\n"
                    "    sampling: {grid: %dx20, up: [%.17g, %.17g, %.17g], front: [%.17g, %.17g, %.17g]}\n"
                    "    strength: {s0: %g, c1: %g, c2: %g}\n"
                    "ground:\n",
                    SITTING, HEXI_DATA_DIR, C->mesh_pose, HEXI_DATA_DIR, C->mesh_pose, SEAT_ROWS, C->up[0], C->up[1],
                    C->up[2], C->front[0], C->front[1], C->front[2], s0, c1, c2);
  feet_zones(text, sizeof text, &at, C->floor_y, CONTACT_FRICTION);
  return run_variant("curved_seat.yaml", text, 0);
}

/* Strength swept as in the thesis' Fig. 9. Support (the seat's vertical force) grows with the strength
 * and saturates (cheap elements take over from the legs until the posture's statics limit them); the CoP,
 * measured from the seat's front edge, moves to the rear (strong elements make the longest lever about the
 * knee cheap). Measured (weight 724 N):
 *   S0 N      2      5      9      20     50     150
 *   support  293    387    413    441    458    462  N
 *   CoP     0.116  0.139  0.153  0.167  0.179  0.186 m (seat 0.205 m long)
 * A gradient c1 0.8 (rear row), c2 1.2 (front row) strengthens the front and moves the CoP forward by
 * 3-4 mm at S0 9 and 20 N (the thesis: under 1 cm in the optimal zone). */
static void curved_seat_strength(void **state) {
  (void)state;
  curved_seat C;
  curved_seat_make(&C);
  static const double S[] = {2, 5, 9, 20, 50, 150};
  enum { NS = (int)(sizeof S / sizeof *S) };
  double W = C.weight, support[NS], cop[NS];
  for (int i = 0; i < NS; i++) {
    study *s = curved(&C, S[i], 1.0, 1.0);
    const contact_model *c = s->contact;
    assert_int_equal(c->iface_rows[0], SEAT_ROWS);
    assert_int_equal(c->iface_node[1] - c->iface_node[0], SEAT_ROWS * 20);
    support[i] = s->iface[0].force[1];
    cop[i] = s->iface[0].cop[0];
    /* the thigh presses into the seat's ends by up to 11 mm and stands 14 mm off it: inside the window */
    for (int k = c->iface_node[0]; k < c->iface_node[1]; k++) assert_close(s->node[k].strength, S[i], 1e-12 * S[i]);
    assert_true(cop[i] > 0 && cop[i] < SEAT_LENGTH);
    assert_true(s->residual_force[0] < CONTACT_RESIDUAL_WARN_BW * W);
    study_destroy(s);
  }
  for (int i = 1; i < NS; i++) {
    assert_true(support[i] > support[i - 1]);   /* grows ... */
    assert_true(cop[i] > cop[i - 1]);           /* ... and the CoP moves rearwards */
  }
  assert_true(support[2] - support[0] > 0.1 * W);        /* 2 -> 9 N: +17 % of the weight */
  assert_true(support[NS - 1] - support[NS - 2] < 0.02 * W); /* 50 -> 150 N: +0.6 %: saturated */
  assert_true(cop[NS - 1] > 0.85 * SEAT_LENGTH);          /* strong elements: the rear of the seat */
  assert_true(cop[NS - 1] - cop[2] > 0.02);               /* 3.3 cm behind the CoP at 9 N */
  /* the gradient: front row c2 x S0, rear row c1 x S0, linear between (eq. 16 counts rows from the rear) */
  for (int j = 2; j <= 3; j++) {
    study *g = curved(&C, S[j], 0.8, 1.2);
    const contact_model *c = g->contact;
    for (int k = c->iface_node[0]; k < c->iface_node[1]; k++) {
      double expect = S[j] * (0.8 + (SEAT_ROWS - 1 - c->node_row[k]) * 0.4 / (SEAT_ROWS - 1));
      assert_close(c->node_strength[k], expect, 1e-12 * S[j]);
      if (c->node_row[k] == 0) assert_close(c->node_strength[k], 1.2 * S[j], 1e-12 * S[j]);
    }
    /* forward by more than 2 mm (measured 4.0 and 3.1 mm), but under the thesis' 1 cm */
    assert_true(g->iface[0].cop[0] < cop[j] - 0.002);
    assert_true(g->iface[0].cop[0] > cop[j] - 0.01);
    study_destroy(g);
  }
}

/* ------------------------------------------------------------ 3. ideal assistance against contact */

/* The crouch of CUFF_STUDY (tests/test_contact.c): a 1.75 m, 70 kg subject, the floor given as known
 * forces carrying exactly the subject (2 x 343.3 N), the cuffs' limbs coaxial with the cuffs. */
#define CROUCH                                                                                                      \
  "subject: {height: 1.75, mass: 70, sex: male}\n"                                                                \
  "posture: {hip_flexion_r: 40, hip_flexion_l: 40, knee_angle_r: -60, knee_angle_l: -60, ankle_angle_r: 15,\n"    \
  "          ankle_angle_l: 15, pelvis_ty: 0.85, lumbar_extension: -10}\n"
#define CROUCH_FLOOR                                                                                              \
  "loads:\n"                                                                                                      \
  "  - {name: floor_r, body: calcn_r, force: [0, 343.325, 0], point: [0.0054, 0, 0], frame: ground}\n"           \
  "  - {name: floor_l, body: calcn_l, force: [0, 343.325, 0], point: [0.0054, 0, 0], frame: ground}\n"
#define THIGH_STRAP "{name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]"
#define SHANK_STRAP                                                                                               \
  "{name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0], "     \
  "constrain: [tx, ty]}"
#define THIGH_CUFF                                                                                                \
  "  - name: thigh\n    kind: cuff\n    segment: thigh_shell\n    body: femur_r\n"                                 \
  "    mesh: {file: " HEXI_DATA_DIR "/examples/thigh_cuff.stl, unit: mm}\n"                                       \
  "    limb: {mesh: " HEXI_DATA_DIR "/examples/thigh_limb.stl, unit: mm, frame: segment}\n"
#define SHANK_CUFF                                                                                                \
  "  - name: shank\n    kind: cuff\n    segment: shank_shell\n    body: tibia_r\n"                                 \
  "    mesh: {file: " HEXI_DATA_DIR "/examples/shank_cuff.stl, unit: mm}\n"                                       \
  "    limb: {mesh: " HEXI_DATA_DIR "/examples/shank_limb.stl, unit: mm, frame: segment}\n"

/* The knee exoskeleton of data/examples/exo/knee_exo.yaml (same geometry, frames, hinge and rail) with
 * masses of 1 mg (the reader wants mass > 0: 3e-5 N of weight in all) and one cable pulling 60 N over the
 * knee; or only its thigh shell (thigh_only). */
static const char *light_exo(int thigh_only) {
  const char *path = test_tmp(thigh_only ? "light_thigh_exo.yaml" : "light_knee_exo.yaml");
  const char *seg = "  - {name: %s, mass: 1e-6, com: %s, inertia: {ixx: 1e-9, iyy: 1e-9, izz: 1e-9}}\n";
  char text[4096];
  int n = snprintf(text, sizeof text, "name: light_knee_exo\nlength_unit: mm\nsegments:\n");
  n += snprintf(text + n, sizeof text - (size_t)n, seg, "thigh_shell", "[60, 0, -80]");
  if (!thigh_only) {
    n += snprintf(text + n, sizeof text - (size_t)n, seg, "shank_upper", "[0, 40, -60]");
    n += snprintf(text + n, sizeof text - (size_t)n, seg, "shank_shell", "[55, 0, -60]");
    n += snprintf(text + n, sizeof text - (size_t)n,
                  "joints:\n"
                  "  - {name: knee, type: revolute, parent: thigh_shell, child: shank_upper, origin: {xyz: [0, 0, -420]},"
                  " axis: [0, 1, 0], limits: [-5, 120]}\n"
                  "  - {name: shank_rail, type: prismatic, parent: shank_upper, child: shank_shell, origin: {xyz: [0, 0, "
                  "-100]}, axis: [0, 0, -1], limits: [0, 60], locked: true, value: 25}\n");
  }
  n += snprintf(text + n, sizeof text - (size_t)n, "frames:\n  - {name: thigh_cuff_centre, segment: thigh_shell, origin: {xyz: [80, 0, -80]}}\n");
  if (!thigh_only)
    snprintf(text + n, sizeof text - (size_t)n,
             "  - {name: shank_cuff_centre, segment: shank_shell, origin: {xyz: [65, 0, -60]}}\n"
             "cables:\n  - name: knee_extension_assist\n    points:\n      - {segment: thigh_shell, at: [90, 0, -200]}\n"
             "      - {segment: thigh_shell, at: [95, 0, -400]}\n      - {segment: shank_shell, at: [70, 0, -20]}\n"
             "    tension: 60\n");
  test_write_text(path, text);
  return path;
}

/* Activations that statics makes equal: 1e-6 of activation. The exoskeleton's 3e-5 N of weight make at
 * most 1.5e-5 N m about a joint, 1e-7 of activation of a muscle of 1 kN on a 4 cm arm; measured 4e-9
 * (thigh shell) and 3e-8 (knee exoskeleton), against 1.3e-3 and 1.6e-3 for CM and KJ without dummy
 * segments. */
#define SAME_ACTIVATION 1e-6

/* A massless thigh shell held by its cuff, carrying a 40 N tool clipped to it: whatever the contact
 * elements do, the shell's equilibrium makes their resultant on the femur the tool's load (force and
 * moment), which is what IA applies to the femur through its weld and KJ through the strap. A rigid
 * body's generalized forces depend on that resultant only, so muscle activations agree. */
static void ia_equals_cm_on_a_thigh_shell(void **state) {
  (void)state;
  char text[8192];
  snprintf(text, sizeof text,
           "name: thigh_shell_tool\n" CROUCH
           "loads:\n" /* the floor carries the subject and the tool */
           "  - {name: floor_r, body: calcn_r, force: [0, 363.325, 0], point: [0.0054, 0, 0], frame: ground}\n"
           "  - {name: floor_l, body: calcn_l, force: [0, 363.325, 0], point: [0.0054, 0, 0], frame: ground}\n"
           "  - {name: tool, body: thigh_shell, force: [0, -40, 0], point: [0.1, 0.02, -0.12], frame: ground}\n"
           "exoskeleton:\n  file: %s\n  attachments:\n    - " THIGH_STRAP "}\n"
           "interfaces:\n" THIGH_CUFF "variants: [IA, CM, KJ]\n",
           light_exo(1));
  study *ia = run_variant("thigh_shell_tool.yaml", text, 0), *cm = run_variant("thigh_shell_tool.yaml", text, 1),
        *kj = run_variant("thigh_shell_tool.yaml", text, 2);
  assert_true(ia->variant.ideal);
  assert_non_null(cm->contact);
  /* the cuff carries the tool: on the human, the tool's 40 N down (1e-5 N of shell weight aside) */
  const double *F = cm->iface[0].force;
  assert_close(F[0], 0.0, 1e-4);
  assert_close(F[1], -40.0, 1e-4);
  assert_close(F[2], 0.0, 1e-4);
  assert_true(cm->iface[0].normal > 40.0); /* it presses on the thigh to hold it: 158 N of normal force */
  double d_cm = muscles_apart(ia, cm), d_kj = muscles_apart(ia, kj);
  assert_true(d_cm < SAME_ACTIVATION);
  assert_true(d_kj < SAME_ACTIVATION);
  study_destroy(ia);
  study_destroy(cm);
  study_destroy(kj);
}

/* The massless knee exoskeleton with its 60 N cable over the knee. With dummy segments (CM_DS, KJDS) the
 * exoskeleton bends about the human knee's own axes and its links are the knee's reactions, so for
 * every motion the human can make the exoskeleton moves rigidly with it and the links do no work: by
 * virtual work the loads its cuffs or straps put on the human have the generalized forces of the cable
 * alone — IA's. The muscles then see IA's loads: equal activations. Without dummy segments (CM, KJ) the
 * exoskeleton's hinge is not the human's knee (gait2392's tibia translates with flexion), so the
 * exoskeleton is a strut across the knee and carries a little of the knee moment: measured knee moment of
 * the muscles 56.0045 N m (IA, CM_DS, KJDS), 56.235 (CM, 200 N elements), 56.275 (KJ). */
static void dummy_segments_equal_ideal_assistance(void **state) {
  (void)state;
  char text[8192];
  snprintf(text, sizeof text,
           "name: light_knee_exo\n" CROUCH CROUCH_FLOOR "exoskeleton:\n  file: %s\n  attachments:\n    - " THIGH_STRAP
           "}\n    - " SHANK_STRAP "\n"
           "interfaces:\n" THIGH_CUFF SHANK_CUFF
           "variants: [IA, CM, KJ, {name: CM_DS, kinetics: contact, dummy_segments: true}, KJDS]\n",
           light_exo(0));
  study *v[5];
  for (int k = 0; k < 5; k++) v[k] = run_variant("light_knee_study.yaml", text, k);
  const study *ia = v[0], *cm = v[1], *kj = v[2], *cmds = v[3], *kjds = v[4];
  assert_string_equal(cmds->variant.name, "CM_DS");
  assert_true(cmds->variant.dummy_segments && kjds->variant.dummy_segments);
  int knee = body_model_coord(ia->model, "knee_angle_r");
  double tau_ia = ia->recruit_tau[knee];
  assert_true(fabs(tau_ia) > 20.0); /* the crouch loads the knee: 56 N m */
  assert_true(muscles_apart(ia, cmds) < SAME_ACTIVATION);
  assert_true(muscles_apart(ia, kjds) < SAME_ACTIVATION);
  assert_close(cmds->recruit_tau[knee], tau_ia, 1e-3 * fabs(tau_ia));
  assert_close(kjds->recruit_tau[knee], tau_ia, 1e-3 * fabs(tau_ia));
  /* the strut: CM and KJ differ from IA (by 0.4-0.5 % of the knee moment here; more with strong contact
   * or a misaligned hinge: misaligned_knee_unloads_the_vasti) */
  assert_true(muscles_apart(ia, cm) > 100 * SAME_ACTIVATION);
  assert_true(muscles_apart(ia, kj) > 100 * SAME_ACTIVATION);
  assert_true(fabs(cm->recruit_tau[knee] - tau_ia) > 1e-3 * fabs(tau_ia));
  for (int k = 0; k < 5; k++) study_destroy(v[k]);
}

/* ------------------------------------------------------------ 4. a weld's reactions by hand */

/* One rigid segment (3 kg, mass centre off its origin) welded to the torso by one attachment holding all
 * six directions, its frame E at the segment's origin: under KJ the weld is the segment's only support, so
 * its reaction on the segment by the human is F = -m g (straight up, m g0) and, about E's origin,
 * M = (c - E) x F with c the mass centre — E and c put in ground by hand from the torso's pose and the
 * attachment's xyz and rpy. 1e-9 relative: the weld's reactions are solved exactly (free columns). */
static void kj_weld_reactions_by_hand(void **state) {
  (void)state;
  const double m = 3.0, c_local[3] = {0.05, -0.1, 0.02}, H_xyz[3] = {-0.15, 0.30, 0.02}, H_rpy_deg[3] = {5, -10, 20};
  const char *exo = test_tmp("backpack.yaml");
  char text[4096];
  snprintf(text, sizeof text,
           "name: backpack\nsegments:\n  - {name: pack, mass: %g, com: [%g, %g, %g], inertia: {ixx: 0.05, iyy: 0.04, "
           "izz: 0.03}}\nframes:\n  - {name: mount, segment: pack}\n",
           m, c_local[0], c_local[1], c_local[2]);
  test_write_text(exo, text);
  const char *posture = "subject: {height: 1.75, mass: 70, sex: male}\nposture: {lumbar_extension: -20, pelvis_tilt: 5}\n";
  pose p = pose_of(posture);
  double floor_y = floor_height(&p);
  int at = snprintf(text, sizeof text,
                    "name: backpack_weld\n%sexoskeleton:\n  file: %s\n  attachments:\n"
                    "    - {name: weld, frame: mount, body: torso, xyz: [%g, %g, %g], rpy: [%g, %g, %g]}\n"
                    "variants: [KJ]\nground:\n",
                    posture, exo, H_xyz[0], H_xyz[1], H_xyz[2], H_rpy_deg[0], H_rpy_deg[1], H_rpy_deg[2]);
  feet_zones(text, sizeof text, &at, floor_y, CONTACT_FRICTION);
  study *s = run_variant("backpack_weld.yaml", text, 0);
  assert_int_equal(s->exo->nattach, 1);
  assert_true(s->fit.max_translation_m < 1e-9 && s->fit.max_rotation_rad < 1e-9);
  /* by hand: E = torso origin + R_torso H_xyz; c = E + R_torso R_H c_local */
  double E[3], rpy[3], RH[9], Rc[3], c[3], F[3] = {0, m * G0, 0}, r[3], M[3];
  to_ground(&p, "torso", H_xyz, E);
  for (int k = 0; k < 3; k++) rpy[k] = H_rpy_deg[k] * HEXI_DEG;
  hexi_m3_from_rpy(rpy, RH);
  hexi_m3_vec(Rc, RH, c_local);
  hexi_m3_vec(c, p.kin->body_R + 9 * body_model_body(p.s->model, "torso"), Rc);
  hexi_v3_add(c, c, E);
  hexi_v3_sub(r, c, E);
  hexi_v3_cross(M, r, F);
  const double *R = s->attach_reaction; /* frame 0, attachment 0: force, moment about E */
  double scale = m * G0;
  for (int k = 0; k < 3; k++) {
    assert_close(R[k], F[k], 1e-9 * scale);
    assert_close(R[3 + k], M[k], 1e-9 * scale * hexi_v3_norm(r));
  }
  assert_true(hexi_v3_norm(M) > 1.0); /* the lever is real: measured M (-0.580, 0, 1.646) N m, |c - E| 0.114 m */
  /* the study's own mass centre of the pack agrees with the hand's */
  int pack = body_model_body(s->model, "pack");
  for (int k = 0; k < 3; k++) assert_close(s->body_com[3 * pack + k], c[k], 1e-12);
  study_destroy(s);
  pose_free(&p);
}

/* ------------------------------------------------------------ 5. a misaligned exoskeleton knee */

/* The knee exoskeleton of data/examples/exo/knee_exo.yaml (1.9 kg, its cables' tensions at t = 0: the
 * gravity compensation's 30 N) in the crouch, its thigh strap 2 cm anterior of where it fits
 * (misalignment xyz 0.02 along the femur's anterior axis), the shank strap sliding along the shank, both
 * cuffs with 6000 N elements (the thesis' released model), the floor predicted by ground zones (each
 * variant carries its own weight: IA has no exoskeleton mass). The exoskeleton hinge then sits 2 cm off
 * the human knee and under CM the strong contact elements hold the kinematic mismatch: the loop human
 * knee - cuffs - hinge carries kilonewtons and takes most of the knee extension moment off the vasti.
 * Dummy segments close the loop through the human knee instead, and the vasti are back to IA's, the rest
 * of the difference being the exoskeleton's weight on the leg. Measured (vastus lateralis, medialis,
 * intermedius): IA 0.349 0.292 0.307; CM 0.142 0.119 0.125 (normal force on the thigh and shank cuffs
 * 10.4 and 9.5 kN); CM_DS 0.358 0.299 0.314 (46 and 20 N, largest cuff element activation 2.2e-4). */
static void misaligned_knee_unloads_the_vasti(void **state) {
  (void)state;
  pose p = pose_of(CROUCH);
  double floor_y = floor_height(&p);
  pose_free(&p);
  char text[8192];
  int at = snprintf(text, sizeof text,
                    "name: misaligned_knee\n" CROUCH "exoskeleton:\n  file: " KNEE_EXO "\n  attachments:\n"
                    "    - " THIGH_STRAP ", misalignment: {xyz: [0.02, 0, 0]}}\n    - " SHANK_STRAP "\n"
                    "interfaces:\n" THIGH_CUFF "    strength: 6000\n" SHANK_CUFF "    strength: 6000\n"
                    "variants: [IA, CM, {name: CM_DS, kinetics: contact, dummy_segments: true}]\nground:\n");
  feet_zones(text, sizeof text, &at, floor_y, CONTACT_FRICTION);
  study *ia = run_variant("misaligned_knee.yaml", text, 0), *cm = run_variant("misaligned_knee.yaml", text, 1),
        *ds = run_variant("misaligned_knee.yaml", text, 2);
  static const char *vasti[3] = {"vas_lat_r", "vas_med_r", "vas_int_r"};
  for (int i = 0; i < 3; i++) {
    double a_ia = activation(ia, vasti[i]), a_cm = activation(cm, vasti[i]), a_ds = activation(ds, vasti[i]);
    assert_true(a_ia > 0.2);
    assert_true(a_cm < 0.5 * a_ia); /* unloaded: 0.41 of IA's */
    assert_close(a_ds, a_ia, 0.02); /* back within 0.02 of activation (measured 0.007-0.008) */
  }
  /* the squeeze: kilonewtons through the cuffs under CM, the exoskeleton's weight and cable under CM_DS */
  assert_true(cm->iface[0].normal > 2000 && cm->iface[1].normal > 2000);
  assert_true(ds->iface[0].normal < 200 && ds->iface[1].normal < 200);
  for (int i = 0; i < 2; i++) assert_true(ds->iface[i].max_activation < 1e-3); /* the thesis: under 0.1 % with DS */
  study_destroy(ia);
  study_destroy(cm);
  study_destroy(ds);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(inclined_seat_in_the_world),
      cmocka_unit_test(inclined_seat_on_a_chair),
      cmocka_unit_test(curved_seat_strength),
      cmocka_unit_test(ia_equals_cm_on_a_thigh_shell),
      cmocka_unit_test(dummy_segments_equal_ideal_assistance),
      cmocka_unit_test(kj_weld_reactions_by_hand),
      cmocka_unit_test(misaligned_knee_unloads_the_vasti),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
