/* Exoskeleton specification: what the three readers (exo_urdf.c, exo_any.c,
 * exo_yaml.c) share — allocation, validation, the tension CSV, rotations. */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/text_private.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Inertia entries that differ from their transpose by more than this fraction
 * of the largest entry make the tensor non-symmetric. */
#define INERTIA_SYM_RTOL 1e-9
/* How far (relative to the largest) a principal moment may exceed the sum of the other two
 * before the inertia is refused: room for exported numbers rounded to a few digits. */
#define INERTIA_TRIANGLE_RTOL 1e-3

void cadin_pose_identity(cadin_pose *pose) {
  memset(pose->p, 0, sizeof pose->p);
  hexi_m3_identity(pose->R);
}

void cadin_pose_compose(const cadin_pose *a, const cadin_pose *b, cadin_pose *c) {
  double p[3];
  for (int i = 0; i < 3; i++) p[i] = a->p[i] + a->R[3 * i] * b->p[0] + a->R[3 * i + 1] * b->p[1] + a->R[3 * i + 2] * b->p[2];
  hexi_m3_mul(c->R, a->R, b->R);
  memcpy(c->p, p, sizeof p);
}

void cadin_inertia_rotate(const double R[9], const double I[9], double out[9]) {
  double T[9];
  hexi_m3_mul(T, R, I);
  hexi_m3_mul_t(out, T, R);
}

/* Eigenvalues of a symmetric 3x3 matrix, ascending, by the closed form of Smith
 * (1961). Written by hand: three numbers, and LAPACK is not a cad_in dependency. */
void cadin_sym3_eigenvalues(const double A[9], double ev[3]) {
  double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
  double q = (A[0] + A[4] + A[8]) / 3.0;
  if (p1 == 0.0) {
    ev[0] = A[0]; ev[1] = A[4]; ev[2] = A[8];
  } else {
    double p2 = (A[0] - q) * (A[0] - q) + (A[4] - q) * (A[4] - q) + (A[8] - q) * (A[8] - q) + 2.0 * p1;
    double p = sqrt(p2 / 6.0), B[9];
    for (int i = 0; i < 9; i++) B[i] = (A[i] - (i % 4 == 0 ? q : 0.0)) / p;
    double r = hexi_m3_det(B) / 2.0, phi = r <= -1 ? HEXI_PI / 3 : r >= 1 ? 0.0 : acos(r) / 3.0;
    ev[2] = q + 2 * p * cos(phi);
    ev[0] = q + 2 * p * cos(phi + 2 * HEXI_PI / 3);
    ev[1] = 3 * q - ev[0] - ev[2];
  }
  for (int i = 0; i < 2; i++)
    for (int j = i + 1; j < 3; j++)
      if (ev[j] < ev[i]) {
        double t = ev[i];
        ev[i] = ev[j];
        ev[j] = t;
      }
}

double cadin_rotation_error(const double R[9]) {
  double RRt[9], worst = 0;
  hexi_m3_mul_t(RRt, R, R);
  for (int k = 0; k < 9; k++) worst = fmax(worst, fabs(RRt[k] - (k % 4 == 0)));
  double det = hexi_m3_det(R);
  return det > 0 ? worst : fmax(worst, 1.0 - det);
}

int cadin_exo_segment_find(const cadin_exo *exo, const char *name) {
  for (int i = 0; i < exo->nsegment; i++)
    if (!strcmp(exo->segment[i].name, name)) return i;
  return -1;
}

void cadin_exo_free(cadin_exo *exo) {
  if (!exo) return;
  for (int i = 0; i < exo->nsegment; i++) free(exo->segment[i].mesh);
  for (int i = 0; i < exo->ncable; i++) {
    free(exo->cable[i].point_segment);
    free(exo->cable[i].point_segment_id);
    free(exo->cable[i].point);
    free(exo->cable[i].time);
    free(exo->cable[i].force);
  }
  free(exo->segment);
  free(exo->joint);
  free(exo->frame);
  free(exo->cable);
  free(exo);
}

