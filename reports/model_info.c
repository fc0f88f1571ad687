/* hexi model-info's text and JSON: what hexi reads from an OpenSim model (docs/model.md),
 * and what scaling did (docs/scaling.md). */
#include "reports/reports.h"
#include "reports/json_private.h"
#include "body/body.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#define DEG_PER_RAD (1.0 / HEXI_DEG)
#define CM_PER_M 100.0

static const char *motion_name(int motion) {
  return motion == BODY_TRANSLATIONAL ? "translational" : motion == BODY_COUPLED ? "coupled" : "rotational";
}

static const char *muscle_type_name(int type) {
  return type == CADIN_OSIM_MILLARD2012 ? "Millard2012EquilibriumMuscle" : "Thelen2003Muscle";
}

/* Counts of conditional and moving points of muscle i. */
static void point_kinds(const body_model *m, int i, int *nconditional, int *nmoving) {
  *nconditional = *nmoving = 0;
  for (int p = m->muscle_point_start[i]; p < m->muscle_point_start[i + 1]; p++) {
    *nconditional += m->point_type[p] == BODY_POINT_CONDITIONAL;
    *nmoving += m->point_type[p] == BODY_POINT_MOVING;
  }
}

/* Names of the coordinates driving joint j, comma-separated, into buf. */
static void joint_coords(const body_model *m, int j, char *buf, size_t size) {
  buf[0] = 0;
  for (int c = 0; c < m->ncoord; c++)
    if (m->coord_joint[c] == j) {
      size_t len = strlen(buf);
      snprintf(buf + len, size - len, "%s%s", len ? "," : "", m->coord_name[c]);
    }
}

