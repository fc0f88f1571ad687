/* hexi model-info MODEL: what hexi reads from an OpenSim model — bodies, joints,
 * coordinates, muscles, with counts and the total mass (docs/model.md); with --height
 * and --mass, the model scaled to that subject by the length–mass–fat law (docs/scaling.md). */
#include "app/cli.h"
#include "cad_in/cad_in.h"
#include "solver/solver.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#ifndef HEXI_DATA_DIR
#define HEXI_DATA_DIR "data"
#endif
/* The default human model, under the data directory (HEXI_DATA overrides it, as for the demo). */
#define DEFAULT_MODEL "models/gait2392_thelen2003muscle.osim"

#define DEG_PER_RAD 57.29577951308232 /* 180 / pi */
#define CM_PER_M 100.0

static const char *motion_name(int motion) {
  return motion == CADIN_OSIM_TRANSLATIONAL ? "translational" : motion == CADIN_OSIM_COUPLED ? "coupled" : "rotational";
}

static const char *muscle_type_name(int type) {
  return type == CADIN_OSIM_MILLARD2012 ? "Millard2012EquilibriumMuscle" : "Thelen2003Muscle";
}

/* Counts of conditional and moving points of muscle i. */
static void point_kinds(const solver_model *m, int i, int *nconditional, int *nmoving) {
  *nconditional = *nmoving = 0;
  for (int p = m->muscle_point_start[i]; p < m->muscle_point_start[i + 1]; p++) {
    *nconditional += m->point_type[p] == CADIN_OSIM_CONDITIONAL;
    *nmoving += m->point_type[p] == CADIN_OSIM_MOVING;
  }
}

/* Names of the coordinates driving joint j, comma-separated, into buf. */
static void joint_coords(const solver_model *m, int j, char *buf, size_t size) {
  buf[0] = 0;
  for (int c = 0; c < m->ncoord; c++)
    if (m->coord_joint[c] == j) {
      size_t len = strlen(buf);
      snprintf(buf + len, size - len, "%s%s", len ? "," : "", m->coord_name[c]);
    }
}

static cJSON *json_array(const double *v, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int k = 0; k < n; k++) cJSON_AddItemToArray(a, cJSON_CreateNumber(v[k]));
  return a;
}

static cJSON *json_scaling(const solver_subject *s, const solver_scale_report *r, const char *sex) {
  cJSON *e = cJSON_CreateObject();
  cJSON_AddStringToObject(e, "law", "length-mass-fat");
  cJSON_AddNumberToObject(e, "height_m", s->height_m);
  cJSON_AddNumberToObject(e, "mass_kg", s->mass_kg);
  cJSON_AddStringToObject(e, "sex", sex);
  cJSON_AddNumberToObject(e, "bmi_kg_m2", r->bmi);
  cJSON_AddNumberToObject(e, "fat_fraction", r->fat_fraction);
  cJSON_AddBoolToObject(e, "fat_from_bmi", r->fat_from_bmi);
  cJSON_AddNumberToObject(e, "ref_height_m", r->ref_height_m);
  cJSON_AddNumberToObject(e, "ref_mass_kg", r->ref_mass_kg);
  cJSON_AddNumberToObject(e, "ref_bmi_kg_m2", r->ref_bmi);
  cJSON_AddNumberToObject(e, "ref_fat_fraction", r->ref_fat_fraction);
  cJSON_AddBoolToObject(e, "ref_fat_from_bmi", r->ref_fat_from_bmi);
  cJSON_AddNumberToObject(e, "length_factor", r->length_factor);
  cJSON_AddNumberToObject(e, "mass_factor", r->mass_factor);
  cJSON_AddNumberToObject(e, "inertia_factor", r->inertia_factor);
  cJSON_AddNumberToObject(e, "strength_factor", r->strength_factor);
  return e;
}

/* Distance from body b's parent body origin to its own origin at the pose of kin, m
 * (the joint-to-joint length of the parent segment, hip to knee for the tibia). */