hexi_status cadin_exo_grow(void **array, int *cap, int need, size_t elem, hexi_error *err) {
  if (need <= *cap) return HEXI_OK;
  int nc = *cap ? 2 * *cap : 8;
  while (nc < need) nc *= 2;
  void *a = realloc(*array, (size_t)nc * elem);
  if (!a) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  memset((char *)a + (size_t)*cap * elem, 0, (size_t)(nc - *cap) * elem);
  *array = a;
  *cap = nc;
  return HEXI_OK;
}

/* Message prefix "<file>:<line>" or "<file>" when the line is unknown. */
static const char *where(const cadin_exo *exo, int line, char *buf, size_t size) {
  if (line > 0) snprintf(buf, size, "%s:%d", exo->source, line);
  else snprintf(buf, size, "%s", exo->source);
  return buf;
}

static hexi_status check_segment(const cadin_exo *exo, const cadin_exo_segment *s, hexi_error *err) {
  char w[4200];
  const char *kind = !strcmp(exo->format, "URDF") ? "link" : "segment";
  if (!(s->mass > 0) || !isfinite(s->mass))
    return hexi_fail(err, HEXI_EINPUT, "%s: %s '%s' has mass %g kg; a rigid part needs a positive mass (check the CAD material)",
                     where(exo, s->line, w, sizeof w), kind, s->name, s->mass);
  const double *I = s->inertia;
  double scale = 0;
  for (int i = 0; i < 9; i++) {
    if (!isfinite(I[i]))
      return hexi_fail(err, HEXI_EINPUT, "%s: %s '%s' has a non-finite inertia entry", where(exo, s->line, w, sizeof w),
                       kind, s->name);
    scale = fmax(scale, fabs(I[i]));
  }
  if (fabs(I[1] - I[3]) > INERTIA_SYM_RTOL * scale || fabs(I[2] - I[6]) > INERTIA_SYM_RTOL * scale ||
      fabs(I[5] - I[7]) > INERTIA_SYM_RTOL * scale)
    return hexi_fail(err, HEXI_EINPUT, "%s: %s '%s' has a non-symmetric inertia tensor", where(exo, s->line, w, sizeof w),
                     kind, s->name);
  double ev[3];
  cadin_sym3_eigenvalues(I, ev);
  if (!(ev[0] > CADIN_INERTIA_RTOL * fabs(ev[2])) || !(ev[2] > 0))
    return hexi_fail(err, HEXI_EINPUT,
                     "%s: %s '%s': inertia about the mass centre is not positive definite (principal moments %g, %g, %g kg*m^2); "
                     "check the exported inertia and its reference point",
                     where(exo, s->line, w, sizeof w), kind, s->name, ev[0], ev[1], ev[2]);
  /* the moments of any mass distribution obey the triangle inequality: each is at most the sum
   * of the other two (equal for a flat plate) */
  if (ev[2] > (ev[0] + ev[1]) + INERTIA_TRIANGLE_RTOL * ev[2])
    return hexi_fail(err, HEXI_EINPUT,
                     "%s: %s '%s': principal moments of inertia %g, %g, %g kg*m^2 break the triangle inequality "
                     "(%g > %g + %g): no rigid body has them; check the exported inertia (its unit, and that it is "
                     "about the mass centre)",
                     where(exo, s->line, w, sizeof w), kind, s->name, ev[0], ev[1], ev[2], ev[2], ev[0], ev[1]);
  return HEXI_OK;
}

static hexi_status check_joint(const cadin_exo *exo, cadin_exo_joint *j, hexi_error *err) {
  char w[4200];
  j->parent_id = cadin_exo_segment_find(exo, j->parent);
  j->child_id = cadin_exo_segment_find(exo, j->child);
  if (j->parent_id < 0 || j->child_id < 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: joint '%s': %s '%s' is not a segment of this description",
                     where(exo, j->line, w, sizeof w), j->name, j->parent_id < 0 ? "parent" : "child",
                     j->parent_id < 0 ? j->parent : j->child);
  if (j->parent_id == j->child_id)
    return hexi_fail(err, HEXI_EINPUT, "%s: joint '%s' joins segment '%s' to itself", where(exo, j->line, w, sizeof w),
                     j->name, j->parent);
  if (j->type != CADIN_JOINT_FIXED && hexi_v3_normalize(j->axis) == 0.0)
    return hexi_fail(err, HEXI_EINPUT, "%s: joint '%s' has a zero axis", where(exo, j->line, w, sizeof w), j->name);
  if (j->has_limits && !(j->lower <= j->upper))
    return hexi_fail(err, HEXI_EINPUT, "%s: joint '%s': lower limit %g is above upper limit %g",
                     where(exo, j->line, w, sizeof w), j->name, j->lower, j->upper);
  if (j->locked && j->has_limits && (j->value < j->lower || j->value > j->upper))
    return hexi_fail(err, HEXI_EINPUT, "%s: joint '%s': locked value %g is outside its limits [%g, %g] (%s)",
                     where(exo, j->line, w, sizeof w), j->name, j->value, j->lower, j->upper,
                     j->type == CADIN_JOINT_PRISMATIC ? "m" : "rad");
  return HEXI_OK;
}

