/* The interface models of a study (study.h, docs/contact.md): which variants a study runs, and
 * the links that dummy segments and ideal assistance put between bodies. */
#include "study/study_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int study_variant_count(const cadin_study *spec) { return spec->nvariant > 0 ? spec->nvariant : 1; }

void study_variant_get(const cadin_study *spec, int k, study_variant *v, int *declared) {
  memset(v, 0, sizeof *v);
  v->placement = spec->placement;
  *declared = spec->nvariant > 0 || spec->ninterface > 0 || spec->nground > 0;
  if (spec->nvariant > 0) {
    const cadin_variant *x = &spec->variant[k];
    snprintf(v->name, sizeof v->name, "%s", x->name);
    v->kinetics = x->kinetics == CADIN_KINETICS_UNSET ? CADIN_KINETICS_CONTACT : x->kinetics;
    if (x->placement >= 0) v->placement = x->placement;
    v->dummy_segments = x->dummy_segments > 0;
    v->ideal = x->ideal > 0;
  } else if (*declared) {
    snprintf(v->name, sizeof v->name, "CM");
    v->kinetics = CADIN_KINETICS_CONTACT;
  } else {
    snprintf(v->name, sizeof v->name, "model");
    v->kinetics = CADIN_KINETICS_JOINTS;
  }
  if (v->ideal) v->kinetics = CADIN_KINETICS_JOINTS;
}

/* ------------------------------------------------------------ which human body each segment moves with */

/* Mobile (unlocked) coordinates of joint j (body_joint_mobilities). */
static int joint_mobile(const body_model *m, int j) {
  int coord[6];
  return body_joint_mobilities(m, j, coord);
}


/* The human body each exoskeleton segment is tied to (its attachments, then its interfaces, then
 * along the exoskeleton's joints), -1 when none: map (nbody), for the segments' body ids. */
static void segment_bodies(const study *s, const cadin_study *sp, int *map) {
  const body_model *m = s->model;
  const body_exo *x = s->exo;
  for (int b = 0; b < m->nbody; b++) map[b] = -1;
  for (int k = 0; k < x->nattach; k++)
    if (x->attach_human_body[k] > BODY_GROUND && map[x->attach_exo_body[k]] < 0)
      map[x->attach_exo_body[k]] = x->attach_human_body[k];
  for (int i = 0; i < sp->ninterface; i++) {
    int seg = body_model_body(m, sp->interface[i].segment), b = body_model_body(m, sp->interface[i].body);
    if (seg > BODY_GROUND && b > BODY_GROUND && map[seg] < 0) map[seg] = b;
  }
  /* along the exoskeleton's joints, parent to child and back, until nothing changes: first across
   * rigid joints (fixed, locked rails: the segments move as one), then across moving ones */
  for (int pass = 0; pass < 2; pass++)
    for (int changed = 1; changed;) {
      changed = 0;
      for (int k = 0; k < x->nsegment; k++) {
        int c = x->segment_body[k], j = m->body_joint[c], p = m->joint_parent[j];
        if (p <= BODY_GROUND || !s->is_exo_body[p] || (pass == 0 && joint_mobile(m, j) > 0)) continue;
        if (map[c] < 0 && map[p] >= 0) map[c] = map[p], changed = 1;
        if (map[p] < 0 && map[c] >= 0) map[p] = map[c], changed = 1;
      }
    }
}

/* The human joint a dummy joint between bodies lo (the ancestor) and hi copies: walking up from hi
 * to lo, the proximal-most moving joint (the thesis' dummy ankle is one revolute at the human
 * ankle, though the foot below it has a subtalar joint too). Returns the number of moving joints
 * on the path (*joint -1 when none: the bodies move as one), or -1 when lo is not an ancestor of hi. */
static int human_path(const body_model *m, int lo, int hi, int *joint) {
  *joint = -1;
  int moving = 0;
  for (int b = hi; b > BODY_GROUND; b = m->joint_parent[m->body_joint[b]]) {
    if (b == lo) return moving;
    int j = m->body_joint[b];
    if (joint_mobile(m, j) > 0) {
      moving++;
      *joint = j;
    }
  }
  return lo == BODY_GROUND ? moving : -1;
}