static double parent_distance(const solver_model *m, const solver_kin *kin, int b) {
  double d[3];
  hexi_v3_sub(d, kin->body_p + 3 * b, kin->body_p + 3 * m->joint_parent[m->body_joint[b]]);
  return hexi_v3_norm(d);
}

/* Scaling as text: the subject, the reference and the factors. */
static void print_scaling(const solver_subject *s, const solver_scale_report *r, const char *sex) {
  printf("scaling      length-mass-fat law (docs/scaling.md)\n");
  printf("  subject    height %.4g m, mass %.6g kg, %s, BMI %.4g kg/m^2, fat %.4g %%%s\n", s->height_m, s->mass_kg, sex,
         r->bmi, 100 * r->fat_fraction,
         r->fat_from_bmi ? " (from BMI, Frankenfield et al. 2001)" : " (given)");
  printf("  reference  height %.4g m, mass %.6g kg, BMI %.4g kg/m^2, fat %.4g %%%s\n", r->ref_height_m, r->ref_mass_kg,
         r->ref_bmi, 100 * r->ref_fat_fraction, r->ref_fat_from_bmi ? " (from BMI, male)" : " (given)");
  printf("  factors    length %.6g, mass %.6g, inertia %.6g, strength factor %.6g\n", r->length_factor, r->mass_factor,
         r->inertia_factor, r->strength_factor);
}

