/* Human nodes: where each contact frame's normal meets the limb surface. */
#include <stdlib.h>
#include <string.h>

#include "geom/internal.h"
#include "geom/parallel.h"

enum { NODE_OK = 0, NODE_MISSED = 1, NODE_FAR = 2 };

typedef struct limb_ctx {
  const geom_limb *limb;
  double max_gap;
  hexi_frame *frame;
  unsigned char *flag; /* NODE_* per frame */
  int nframe;
} limb_ctx;

/* Approximate closest point on the analytic cone: the point of the section at
 * o's (clamped) axial position in o's direction from the axis. */
static void cone_closest(const geom_limb_cone *c, const double o[3], double h[3]) {
  double w[3], u[3], v[3], q[3];
  hexi_v3_sub(w, c->p_distal, c->p_proximal);
  double len = hexi_v3_normalize(w);
  hexi_v3_axpy(u, c->u, -hexi_v3_dot(c->u, w), w);
  if (hexi_v3_normalize(u) < GEOM_REL_EPS) geom_perpendicular(w, u);
  hexi_v3_cross(v, w, u);
  hexi_v3_sub(q, o, c->p_proximal);
  double s = hexi_v3_dot(q, w);
  if (s < 0) s = 0;
  if (s > len) s = len;
  double r = c->radius_proximal + (c->radius_distal - c->radius_proximal) * s / len;
  double x = hexi_v3_dot(q, u), y = hexi_v3_dot(q, v) / c->aspect, l = sqrt(x * x + y * y);
  double cx = l > 0 ? x / l : 1, cy = l > 0 ? y / l : 0;
  for (int k = 0; k < 3; k++) h[k] = c->p_proximal[k] + s * w[k] + r * (cx * u[k] + c->aspect * cy * v[k]);
}

/* Node of frame f from the ray result (hit, t along n from the start point). */
static unsigned char finish_node(const limb_ctx *c, hexi_frame *f, int hit, double t) {
  const geom_limb *limb = c->limb;
  if (hit) {
    f->gap = t - c->max_gap;
  } else {
    if (limb->scene) {
      geom_hit h;
      if (geom_closest_point(limb->scene, f->o, INFINITY, &h))
        hexi_v3_copy(f->h, h.p);
      else
        hexi_v3_copy(f->h, f->o);
    } else {
      cone_closest(limb->cone, f->o, f->h);
    }
    double dv[3];
    hexi_v3_sub(dv, f->h, f->o);
    f->gap = hexi_v3_dot(dv, f->n) < 0 ? -hexi_v3_norm(dv) : hexi_v3_norm(dv);
  }
  f->has_node = 1;
  return !hit ? NODE_MISSED : fabs(f->gap) > c->max_gap ? NODE_FAR : NODE_OK;
}

/* Packets of GEOM_PACKET consecutive frames (blocks of whole packets, so the
 * result does not depend on the thread count). */
static void limb_block(void *ctx, int begin, int end, int worker) {
  limb_ctx *c = ctx;
  const geom_limb *limb = c->limb;
  for (int p = begin; p < end; p++) {
    int i0 = p * GEOM_PACKET, n = c->nframe - i0 < GEOM_PACKET ? c->nframe - i0 : GEOM_PACKET;
    double start[GEOM_PACKET][3], dir[GEOM_PACKET][3];
    geom_hit hits[GEOM_PACKET];
    int flag[GEOM_PACKET];
    for (int k = 0; k < n; k++) {
      const hexi_frame *f = &c->frame[i0 + k];
      /* start behind o, so a limb that reaches through the shell is still found */
      hexi_v3_axpy(start[k], f->o, -c->max_gap, f->n);
      hexi_v3_copy(dir[k], f->n);
    }
    if (limb->scene) geom_ray_packet(limb->scene, n, &start[0][0], &dir[0][0], INFINITY, hits, flag);
    for (int k = 0; k < n; k++) {
      hexi_frame *f = &c->frame[i0 + k];
      double t = 0;
      int hit;
      if (limb->scene) {
        hit = flag[k];
        if (hit) {
          t = hits[k].dist;
          hexi_v3_copy(f->h, hits[k].p);
        }
      } else {
        hit = geom_limb_cone_ray(limb->cone, start[k], dir[k], 0, &t, f->h);
      }
      c->flag[i0 + k] = finish_node(c, f, hit, t);
    }
  }
}

hexi_status geom_limb_nodes(const geom_limb *limb, double max_gap, int nthread, hexi_frameset *set, int first,
                            int *nmiss_out, int *nfar_out, int *miss_ids, int *far_ids, int report_cap,
                            hexi_error *err) {
  *nmiss_out = *nfar_out = 0;
  if (!limb->scene && !limb->cone) return hexi_fail(err, HEXI_EINPUT, "no limb surface given");
  if (!(max_gap > 0)) return hexi_fail(err, HEXI_EINPUT, "the largest gap (%g m) must be positive", max_gap);
  int n = set->nframe - first;
  if (n <= 0) return HEXI_OK;
  limb_ctx c = {limb, max_gap, set->frame + first, malloc((size_t)n), n};
  if (!c.flag) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for %d human nodes", n);
  geom_parallel_for((n + GEOM_PACKET - 1) / GEOM_PACKET, nthread, limb_block, &c);
  for (int i = 0; i < n; i++) {
    if (c.flag[i] == NODE_MISSED) {
      if (miss_ids && *nmiss_out < report_cap) miss_ids[*nmiss_out] = first + i;
      (*nmiss_out)++;
    } else if (c.flag[i] == NODE_FAR) {
      if (far_ids && *nfar_out < report_cap) far_ids[*nfar_out] = first + i;
      (*nfar_out)++;
    }
  }
  free(c.flag);
  set->has_nodes = 1;
  for (int i = 0; i < set->nframe; i++)
    if (!set->frame[i].has_node) set->has_nodes = 0;
  return HEXI_OK;
}
