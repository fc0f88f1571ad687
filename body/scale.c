/* scale.c — subject scaling of an OpenSim specification by the length–mass–fat law
 * (Rasmussen J, de Zee M, Damsgaard M, Christensen ST, Marek C, Siebertz K. A general
 * method for scaling musculo-skeletal models. International Symposium on Computer
 * Simulation in Biomechanics, Cleveland, 2005; AnyBody's ScalingLengthMassFat), with the
 * body fat fraction from BMI by Frankenfield DC, Rowe WA, Cooney RN, Smith JS, Becker D.
 * Limits of body mass index to detect obesity and predict body composition. Nutrition
 * 2001; 17(1): 26-30. Equations and their sources: body/body.h and docs/scaling.md.
 *
 * Why the specification and not the compiled model: scaling is done once per subject,
 * before compiling, as OpenSim's scale tool writes a new model. The compiled body_model
 * stays immutable (compile once, then step), and the specification still says what every
 * function drives (a coordinate by name, a joint's translation or rotation axis), which
 * decides whether its argument and its value are lengths.
 */
#include "body/body_internal.h"

#include <math.h>
#include <string.h>

/* Frankenfield et al. 2001, body fat fraction = A + B BMI + C BMI^2 (BMI in kg/m^2).
 * The men's coefficients are those AnyBody's AMMR uses with this citation
 * (DefaultAnthropometrics.any: "Estimation from Frankenfield et al. (2001) valid for men").
 * The women's were taken from a secondary source (third-party code citing the same
 * paper), not checked against the paper itself: give the fat fraction when it matters. */
#define FRANKENFIELD_MEN_A (-0.09)
#define FRANKENFIELD_MEN_B 0.0149
#define FRANKENFIELD_MEN_C (-0.00009)
#define FRANKENFIELD_WOMEN_A (-0.08)
#define FRANKENFIELD_WOMEN_B 0.0203
#define FRANKENFIELD_WOMEN_C (-0.000156)

body_scale_reference body_scale_reference_default(void) {
  body_scale_reference ref = {BODY_SCALE_REF_HEIGHT_M, NAN, BODY_MALE};
  return ref;
}

double body_fat_from_bmi(double bmi, body_sex sex) {
  if (sex == BODY_FEMALE) return FRANKENFIELD_WOMEN_A + FRANKENFIELD_WOMEN_B * bmi + FRANKENFIELD_WOMEN_C * bmi * bmi;
  return FRANKENFIELD_MEN_A + FRANKENFIELD_MEN_B * bmi + FRANKENFIELD_MEN_C * bmi * bmi;
}

static int positive(double x) { return isfinite(x) && x > 0; }
static int fat_ok(double f) { return f >= 0 && f < BODY_SCALE_FAT_MAX; }

/* The fat fraction of a subject (who names it in messages): given, or from BMI. */
static hexi_status fat_of(const char *who, double given, double bmi, body_sex sex, double *fat, int *from_bmi,
                          hexi_error *err) {
  if (sex != BODY_MALE && sex != BODY_FEMALE)
    return hexi_fail(err, HEXI_EINPUT, "%s: sex %d is neither male nor female", who, (int)sex);
  *from_bmi = isnan(given);
  *fat = *from_bmi ? body_fat_from_bmi(bmi, sex) : given;
  if (fat_ok(*fat)) return HEXI_OK;
  if (*from_bmi)
    return hexi_fail(err, HEXI_EINPUT,
                     "%s: BMI %.4g kg/m^2 gives a body fat fraction of %.4g by Frankenfield et al. 2001, outside "
                     "[0, %.2g); the regression does not hold there: give the fat fraction",
                     who, bmi, *fat, BODY_SCALE_FAT_MAX);
  return hexi_fail(err, HEXI_EINPUT, "%s: body fat fraction %g is outside [0, %.2g); give it as a fraction (0.2 for 20%%)",
                   who, given, BODY_SCALE_FAT_MAX);
}