static int print_json(const char *path, const solver_model *m, const solver_kin *kin, int nskipped,
                      const solver_subject *subject, const solver_scale_report *scaling, const char *sex) {
  cJSON *o = cJSON_CreateObject();
  char buf[1024];
  cJSON_AddStringToObject(o, "file", path);
  cJSON_AddStringToObject(o, "name", m->name);
  cJSON_AddNumberToObject(o, "total_mass_kg", solver_model_total_mass(m));
  if (scaling) {
    cJSON *e = json_scaling(subject, scaling, sex), *lengths = cJSON_AddArrayToObject(e, "lengths");
    for (int b = 1; b < m->nbody; b++)
      if (m->joint_parent[m->body_joint[b]] != SOLVER_GROUND) {
        cJSON *l = cJSON_CreateObject();
        cJSON_AddStringToObject(l, "from", m->body_name[m->joint_parent[m->body_joint[b]]]);
        cJSON_AddStringToObject(l, "to", m->body_name[b]);
        cJSON_AddNumberToObject(l, "length_m", parent_distance(m, kin, b));
        cJSON_AddItemToArray(lengths, l);
      }
    cJSON_AddItemToObject(o, "scaling", e);
  }
  cJSON_AddItemToObject(o, "gravity_m_s2", json_array(m->gravity, 3));
  cJSON_AddNumberToObject(o, "skipped_elements", nskipped);
  cJSON *counts = cJSON_AddObjectToObject(o, "counts");
  cJSON_AddNumberToObject(counts, "bodies", m->nbody - 1);
  cJSON_AddNumberToObject(counts, "joints", m->njoint);
  cJSON_AddNumberToObject(counts, "coordinates", m->ncoord);
  cJSON_AddNumberToObject(counts, "couplers", m->ncoupler);
  cJSON_AddNumberToObject(counts, "muscles", m->nmuscle);
  cJSON_AddNumberToObject(counts, "path_points", m->npoint);
  cJSON *bodies = cJSON_AddArrayToObject(o, "bodies");
  for (int b = 1; b < m->nbody; b++) {
    cJSON *e = cJSON_CreateObject();
    double I[6] = {m->body_inertia[9 * b], m->body_inertia[9 * b + 4], m->body_inertia[9 * b + 8],
                   m->body_inertia[9 * b + 1], m->body_inertia[9 * b + 2], m->body_inertia[9 * b + 5]};
    cJSON_AddStringToObject(e, "name", m->body_name[b]);
    cJSON_AddNumberToObject(e, "mass_kg", m->body_mass[b]);
    cJSON_AddItemToObject(e, "mass_center_m", json_array(m->body_com + 3 * b, 3));
    cJSON_AddItemToObject(e, "inertia_kg_m2", json_array(I, 6));
    cJSON_AddItemToObject(e, "default_origin_m", json_array(kin->body_p + 3 * b, 3));
    cJSON_AddItemToArray(bodies, e);
  }
  cJSON *joints = cJSON_AddArrayToObject(o, "joints");
  for (int j = 0; j < m->njoint; j++) {
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", m->joint_name[j]);
    cJSON_AddStringToObject(e, "type", m->joint_type[j]);
    cJSON_AddStringToObject(e, "parent", m->body_name[m->joint_parent[j]]);
    cJSON_AddStringToObject(e, "child", m->body_name[m->joint_child[j]]);
    joint_coords(m, j, buf, sizeof buf);
    cJSON_AddStringToObject(e, "coordinates", buf);
    cJSON_AddItemToArray(joints, e);
  }
  cJSON *coords = cJSON_AddArrayToObject(o, "coordinates");
  for (int c = 0; c < m->ncoord; c++) {
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", m->coord_name[c]);
    cJSON_AddStringToObject(e, "joint", m->joint_name[m->coord_joint[c]]);
    cJSON_AddStringToObject(e, "motion", motion_name(m->coord_motion[c]));
    cJSON_AddStringToObject(e, "unit", m->coord_motion[c] == CADIN_OSIM_TRANSLATIONAL ? "m" : "rad");
    cJSON_AddNumberToObject(e, "default", m->coord_default[c]);
    cJSON_AddItemToObject(e, "range", json_array(m->coord_range + 2 * c, 2));
    cJSON_AddBoolToObject(e, "locked", m->coord_locked[c]);
    cJSON_AddBoolToObject(e, "clamped", m->coord_clamped[c]);
    if (m->coord_coupler[c] >= 0)
      cJSON_AddStringToObject(e, "coupled_to", m->coord_name[m->coupler_indep[m->coord_coupler[c]]]);
    cJSON_AddItemToArray(coords, e);
  }
  cJSON *muscles = cJSON_AddArrayToObject(o, "muscles");
  for (int i = 0; i < m->nmuscle; i++) {
    int ncond, nmov;
    point_kinds(m, i, &ncond, &nmov);
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", m->muscle_name[i]);
    cJSON_AddStringToObject(e, "type", muscle_type_name(m->muscle_type[i]));
    cJSON_AddNumberToObject(e, "max_isometric_force_N", m->muscle_max_isometric_force[i]);
    cJSON_AddNumberToObject(e, "optimal_fiber_length_m", m->muscle_optimal_fiber_length[i]);
    cJSON_AddNumberToObject(e, "tendon_slack_length_m", m->muscle_tendon_slack_length[i]);
    cJSON_AddNumberToObject(e, "pennation_angle_at_optimal_rad", m->muscle_pennation[i]);
    cJSON_AddNumberToObject(e, "path_points", m->muscle_point_start[i + 1] - m->muscle_point_start[i]);
    cJSON_AddNumberToObject(e, "conditional_points", ncond);
    cJSON_AddNumberToObject(e, "moving_points", nmov);
    cJSON_AddNumberToObject(e, "default_length_m", kin->muscle_length[i]);
    cJSON_AddItemToArray(muscles, e);
  }
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  if (!text) {
    fprintf(stderr, "hexi model-info: out of memory writing JSON\n");
    return 1;
  }
  printf("%s\n", text);
  free(text);
  return 0;
}