static hexi_status add_link(study *s, study_links *L, int type, int a, int b, int joint, int ncol, const char *name,
                            hexi_error *err) {
  for (int r = 0; r < ncol; r++) {
    if (L->n == L->cap) {
      int cap = L->cap ? 2 * L->cap : 64;
      study_link *x = realloc(L->link, (size_t)cap * sizeof *x);
      if (!x) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", s->in.source);
      L->link = x;
      L->cap = cap;
    }
    study_link *k = &L->link[L->n++];
    k->type = type;
    k->body_a = a;
    k->body_b = b;
    k->joint = joint;
    k->dir = r;
    static const char *axis[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
    if (type == STUDY_LINK_WELD) snprintf(k->name, sizeof k->name, "%.100s_%s", name, axis[r]);
    else snprintf(k->name, sizeof k->name, "%.100s_r%d", name, r);
  }
  return HEXI_OK;
}

hexi_status study_links_build(study *s, const cadin_study *sp, study_links *L, int *no_reaction, hexi_error *err) {
  const body_model *m = s->model;
  const body_exo *x = s->exo;
  memset(L, 0, sizeof *L);
  if (!x || !(s->variant.dummy_segments || s->variant.ideal)) return HEXI_OK;
  int *map = calloc((size_t)m->nbody, sizeof *map);
  if (!map) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", s->in.source);
  segment_bodies(s, sp, map);
  hexi_status st = HEXI_OK;
  /* the exoskeleton's own joints carry nothing: the links do */
  for (int k = 0; k < x->nsegment; k++) no_reaction[m->body_joint[x->segment_body[k]]] = 1;
  for (int k = 0; k < x->nsegment && !st; k++) {
    int c = x->segment_body[k];
    if (map[c] < 0) {
      st = hexi_fail(err, HEXI_EINPUT, "%s: variant %s: exoskeleton segment '%s' is tied to no human body (no "
                     "attachment or interface on it or on a segment joined to it); give it an attachment or an "
                     "interface", s->in.source, s->variant.name, m->body_name[c]);
      break;
    }
    char name[160];
    if (s->variant.ideal) {
      /* ideal assistance: the massless segment welded to its human body carries the cables' pull straight over */
      snprintf(name, sizeof name, "ia_%s_to_%s", m->body_name[c], m->body_name[map[c]]);
      st = add_link(s, L, STUDY_LINK_WELD, c, map[c], -1, 6, name, err);
      continue;
    }
    int j = m->body_joint[c], p = m->joint_parent[j];
    if (p <= BODY_GROUND || !s->is_exo_body[p]) continue; /* a root: held by contact or attachments only */
    int hc = map[c], hp = map[p], J = -1, moving = 0, a = c, b = p;
    if (hc != hp && (moving = human_path(m, hp, hc, &J)) < 0) {
      moving = human_path(m, hc, hp, &J);
      a = p, b = c;
    }
    if (moving < 0) {
      st = hexi_fail(err, HEXI_EINPUT, "%s: variant %s: the dummy segments of '%s' (on %s) and '%s' (on %s) cannot be "
                     "joined: the two bodies are on different limbs; tie the segments to bodies of one limb",
                     s->in.source, s->variant.name, m->body_name[p], m->body_name[hp], m->body_name[c],
                     m->body_name[hc]);
      break;
    }
    if (moving > 1)
      hexi_note("%s: variant %s: the dummy joint between '%s' and '%s' is human joint '%s'; the other %d moving "
                "joint(s) between %s and %s are rigid for the dummy segments", s->in.source, s->variant.name,
                m->body_name[p], m->body_name[c], m->joint_name[J], moving - 1, m->body_name[hp], m->body_name[hc]);
    if (J < 0) {
      snprintf(name, sizeof name, "ds_%s_to_%s", m->body_name[c], m->body_name[p]);
      st = add_link(s, L, STUDY_LINK_WELD, c, p, -1, 6, name, err);
    } else {
      snprintf(name, sizeof name, "ds_%s", m->joint_name[J]);
      st = add_link(s, L, STUDY_LINK_DUMMY_JOINT, a, b, J, 6 - joint_mobile(m, J), name, err);
    }
  }
  free(map);
  if (!st) {
    L->extra = calloc((size_t)L->n + 1, sizeof *L->extra);
    if (!L->extra) st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", s->in.source);
    for (int i = 0; !st && i < L->n; i++) {
      body_extra_column *e = &L->extra[i];
      e->name = L->link[i].name;
      e->body_a = L->link[i].body_a;
      e->body_b = L->link[i].body_b;
      e->kind = BODY_FREE;
      e->strength = 1.0;
      e->upper = INFINITY;
    }
  }
  return st;
}

void study_links_free(study_links *L) {
  free(L->link);
  free(L->extra);
  memset(L, 0, sizeof *L);
}

void study_links_fill(const study_link *link, int n, body_eq *eq, const body_kin *kin, const body_dyn *dyn,
                      int first_extra) {
  static const double zero[3] = {0, 0, 0};
  for (int i = 0; i < n; i++) {
    const study_link *k = &link[i];
    if (k->type == STUDY_LINK_WELD) {
      double v[3] = {0, 0, 0};
      v[k->dir % 3] = 1.0;
      body_eq_set_extra(eq, dyn, first_extra + i, k->dir < 3 ? v : zero, kin->body_p + 3 * k->body_a,
                        k->dir < 3 ? zero : v);
    } else {
      /* the human joint's reaction basis (parent on child, at its child-frame origin) between the segments */
      const double *W = eq->joint_reaction + 36 * k->joint + 6 * k->dir;
      body_eq_set_extra(eq, dyn, first_extra + i, W, kin->joint_origin + 3 * k->joint, W + 3);
    }
  }
}