hexi_status body_scale_factors(const body_subject *subject, const body_scale_reference *ref,
                                 double ref_mass_kg, body_scale_report *report, hexi_error *err) {
  body_scale_reference def = body_scale_reference_default();
  if (!ref) ref = &def;
  if (!positive(subject->height_m))
    return hexi_fail(err, HEXI_EINPUT, "subject height %g m is not a positive number; give the stature in metres",
                     subject->height_m);
  if (!positive(subject->mass_kg))
    return hexi_fail(err, HEXI_EINPUT, "subject mass %g kg is not a positive number", subject->mass_kg);
  /* statures and masses of people (and their units): 1800 "m" is 1800 mm, 75000 "kg" is 75000 g */
  if (subject->height_m < BODY_SUBJECT_HEIGHT_MIN_M || subject->height_m > BODY_SUBJECT_HEIGHT_MAX_M)
    return hexi_fail(err, HEXI_EINPUT, "subject height %g m is not a person's stature (%.1f .. %.1f m)%s", subject->height_m,
                     BODY_SUBJECT_HEIGHT_MIN_M, BODY_SUBJECT_HEIGHT_MAX_M,
                     subject->height_m > 500 ? "; it looks like millimetres: give the stature in metres (1.8, not 1800)"
                     : subject->height_m > BODY_SUBJECT_HEIGHT_MAX_M ? "; it looks like centimetres: give metres (1.8, not 180)"
                                                                     : "; give the stature in metres");
  if (subject->mass_kg < BODY_SUBJECT_MASS_MIN_KG || subject->mass_kg > BODY_SUBJECT_MASS_MAX_KG)
    return hexi_fail(err, HEXI_EINPUT, "subject mass %g kg is not a person's body mass (%g .. %g kg)%s", subject->mass_kg,
                     BODY_SUBJECT_MASS_MIN_KG, BODY_SUBJECT_MASS_MAX_KG,
                     subject->mass_kg > 1000 ? "; it looks like grams: give kilograms" : "; give the body mass in kg");
  if (!positive(ref->height_m))
    return hexi_fail(err, HEXI_EINPUT, "reference height %g m is not a positive number", ref->height_m);
  if (!positive(ref_mass_kg))
    return hexi_fail(err, HEXI_EINPUT, "the model's total mass %g kg is not positive: it cannot be scaled by mass",
                     ref_mass_kg);
  body_scale_report r;
  memset(&r, 0, sizeof r);
  r.bmi = subject->mass_kg / (subject->height_m * subject->height_m);
  r.ref_height_m = ref->height_m;
  r.ref_mass_kg = ref_mass_kg;
  r.ref_bmi = ref_mass_kg / (ref->height_m * ref->height_m);
  hexi_status st = fat_of("subject", subject->fat_fraction, r.bmi, subject->sex, &r.fat_fraction, &r.fat_from_bmi, err);
  if (st) return st;
  st = fat_of("reference", ref->fat_fraction, r.ref_bmi, ref->sex, &r.ref_fat_fraction, &r.ref_fat_from_bmi, err);
  if (st) return st;
  r.length_factor = subject->height_m / ref->height_m;
  r.mass_factor = subject->mass_kg / ref_mass_kg;
  r.inertia_factor = r.mass_factor * r.length_factor * r.length_factor;
  r.strength_factor = r.mass_factor * (1 - r.fat_fraction) / ((1 - r.ref_fat_fraction) * r.length_factor);
  *report = r;
  return HEXI_OK;
}

/* f becomes x -> value_factor f(x / arg_factor): its argument and its value stretched. */
static void scale_function(cadin_osim_function *f, double arg_factor, double value_factor) {
  switch (f->type) {
  case CADIN_OSIM_CONSTANT:
    f->value *= value_factor;
    break;
  case CADIN_OSIM_LINEAR:
    f->slope *= value_factor / arg_factor;
    f->intercept *= value_factor;
    break;
  case CADIN_OSIM_SIMMSPLINE:
    /* the knots stretch; the compiled model fits the spline of the stretched knots, which is
     * the stretched spline (the FMM fit is linear in y and scales with x) */
    for (int k = 0; k < f->npoint; k++) {
      f->x[k] *= arg_factor;
      f->y[k] *= value_factor;
    }
    break;
  case CADIN_OSIM_MULTIPLIER:
    if (f->inner) scale_function(f->inner, arg_factor, value_factor);
    break;
  }
}