static void print_text(const char *path, const solver_model *m, const solver_kin *kin, int nskipped,
                       const solver_subject *subject, const solver_scale_report *scaling, const char *sex) {
  char buf[1024];
  printf("file         %s\n", path);
  printf("model        %s\n", m->name);
  printf("total mass   %.6g kg\n", solver_model_total_mass(m));
  if (scaling) {
    print_scaling(subject, scaling, sex);
    printf("  lengths    parent body origin to body origin at the default pose, scaled:\n");
    for (int b = 1; b < m->nbody; b++)
      if (m->joint_parent[m->body_joint[b]] != SOLVER_GROUND)
        printf("             %-12s -> %-12s %.4f m\n", m->body_name[m->joint_parent[m->body_joint[b]]], m->body_name[b],
               parent_distance(m, kin, b));
  }
  printf("gravity      %.6g %.6g %.6g m/s^2\n", m->gravity[0], m->gravity[1], m->gravity[2]);
  printf("counts       %d bodies (ground not counted), %d joints, %d coordinates, %d couplers, %d muscles, %d path "
         "points; %d elements skipped (no effect on mechanics)\n",
         m->nbody - 1, m->njoint, m->ncoord, m->ncoupler, m->nmuscle, m->npoint, nskipped);
  printf("\nbodies (%d): mass kg, centre of mass m, inertia Ixx Iyy Izz Ixy Ixz Iyz kg m^2, origin at default pose m\n",
         m->nbody - 1);
  for (int b = 1; b < m->nbody; b++) {
    const double *I = m->body_inertia + 9 * b, *c = m->body_com + 3 * b, *p = kin->body_p + 3 * b;
    printf("  %-12s %8.4f kg  com %.4g %.4g %.4g m  I %.4g %.4g %.4g %.4g %.4g %.4g kg m^2  origin %.4f %.4f %.4f m\n",
           m->body_name[b], m->body_mass[b], c[0], c[1], c[2], I[0], I[4], I[8], I[1], I[2], I[5], p[0], p[1], p[2]);
  }
  printf("\njoints (%d): type, parent -> child, coordinates\n", m->njoint);
  for (int j = 0; j < m->njoint; j++) {
    joint_coords(m, j, buf, sizeof buf);
    printf("  %-14s %-12s %s -> %s  [%s]\n", m->joint_name[j], m->joint_type[j], m->body_name[m->joint_parent[j]],
           m->body_name[m->joint_child[j]], buf);
  }
  printf("\ncoordinates (%d): motion, default, range (deg for rotational, m for translational)\n", m->ncoord);
  for (int c = 0; c < m->ncoord; c++) {
    int rot = m->coord_motion[c] != CADIN_OSIM_TRANSLATIONAL;
    double s = rot ? DEG_PER_RAD : 1.0;
    const char *u = rot ? "deg" : "m";
    printf("  %-18s %-13s default %8.4g %s  range %8.4g .. %8.4g %s%s%s", m->coord_name[c],
           motion_name(m->coord_motion[c]), m->coord_default[c] * s, u, m->coord_range[2 * c] * s,
           m->coord_range[2 * c + 1] * s, u, m->coord_locked[c] ? "  locked" : "",
           m->coord_clamped[c] ? "  clamped" : "");
    if (m->coord_coupler[c] >= 0) printf("  coupled to %s", m->coord_name[m->coupler_indep[m->coord_coupler[c]]]);
    printf("\n");
  }
  printf("\nmuscles (%d): max isometric force N, optimal fibre length cm, tendon slack length cm, pennation deg, path "
         "points (conditional, moving), length at default pose cm\n", m->nmuscle);
  for (int i = 0; i < m->nmuscle; i++) {
    int ncond, nmov;
    point_kinds(m, i, &ncond, &nmov);
    printf("  %-14s %7.1f N  %6.2f cm  %6.2f cm  %5.1f deg  %d points (%d, %d)  %6.2f cm\n", m->muscle_name[i],
           m->muscle_max_isometric_force[i], m->muscle_optimal_fiber_length[i] * CM_PER_M,
           m->muscle_tendon_slack_length[i] * CM_PER_M, m->muscle_pennation[i] * DEG_PER_RAD,
           m->muscle_point_start[i + 1] - m->muscle_point_start[i], ncond, nmov, kin->muscle_length[i] * CM_PER_M);
  }
}