static cJSON *json_scaling(const body_subject *s, const body_scale_report *r, const char *sex) {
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
static double parent_distance(const body_model *m, const body_kin *kin, int b) {
  double d[3];
  hexi_v3_sub(d, kin->body_p + 3 * b, kin->body_p + 3 * m->joint_parent[m->body_joint[b]]);
  return hexi_v3_norm(d);
}

/* Scaling as text: the subject, the reference and the factors. */
static void print_scaling(FILE *fp, const body_subject *s, const body_scale_report *r, const char *sex) {
  fprintf(fp, "scaling      length-mass-fat law (docs/scaling.md)\n");
  fprintf(fp, "  subject    height %.4g m, mass %.6g kg, %s, BMI %.4g kg/m^2, fat %.4g %%%s\n", s->height_m, s->mass_kg, sex,
         r->bmi, 100 * r->fat_fraction,
         r->fat_from_bmi ? " (from BMI, Frankenfield et al. 2001)" : " (given)");
  fprintf(fp, "  reference  height %.4g m, mass %.6g kg, BMI %.4g kg/m^2, fat %.4g %%%s\n", r->ref_height_m, r->ref_mass_kg,
         r->ref_bmi, 100 * r->ref_fat_fraction, r->ref_fat_from_bmi ? " (from BMI, male)" : " (given)");
  fprintf(fp, "  factors    length %.6g, mass %.6g, inertia %.6g, strength factor %.6g\n", r->length_factor, r->mass_factor,
         r->inertia_factor, r->strength_factor);
}

static int print_json(FILE *fp, const char *path, const body_model *m, const body_kin *kin, int nskipped,
                      const body_subject *subject, const body_scale_report *scaling, const char *sex) {
  cJSON *o = cJSON_CreateObject();
  char buf[1024];
  cJSON_AddStringToObject(o, "file", path);
  cJSON_AddStringToObject(o, "name", m->name);
  cJSON_AddNumberToObject(o, "total_mass_kg", body_model_total_mass(m));
  if (scaling) {
    cJSON *e = json_scaling(subject, scaling, sex), *lengths = cJSON_AddArrayToObject(e, "lengths");
    for (int b = 1; b < m->nbody; b++)
      if (m->joint_parent[m->body_joint[b]] != BODY_GROUND) {
        cJSON *l = cJSON_CreateObject();
        cJSON_AddStringToObject(l, "from", m->body_name[m->joint_parent[m->body_joint[b]]]);
        cJSON_AddStringToObject(l, "to", m->body_name[b]);
        cJSON_AddNumberToObject(l, "length_m", parent_distance(m, kin, b));
        cJSON_AddItemToArray(lengths, l);
      }
    cJSON_AddItemToObject(o, "scaling", e);
  }
  cJSON_AddItemToObject(o, "gravity_m_s2", cJSON_CreateDoubleArray(m->gravity, 3));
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
    cJSON_AddItemToObject(e, "mass_center_m", cJSON_CreateDoubleArray(m->body_com + 3 * b, 3));
    cJSON_AddItemToObject(e, "inertia_kg_m2", cJSON_CreateDoubleArray(I, 6));
    cJSON_AddItemToObject(e, "default_origin_m", cJSON_CreateDoubleArray(kin->body_p + 3 * b, 3));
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
    cJSON_AddStringToObject(e, "unit", m->coord_motion[c] == BODY_TRANSLATIONAL ? "m" : "rad");
    cJSON_AddNumberToObject(e, "default", m->coord_default[c]);
    cJSON_AddItemToObject(e, "range", cJSON_CreateDoubleArray(m->coord_range + 2 * c, 2));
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
  return report_put_json(fp, o);
}

static void print_text(FILE *fp, const char *path, const body_model *m, const body_kin *kin, int nskipped,
                       const body_subject *subject, const body_scale_report *scaling, const char *sex) {
  char buf[1024];
  fprintf(fp, "file         %s\n", path);
  fprintf(fp, "model        %s\n", m->name);
  fprintf(fp, "total mass   %.6g kg\n", body_model_total_mass(m));
  if (scaling) {
    print_scaling(fp, subject, scaling, sex);
    fprintf(fp, "  lengths    parent body origin to body origin at the default pose, scaled:\n");
    for (int b = 1; b < m->nbody; b++)
      if (m->joint_parent[m->body_joint[b]] != BODY_GROUND)
        fprintf(fp, "             %-12s -> %-12s %.4f m\n", m->body_name[m->joint_parent[m->body_joint[b]]], m->body_name[b],
               parent_distance(m, kin, b));
  }
  fprintf(fp, "gravity      %.6g %.6g %.6g m/s^2\n", m->gravity[0], m->gravity[1], m->gravity[2]);
  fprintf(fp, "counts       %d bodies (ground not counted), %d joints, %d coordinates, %d couplers, %d muscles, %d path "
         "points; %d elements skipped (no effect on mechanics)\n",
         m->nbody - 1, m->njoint, m->ncoord, m->ncoupler, m->nmuscle, m->npoint, nskipped);
  fprintf(fp, "\nbodies (%d): mass kg, centre of mass m, inertia Ixx Iyy Izz Ixy Ixz Iyz kg m^2, origin at default pose m\n",
         m->nbody - 1);
  for (int b = 1; b < m->nbody; b++) {
    const double *I = m->body_inertia + 9 * b, *c = m->body_com + 3 * b, *p = kin->body_p + 3 * b;
    fprintf(fp, "  %-12s %8.4f kg  com %.4g %.4g %.4g m  I %.4g %.4g %.4g %.4g %.4g %.4g kg m^2  origin %.4f %.4f %.4f m\n",
           m->body_name[b], m->body_mass[b], c[0], c[1], c[2], I[0], I[4], I[8], I[1], I[2], I[5], p[0], p[1], p[2]);
  }
  fprintf(fp, "\njoints (%d): type, parent -> child, coordinates\n", m->njoint);
  for (int j = 0; j < m->njoint; j++) {
    joint_coords(m, j, buf, sizeof buf);
    fprintf(fp, "  %-14s %-12s %s -> %s  [%s]\n", m->joint_name[j], m->joint_type[j], m->body_name[m->joint_parent[j]],
           m->body_name[m->joint_child[j]], buf);
  }
  fprintf(fp, "\ncoordinates (%d): motion, default, range (deg for rotational, m for translational)\n", m->ncoord);
  for (int c = 0; c < m->ncoord; c++) {
    int rot = m->coord_motion[c] != BODY_TRANSLATIONAL;
    double s = rot ? DEG_PER_RAD : 1.0;
    const char *u = rot ? "deg" : "m";
    fprintf(fp, "  %-18s %-13s default %8.4g %s  range %8.4g .. %8.4g %s%s%s", m->coord_name[c],
           motion_name(m->coord_motion[c]), m->coord_default[c] * s, u, m->coord_range[2 * c] * s,
           m->coord_range[2 * c + 1] * s, u, m->coord_locked[c] ? "  locked" : "",
           m->coord_clamped[c] ? "  clamped" : "");
    if (m->coord_coupler[c] >= 0) fprintf(fp, "  coupled to %s", m->coord_name[m->coupler_indep[m->coord_coupler[c]]]);
    fprintf(fp, "\n");
  }
  fprintf(fp, "\nmuscles (%d): max isometric force N, optimal fibre length cm, tendon slack length cm, pennation deg, path "
         "points (conditional, moving), length at default pose cm\n", m->nmuscle);
  for (int i = 0; i < m->nmuscle; i++) {
    int ncond, nmov;
    point_kinds(m, i, &ncond, &nmov);
    fprintf(fp, "  %-14s %7.1f N  %6.2f cm  %6.2f cm  %5.1f deg  %d points (%d, %d)  %6.2f cm\n", m->muscle_name[i],
           m->muscle_max_isometric_force[i], m->muscle_optimal_fiber_length[i] * CM_PER_M,
           m->muscle_tendon_slack_length[i] * CM_PER_M, m->muscle_pennation[i] * DEG_PER_RAD,
           m->muscle_point_start[i + 1] - m->muscle_point_start[i], ncond, nmov, kin->muscle_length[i] * CM_PER_M);
  }
}

hexi_status report_model_info(FILE *fp, const char *path, const body_model *m, const body_kin *kin, int nskipped,
                              const body_subject *subject, const body_scale_report *scaling, int json, hexi_error *err) {
  const char *sex = subject && subject->sex == BODY_FEMALE ? "female" : "male";
  if (!json) {
    print_text(fp, path, m, kin, nskipped, subject, scaling, sex);
    return HEXI_OK;
  }
  if (print_json(fp, path, m, kin, nskipped, subject, scaling, sex))
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory writing the JSON of %s", path);
  return HEXI_OK;
}