/* k_L when the coordinate named is translational (its values are lengths), else 1. */
static double coordinate_factor(const cadin_osim_model *spec, const char *name, double length_factor) {
  for (int i = 0; i < spec->ncoordinate; i++)
    if (!strcmp(spec->coordinate[i].name, name))
      return spec->coordinate[i].motion == CADIN_OSIM_TRANSLATIONAL ? length_factor : 1.0;
  return 1.0; /* no such coordinate: body_model_compile reports it */
}

static void scale_v3(double v[3], double k) {
  for (int i = 0; i < 3; i++) v[i] *= k;
}

static void scale_joints(cadin_osim_model *spec, double kl) {
  for (int j = 0; j < spec->njoint; j++) {
    cadin_osim_joint *jt = &spec->joint[j];
    scale_v3(jt->parent.translation, kl);
    scale_v3(jt->child.translation, kl);
    for (int a = 0; a < 6; a++) {
      double arg = jt->axis[a].coordinate[0] ? coordinate_factor(spec, jt->axis[a].coordinate, kl) : 1.0;
      scale_function(&jt->axis[a].function, arg, a < 3 ? 1.0 : kl); /* axes 3..5 translate: metres */
    }
  }
  for (int c = 0; c < spec->ncoupler; c++) {
    cadin_osim_coupler *k = &spec->coupler[c];
    scale_function(&k->function, coordinate_factor(spec, k->independent, kl), coordinate_factor(spec, k->dependent, kl));
  }
  /* Coordinates last: coordinate_factor above reads their motion, not their values. */
  for (int i = 0; i < spec->ncoordinate; i++) {
    cadin_osim_coordinate *k = &spec->coordinate[i];
    if (k->motion != CADIN_OSIM_TRANSLATIONAL) continue;
    k->default_value *= kl;
    k->range[0] *= kl;
    k->range[1] *= kl;
  }
}

static void scale_muscles(cadin_osim_model *spec, double kl, double ks) {
  for (int i = 0; i < spec->nmuscle; i++) {
    cadin_osim_muscle *mu = &spec->muscle[i];
    mu->max_isometric_force *= ks;
    mu->optimal_fiber_length *= kl;
    mu->tendon_slack_length *= kl;
    for (int p = 0; p < mu->npoint; p++) {
      cadin_osim_path_point *pt = &mu->point[p];
      scale_v3(pt->location, kl);
      if (pt->type == CADIN_OSIM_CONDITIONAL) {
        double k = coordinate_factor(spec, pt->coordinate[0], kl);
        pt->range[0] *= k;
        pt->range[1] *= k;
      } else if (pt->type == CADIN_OSIM_MOVING) {
        for (int a = 0; a < 3; a++) scale_function(&pt->function[a], coordinate_factor(spec, pt->coordinate[a], kl), kl);
      }
    }
  }
}

hexi_status body_scale_subject(cadin_osim_model *spec, const body_subject *subject,
                                 const body_scale_reference *ref, body_scale_report *report, hexi_error *err) {
  body_scale_report r;
  hexi_error why;
  hexi_error_clear(&why);
  hexi_status st = body_scale_factors(subject, ref, cadin_osim_total_mass(spec), &r, &why);
  if (st) return hexi_fail(err, st, "%s: cannot scale the model: %s", spec->source, why.msg);
  for (int b = 0; b < spec->nbody; b++) {
    cadin_osim_body *body = &spec->body[b];
    body->mass *= r.mass_factor;
    scale_v3(body->mass_center, r.length_factor);
    for (int k = 0; k < 6; k++) body->inertia[k] *= r.inertia_factor;
  }
  scale_joints(spec, r.length_factor);
  scale_muscles(spec, r.length_factor, r.strength_factor);
  r.scaled_mass_kg = cadin_osim_total_mass(spec);
  if (report) *report = r;
  return HEXI_OK;
}