int cmd_model_info(int argc, char **argv) {
  int json = 0, seen_height = 0, seen_mass = 0, seen_fat = 0, seen_sex = 0, seen_ref_height = 0, seen_ref_fat = 0;
  solver_subject subject = {0, 0, NAN, SOLVER_MALE};
  solver_scale_reference ref = solver_scale_reference_default();
  const char *sex = "male";
  const cli_opt opts[] = {
      {"json", CLI_FLAG, &json, 0, NULL, NULL, "off", "print one JSON object instead of text"},
      {"height", CLI_DOUBLE, &subject.height_m, 0, "M", "m", "no scaling",
       "scale the model to a subject of this stature (needs --mass)", &seen_height},
      {"mass", CLI_DOUBLE, &subject.mass_kg, 0, "KG", "kg", "no scaling", "the subject's body mass (needs --height)",
       &seen_mass},
      {"fat", CLI_DOUBLE, &subject.fat_fraction, 0, "FRACTION", NULL, "from BMI (Frankenfield et al. 2001)",
       "the subject's body fat fraction, in [0, 0.7)", &seen_fat},
      {"sex", CLI_STRING, &sex, 0, "male|female", NULL, "male", "chooses the Frankenfield equation for the fat",
       &seen_sex},
      {"ref-height", CLI_DOUBLE, &ref.height_m, 0, "M", "m", "1.8 (gait2392)", "stature the unscaled model stands for",
       &seen_ref_height},
      {"ref-fat", CLI_DOUBLE, &ref.fat_fraction, 0, "FRACTION", NULL, "from the reference BMI, male",
       "body fat fraction the unscaled model stands for", &seen_ref_fat},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("model-info", "[MODEL.osim] [options]",
                     "Describe an OpenSim 4 model as hexi reads it: bodies with mass properties, joints, coordinates "
                     "with ranges, muscles with their parameters and path, counts and total mass; lengths at the "
                     "default pose. Without MODEL, the bundled gait2392 model. With --height and --mass, the model "
                     "scaled to that subject by the length-mass-fat law first. See docs/model.md, docs/scaling.md.",
                     opts, argc, argv, pos, 0, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  int scale = seen_height || seen_mass;
  if (seen_height != seen_mass || (!scale && (seen_fat || seen_sex || seen_ref_height || seen_ref_fat))) {
    fprintf(stderr, "hexi model-info: scaling needs both --height and --mass (--fat, --sex, --ref-height and "
                    "--ref-fat only go with them)\n");
    return HEXI_EINPUT;
  }
  if (!strcmp(sex, "female")) {
    subject.sex = SOLVER_FEMALE;
  } else if (strcmp(sex, "male")) {
    fprintf(stderr, "hexi model-info: --sex must be male or female, not '%s'\n", sex);
    return HEXI_EINPUT;
  }
  char default_path[4096];
  if (npos == 0) {
    const char *data_dir = getenv("HEXI_DATA") ? getenv("HEXI_DATA") : HEXI_DATA_DIR;
    snprintf(default_path, sizeof default_path, "%s/%s", data_dir, DEFAULT_MODEL);
    pos[0] = default_path;
  }
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *spec = NULL;
  solver_model *model = NULL;
  solver_kin *kin = NULL;
  double *q = NULL;
  solver_scale_report scaling;
  if (cadin_osim_read(pos[0], &spec, &err) || (scale && solver_scale_subject(spec, &subject, &ref, &scaling, &err)) ||
      solver_model_compile(spec, &model, &err))
    goto done;
  kin = solver_kin_create(model);
  q = calloc((size_t)model->ncoord + 1, sizeof *q);
  if (!kin || !q) {
    hexi_fail(&err, HEXI_ECOMPUTE, "out of memory");
    goto done;
  }
  solver_model_default_q(model, q);
  if (solver_kinematics(model, q, kin, &err)) goto done;
  const solver_scale_report *scaled = scale ? &scaling : NULL;
  rc = json ? print_json(pos[0], model, kin, spec->nskipped, &subject, scaled, sex)
            : (print_text(pos[0], model, kin, spec->nskipped, &subject, scaled, sex), 0);
done:
  if (err.status) rc = cli_report("model-info", &err);
  free(q);
  solver_kin_destroy(kin);
  solver_model_destroy(model);
  cadin_osim_free(spec);
  return rc;
}