static hexi_status check_cable(const cadin_exo *exo, cadin_exo_cable *c, hexi_error *err) {
  char w[4200];
  if (c->npoint < 2)
    return hexi_fail(err, HEXI_EINPUT, "%s: cable '%s' needs at least 2 points (origin and insertion)",
                     where(exo, c->line, w, sizeof w), c->name);
  for (int k = 0; k < c->npoint; k++)
    if ((c->point_segment_id[k] = cadin_exo_segment_find(exo, c->point_segment[k])) < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: cable '%s', point %d: segment '%s' is not defined",
                       where(exo, c->line, w, sizeof w), c->name, k + 1, c->point_segment[k]);
  if (c->point_segment_id[0] == c->point_segment_id[c->npoint - 1])
    return hexi_fail(err, HEXI_EINPUT, "%s: cable '%s' starts and ends on segment '%s'; an assistive cable joins two segments",
                     where(exo, c->line, w, sizeof w), c->name, c->point_segment[0]);
  if (c->nsample == 0 && !(c->tension >= 0 && isfinite(c->tension)))
    return hexi_fail(err, HEXI_EINPUT, "%s: cable '%s' has tension %g N; a cable can only pull (tension >= 0)",
                     where(exo, c->line, w, sizeof w), c->name, c->tension);
  return HEXI_OK;
}

hexi_status cadin_exo_validate(cadin_exo *exo, hexi_error *err) {
  char w[4200];
  hexi_status st;
  if (exo->nsegment == 0) return hexi_fail(err, HEXI_EINPUT, "%s: no segments (links) found", exo->source);
  for (int i = 0; i < exo->nsegment; i++) {
    if (cadin_exo_segment_find(exo, exo->segment[i].name) != i)
      return hexi_fail(err, HEXI_EINPUT, "%s: segment name '%s' is used twice", where(exo, exo->segment[i].line, w, sizeof w),
                       exo->segment[i].name);
    if ((st = check_segment(exo, &exo->segment[i], err))) return st;
  }
  for (int i = 0; i < exo->njoint; i++) {
    for (int k = 0; k < i; k++)
      if (!strcmp(exo->joint[k].name, exo->joint[i].name))
        return hexi_fail(err, HEXI_EINPUT, "%s: joint name '%s' is used twice", where(exo, exo->joint[i].line, w, sizeof w),
                         exo->joint[i].name);
    if ((st = check_joint(exo, &exo->joint[i], err))) return st;
    for (int k = 0; k < i; k++)
      if (exo->joint[k].child_id == exo->joint[i].child_id)
        return hexi_fail(err, HEXI_EINPUT,
                         "%s: segment '%s' is the child of joints '%s' and '%s'; joints must form a tree (closed loops are "
                         "not supported: tie the loop with the study's constraints instead)",
                         where(exo, exo->joint[i].line, w, sizeof w), exo->joint[i].child, exo->joint[k].name,
                         exo->joint[i].name);
  }
  /* a cycle of joints (each segment the child of one joint, every one of them a parent too): walking
   * up from any segment must end at a root within njoint steps */
  for (int i = 0; i < exo->njoint; i++) {
    int seg = exo->joint[i].parent_id, steps = 0;
    for (int up = 1; up && steps <= exo->njoint; steps++) {
      up = 0;
      for (int k = 0; k < exo->njoint; k++)
        if (exo->joint[k].child_id == seg) {
          seg = exo->joint[k].parent_id;
          up = 1;
          break;
        }
    }
    if (steps > exo->njoint)
      return hexi_fail(err, HEXI_EINPUT, "%s: joint '%s' is in a closed loop of joints (segment '%s' is its own "
                       "ancestor): joints must form a tree with a root segment that is no joint's child; tie the loop "
                       "with the study's attachments instead", where(exo, exo->joint[i].line, w, sizeof w),
                       exo->joint[i].name, exo->joint[i].parent);
  }
  for (int i = 0; i < exo->nframe; i++) {
    cadin_exo_frame *f = &exo->frame[i];
    if ((f->segment_id = cadin_exo_segment_find(exo, f->segment)) < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: frame '%s': segment '%s' is not defined", where(exo, f->line, w, sizeof w),
                       f->name, f->segment);
    for (int k = 0; k < i; k++)
      if (!strcmp(exo->frame[k].name, f->name))
        return hexi_fail(err, HEXI_EINPUT, "%s: frame name '%s' is used twice", where(exo, f->line, w, sizeof w), f->name);
  }
  for (int i = 0; i < exo->ncable; i++)
    if ((st = check_cable(exo, &exo->cable[i], err))) return st;
  return HEXI_OK;
}

hexi_status cadin_exo_read(const char *path, cadin_exo **exo, hexi_error *err) {
  char ext[16];
  hexi_path_ext(path, ext, sizeof ext);
  if (!strcmp(ext, "urdf")) return cadin_exo_read_urdf(path, exo, err);
  if (!strcmp(ext, "any")) return cadin_exo_read_any(path, exo, err);
  if (!strcmp(ext, "yaml") || !strcmp(ext, "yml")) return cadin_exo_read_yaml(path, exo, err);
  *exo = NULL;
  return hexi_fail(err, HEXI_EINPUT, "%s: unknown exoskeleton format '.%s'; hexi reads .urdf, .any (AnyExp4SOLIDWORKS) and .yaml",
                   path, ext);
}

hexi_status cadin_tension_csv_read(const char *path, int *nsample, double **time, double **force, hexi_error *err) {
  *nsample = 0;
  *time = *force = NULL;
  FILE *fp = fopen(path, "r");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open cable tension file (%s)", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long lineno = 0;
  int n = 0, tcap = 0, fcap = 0;
  hexi_status st = HEXI_OK;
  int header = 0;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    char *s = cadin_trim(line);
    if (!*s || *s == '#') continue;
    char *comma = strchr(s, ',');
    if (!comma || strchr(comma + 1, ',')) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: expected two comma-separated columns time,force (s, N)", path, lineno);
      goto done;
    }
    *comma = '\0';
    char *a = cadin_trim(s), *b = cadin_trim(comma + 1);
    if (!header) {
      if (strcasecmp(a, "time") || strcasecmp(b, "force")) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: header is '%s,%s'; the first line of a tension file is 'time,force' (s, N)",
                       path, lineno, a, b);
        goto done;
      }
      header = 1;
      continue;
    }
    double t, f;
    if (!cadin_parse_double(a, &t) || !cadin_parse_double(b, &f)) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: '%s,%s' is not two finite numbers", path, lineno, a, b);
      goto done;
    }
    if (f < 0) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: tension %g N is negative; a cable can only pull", path, lineno, f);
      goto done;
    }
    if (n > 0 && !(t > (*time)[n - 1])) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: time %g s does not increase (previous %g s)", path, lineno, t, (*time)[n - 1]);
      goto done;
    }
    if ((st = cadin_exo_grow((void **)time, &tcap, n + 1, sizeof **time, err)) ||
        (st = cadin_exo_grow((void **)force, &fcap, n + 1, sizeof **force, err)))
      goto done;
    (*time)[n] = t;
    (*force)[n] = f;
    n++;
  }
  if (n < 2)
    st = hexi_fail(err, HEXI_EINPUT, "%s: %d sample%s after the header; a tension time series needs at least 2", path, n,
                   n == 1 ? "" : "s");
done:
  free(line);
  fclose(fp);
  if (st) {
    free(*time);
    free(*force);
    *time = *force = NULL;
  } else {
    *nsample = n;
  }
  return st;
}
