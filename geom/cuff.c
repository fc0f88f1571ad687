/* Contact frames on a cuff: lines about the axis, frames along each line. */
#include <stdlib.h>
#include <string.h>

#include "geom/internal.h"
#include "geom/parallel.h"

#define CUFF_SCAN 32                /* rays along a line to find where the surface is */
#define CUFF_BISECT_TOL 1e-7        /* edges along a line are located to this, m */
#define CUFF_EDGE_PROBE 1e-6        /* a line meeting the surface this close to the mesh's end reaches it, m */
#define CUFF_ANGLE_TOL 1e-8         /* edges across lines are located to this, rad */
#define CUFF_EDGE_FRAC 0.01         /* a line this close to the cuff's edge (fraction of the line step) runs along it */
#define CUFF_OPENING_BINS 720       /* histogram of vertex angles to find the largest opening */
#define CUFF_OPENING_MIN_DEG 20.0   /* a smaller angular gap is not an opening */
#define CUFF_MAX_LINES 1000000      /* more lines than this is a typo in --every */
#define CUFF_MIN_FACING 0.25        /* |cos| between ray and face normal below which a hit is not the inner surface */
#define CUFF_FULL_TOL_DEG 1e-9      /* to - from this close to 360 deg is the full circle */
#define CUFF_AXIS_ACROSS 0.5        /* area-weighted mean |cos| between face normals and the axis above which the
                                       axis runs across the cuff (a cuff's walls are parallel to its axis: about 0;
                                       an axis across a cylinder gives 2/pi) */

typedef struct line_info {
  int hit;        /* 1 when some ray of the line met the surface */
  double z0, z1;  /* proximal and distal edge along the axis, m from the axis point */
  double zhit;    /* a position where the line meets the surface (for edge searches across lines), m */
  int nnode;      /* frame positions on the line */
  int first;      /* slot of the first frame in the output */
} line_info;

typedef struct cuff_ctx {
  const geom_scene *scene;
  const geom_cuff_options *opt;
  double p[3], d[3];   /* axis */
  double r0[3], r1[3]; /* 0 deg and 90 deg directions (r1 = d x r0) */
  double zlo, zhi;     /* extent of the mesh along the axis, m */
  int nline, full;
  double step;         /* line spacing, rad */
  double edge_eps;     /* a ray that misses is retried this far to each side, rad (CUFF_EDGE_FRAC x step) */
  line_info *line;
  hexi_frame *slot;    /* frames by slot; a missed frame has name[0] = 0 */
  int nmiss[GEOM_MAX_THREADS];
} cuff_ctx;

static double line_angle(const cuff_ctx *c, int i) { return c->opt->from_deg * GEOM_DEG + i * c->step; }

/* A hit on the inner surface faces the axis; a grazing hit is on a rim or a side wall. */
static int facing(const geom_hit *h, const double dir[3]) { return fabs(hexi_v3_dot(h->n_face, dir)) >= CUFF_MIN_FACING; }

static int ray_at(const cuff_ctx *c, double th, double z, geom_hit *h, double dir_out[3]) {
  double o[3], dir[3];
  hexi_v3_axpy(o, c->p, z, c->d);
  for (int k = 0; k < 3; k++) dir[k] = cos(th) * c->r0[k] + sin(th) * c->r1[k];
  if (dir_out) hexi_v3_copy(dir_out, dir);
  return geom_ray_first_hit(c->scene, o, dir, INFINITY, h) && facing(h, dir);
}

/* A ray of a line: retried just beside the line when it misses, so lines that
 * run along the cuff's edge count (also when the axis is fitted, and so not
 * exactly parallel to the edge). */
static int line_ray(const cuff_ctx *c, double th, double z, geom_hit *h, double dir[3]) {
  if (ray_at(c, th, z, h, dir)) return 1;
  if (ray_at(c, th + c->edge_eps, z, h, dir)) return 1;
  return ray_at(c, th - c->edge_eps, z, h, dir);
}

/* Bisect for an edge of the surface between in (a hit) and out (a miss):
 * along a line (along_z: positions z at angle fixed, rays retried beside the
 * line) or across lines (angles at position fixed). */
static double bisect_edge(const cuff_ctx *c, int along_z, double fixed, double in, double out) {
  geom_hit h;
  double tol = along_z ? CUFF_BISECT_TOL : CUFF_ANGLE_TOL;
  while (fabs(out - in) > tol) {
    double mid = 0.5 * (in + out);
    if (along_z ? line_ray(c, fixed, mid, &h, NULL) : ray_at(c, mid, fixed, &h, NULL))
      in = mid;
    else
      out = mid;
  }
  return 0.5 * (in + out);
}

/* Frame positions on a line from z0 to z1: every s from s/2 in, at least one. */
static int line_nodes(double z0, double z1, double s) {
  double len = z1 - z0;
  return len < 0.5 * s ? 1 : (int)floor((len - 0.5 * s) / s) + 1;
}

static void extent_block(void *ctx, int begin, int end, int worker) {
  cuff_ctx *c = ctx;
  double s = c->opt->spacing, dz = (c->zhi - c->zlo) / CUFF_SCAN;
  for (int i = begin; i < end; i++) {
    line_info *L = &c->line[i];
    double th = line_angle(c, i);
    int first = -1, last = -1;
    geom_hit h;
    /* the common case first: the line runs over the whole extent of the mesh */
    if (line_ray(c, th, c->zlo + CUFF_EDGE_PROBE, &h, NULL) && line_ray(c, th, c->zhi - CUFF_EDGE_PROBE, &h, NULL) &&
        line_ray(c, th, 0.5 * (c->zlo + c->zhi), &h, NULL)) {
      L->hit = 1;
      L->z0 = c->zlo;
      L->z1 = c->zhi;
      L->zhit = 0.5 * (c->zlo + c->zhi);
      L->nnode = line_nodes(L->z0, L->z1, s);
      continue;
    }
    for (int k = 0; k < CUFF_SCAN; k++)
      if (line_ray(c, th, c->zlo + (k + 0.5) * dz, &h, NULL)) {
        if (first < 0) first = k;
        last = k;
      }
    L->hit = first >= 0;
    L->nnode = 0;
    if (!L->hit) continue;
    double zf = c->zlo + (first + 0.5) * dz, zl = c->zlo + (last + 0.5) * dz;
    L->zhit = c->zlo + ((first + last) / 2 + 0.5) * dz;
    if (!line_ray(c, th, L->zhit, &h, NULL)) L->zhit = zf;
    L->z0 = line_ray(c, th, c->zlo, &h, NULL) ? c->zlo : bisect_edge(c, 1, th, zf, first ? zf - dz : c->zlo);
    L->z1 = line_ray(c, th, c->zhi, &h, NULL) ? c->zhi : bisect_edge(c, 1, th, zl, last < CUFF_SCAN - 1 ? zl + dz : c->zhi);
    L->nnode = line_nodes(L->z0, L->z1, s);
  }
}

/* Angular half-extent of line i's cell towards neighbour angle th_nb (the
 * neighbour line exists with status nb_hit; nb_hit < 0: no neighbour, the
 * range ends at th_nb). */
static double cell_side(const cuff_ctx *c, int i, double th_nb, int nb_hit) {
  double th = line_angle(c, i);
  geom_hit h;
  if (nb_hit > 0) return 0.5 * fabs(th_nb - th);
  if (nb_hit < 0 && ray_at(c, th_nb, c->line[i].zhit, &h, NULL)) return fabs(th_nb - th);
  double in = th;
  if (!ray_at(c, th, c->line[i].zhit, &h, NULL)) { /* the line runs along the edge */
    double e = th_nb > th ? c->edge_eps : -c->edge_eps;
    if (!ray_at(c, th + e, c->line[i].zhit, &h, NULL)) return 0;
    in = th + e;
  }
  return fabs(bisect_edge(c, 0, c->line[i].zhit, in, th_nb) - th);
}

static void frames_block(void *ctx, int begin, int end, int worker) {
  cuff_ctx *c = ctx;
  const geom_cuff_options *opt = c->opt;
  double s = opt->spacing;
  for (int i = begin; i < end; i++) {
    const line_info *L = &c->line[i];
    if (!L->hit) continue;
    double th = line_angle(c, i), lo, hi;
    if (i > 0)
      lo = cell_side(c, i, line_angle(c, i - 1), c->line[i - 1].hit);
    else if (c->full)
      lo = cell_side(c, i, line_angle(c, c->nline - 1) - 2 * GEOM_PI, c->line[c->nline - 1].hit);
    else
      lo = 0;
    if (i < c->nline - 1)
      hi = cell_side(c, i, line_angle(c, i + 1), c->line[i + 1].hit);
    else if (c->full)
      hi = cell_side(c, i, line_angle(c, 0) + 2 * GEOM_PI, c->line[0].hit);
    else
      hi = opt->to_deg * GEOM_DEG - th > 0 ? cell_side(c, i, opt->to_deg * GEOM_DEG, -1) : 0;
    double dtheta = lo + hi;
    double dir[3], o[GEOM_PACKET][3], dirs[GEOM_PACKET][3];
    for (int k = 0; k < 3; k++) dir[k] = cos(th) * c->r0[k] + sin(th) * c->r1[k];
    for (int k0 = 0; k0 < L->nnode; k0 += GEOM_PACKET) {
      int np = L->nnode - k0 < GEOM_PACKET ? L->nnode - k0 : GEOM_PACKET;
      double z[GEOM_PACKET], za[GEOM_PACKET], zb[GEOM_PACKET];
      for (int j = 0; j < np; j++) {
        int k = k0 + j;
        if (L->nnode == 1 && L->z1 - L->z0 < 0.5 * s) {
          z[j] = 0.5 * (L->z0 + L->z1);
          za[j] = L->z0;
          zb[j] = L->z1;
        } else {
          z[j] = L->z0 + 0.5 * s + k * s;
          za[j] = k == 0 ? L->z0 : z[j] - 0.5 * s;
          zb[j] = k == L->nnode - 1 ? L->z1 : z[j] + 0.5 * s;
        }
        hexi_v3_axpy(o[j], c->p, z[j], c->d);
        hexi_v3_copy(dirs[j], dir);
      }
      geom_hit hits[GEOM_PACKET];
      int flag[GEOM_PACKET];
      geom_ray_packet(c->scene, np, &o[0][0], &dirs[0][0], INFINITY, hits, flag);
      for (int j = 0; j < np; j++) {
        int k = k0 + j;
        hexi_frame *f = &c->slot[L->first + k];
        f->name[0] = '\0';
        geom_hit *h = &hits[j];
        double hdir[3], n[3];
        hexi_v3_copy(hdir, dir);
        if (!(flag[j] && facing(h, dir)) && !line_ray(c, th, z[j], h, hdir)) {
          c->nmiss[worker]++;
          continue;
        }
        hexi_v3_copy(n, h->n);
        if (hexi_v3_dot(n, hdir) > 0) hexi_v3_scale(n, n, -1); /* towards the axis, into the limb */
        if (!geom_frame_axes(f, n, c->d)) { /* the smoothed normal along the axis: not the inner surface */
          c->nmiss[worker]++;
          continue;
        }
        double cosang = fabs(hexi_v3_dot(n, hdir));
        geom_frame_name(f->name, sizeof f->name, opt->name, 'L', i, 'N', k);
        f->line = i;
        f->node = k;
        f->angle_deg = opt->from_deg + i * opt->every_deg;
        hexi_v3_copy(f->o, h->p);
        /* the patch between the midlines: rho dtheta dz on the cylinder through o,
         * divided by the obliquity of the surface to the ray */
        f->area = h->dist * dtheta * (zb[j] - za[j]) / cosang;
        f->has_node = 0;
        hexi_v3_set(f->h, 0, 0, 0);
        f->gap = 0;
      }
    }
  }
}

/* Area-weighted mean of |cos| between the faces' normals and the unit direction d. */
static double axis_obliquity(const hexi_mesh *m, const double d[3]) {
  double sum = 0, area = 0;
  for (int i = 0; i < m->ntri; i++) {
    double w[3];
    hexi_mesh_tri_cross(m, i, w);
    double twice = hexi_v3_norm(w);
    sum += fabs(hexi_v3_dot(w, d)); /* = twice the area x |cos| */
    area += twice;
  }
  return area > 0 ? sum / area : 0;
}

/* The 0 deg direction: the middle of the largest angular opening of the mesh
 * about the axis, or b0 when the mesh goes all round. */
static void opening_direction(const hexi_mesh *m, const double p[3], const double d[3], const double b0[3],
                              double out[3]) {
  double b1[3];
  hexi_v3_cross(b1, d, b0);
  double bmin[CUFF_OPENING_BINS], bmax[CUFF_OPENING_BINS];
  int cnt[CUFF_OPENING_BINS] = {0};
  for (int i = 0; i < m->nvert; i++) {
    double q[3];
    hexi_v3_sub(q, m->vert + 3 * i, p);
    double x = hexi_v3_dot(q, b0), y = hexi_v3_dot(q, b1);
    if (x == 0 && y == 0) continue;
    double a = atan2(y, x);
    if (a < 0) a += 2 * GEOM_PI;
    int bin = (int)(a / (2 * GEOM_PI) * CUFF_OPENING_BINS);
    if (bin >= CUFF_OPENING_BINS) bin = CUFF_OPENING_BINS - 1;
    if (!cnt[bin] || a < bmin[bin]) bmin[bin] = a;
    if (!cnt[bin] || a > bmax[bin]) bmax[bin] = a;
    cnt[bin]++;
  }
  /* largest gap between consecutive occupied bins, circularly */
  int prev = -1, firstocc = -1;
  double best = 0, best_mid = 0;
  for (int b = 0; b < CUFF_OPENING_BINS; b++) {
    if (!cnt[b]) continue;
    if (firstocc < 0) firstocc = b;
    if (prev >= 0) {
      double gap = bmin[b] - bmax[prev];
      if (gap > best) {
        best = gap;
        best_mid = 0.5 * (bmin[b] + bmax[prev]);
      }
    }
    prev = b;
  }
  if (firstocc >= 0) {
    double gap = bmin[firstocc] + 2 * GEOM_PI - bmax[prev];
    if (gap > best) {
      best = gap;
      best_mid = 0.5 * (bmin[firstocc] + 2 * GEOM_PI + bmax[prev]);
    }
  }
  if (best < CUFF_OPENING_MIN_DEG * GEOM_DEG) {
    hexi_v3_copy(out, b0);
    return;
  }
  for (int k = 0; k < 3; k++) out[k] = cos(best_mid) * b0[k] + sin(best_mid) * b1[k];
}

hexi_status geom_cuff_frames(const geom_scene *scene, const geom_cuff_options *opt, hexi_frameset *set,
                             geom_sample_stats *stats, hexi_error *err) {
  const hexi_mesh *m = geom_scene_mesh(scene);
  memset(stats, 0, sizeof *stats);
  double span = opt->to_deg - opt->from_deg;
  if (!(opt->every_deg > 0) || !(opt->spacing > 0))
    return hexi_fail(err, HEXI_EINPUT, "line angle step (%g deg) and frame spacing (%g m) must be positive",
                     opt->every_deg, opt->spacing);
  if (opt->every_deg > 360)
    return hexi_fail(err, HEXI_EINPUT, "cuff line step %g deg is more than a full turn; give at most 360 deg",
                     opt->every_deg);
  if (!(span > 0) || span > 360 + CUFF_FULL_TOL_DEG)
    return hexi_fail(err, HEXI_EINPUT, "cuff line angles from %g to %g deg must increase and span at most 360 deg",
                     opt->from_deg, opt->to_deg);
  cuff_ctx c;
  memset(&c, 0, sizeof c);
  c.scene = scene;
  c.opt = opt;
  hexi_v3_copy(c.p, opt->axis.p);
  hexi_v3_copy(c.d, opt->axis.d);
  if (hexi_v3_normalize(c.d) == 0) return hexi_fail(err, HEXI_EINPUT, "the cuff axis direction is zero");
  c.full = span >= 360 - CUFF_FULL_TOL_DEG;
  double nl = c.full ? ceil(360 / opt->every_deg - GEOM_REL_EPS) : floor(span / opt->every_deg + GEOM_REL_EPS) + 1;
  if (nl > CUFF_MAX_LINES)
    return hexi_fail(err, HEXI_EINPUT, "cuff line step %g deg gives %.0f lines (at most %d); use a larger step",
                     opt->every_deg, nl, CUFF_MAX_LINES);
  c.nline = (int)nl;
  c.step = opt->every_deg * GEOM_DEG;
  c.edge_eps = CUFF_EDGE_FRAC * c.step;
  /* the axis must run inside the cuff */
  double centre[3], rfit;
  if (geom_circle_fit(m, c.d, centre, &rfit)) {
    double q[3], x[3];
    hexi_v3_sub(q, centre, c.p);
    hexi_v3_cross(x, q, c.d);
    if (hexi_v3_norm(x) > rfit)
      return hexi_fail(err, HEXI_EINPUT, "%s: the axis passes %.1f mm from the cuff's centre, outside the cuff "
                       "(radius about %.1f mm); give a cuff axis through a point inside the cuff, or have the axis "
                       "fitted", m->source, 1e3 * hexi_v3_norm(x), 1e3 * rfit);
  }
  /* ... and along it: a cuff's walls are parallel to its axis */
  double across = axis_obliquity(m, c.d);
  if (across > CUFF_AXIS_ACROSS)
    return hexi_fail(err, HEXI_EINPUT, "%s: the axis direction %.3f,%.3f,%.3f runs across the cuff (its surface "
                     "faces along the axis, mean |cos| %.2f); give the axis direction from the proximal to the "
                     "distal edge, or have the axis fitted", m->source, c.d[0], c.d[1], c.d[2], across);
  double b0[3];
  geom_perpendicular(c.d, b0);
  if (opt->has_front) {
    hexi_v3_axpy(c.r0, opt->front, -hexi_v3_dot(opt->front, c.d), c.d);
    if (hexi_v3_normalize(c.r0) < GEOM_REL_EPS * hexi_v3_norm(opt->front) || hexi_v3_norm(opt->front) == 0)
      return hexi_fail(err, HEXI_EINPUT, "cuff front %g,%g,%g is parallel to the cuff axis; give a direction across it",
                       opt->front[0], opt->front[1], opt->front[2]);
  } else {
    opening_direction(m, c.p, c.d, b0, c.r0);
  }
  hexi_v3_cross(c.r1, c.d, c.r0);
  geom_axis unit_axis;
  hexi_v3_copy(unit_axis.p, c.p);
  hexi_v3_copy(unit_axis.d, c.d);
  geom_axis_extent(m, &unit_axis, &c.zlo, &c.zhi);
  c.line = calloc((size_t)c.nline, sizeof *c.line);
  if (!c.line) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for %d cuff lines", c.nline);
  int nthread = opt->nthread > 0 ? opt->nthread : 1;
  geom_parallel_for(c.nline, nthread, extent_block, &c);
  long long total = 0;
  int nhit = 0;
  for (int i = 0; i < c.nline; i++) {
    c.line[i].first = (int)total;
    total += c.line[i].nnode;
    nhit += c.line[i].hit;
  }
  stats->nline = c.nline;
  stats->nline_skipped = c.nline - nhit;
  hexi_v3_copy(stats->ref, c.r0);
  if (!nhit) {
    free(c.line);
    return hexi_fail(err, HEXI_EINPUT, "%s: no ray from the axis meets the surface (all %d lines missed); the axis "
                     "must run inside the cuff: check the cuff axis, or have it fitted", m->source, c.nline);
  }
  if (total + set->nframe > GEOM_MAX_FRAMES) {
    free(c.line);
    return hexi_fail(err, HEXI_EINPUT, "%s: a frame spacing of %g m on %d lines gives %lld frames, more than %d; give "
                     "a spacing in m (a cuff's frames are 10-20 mm apart: 0.018) or a larger line step", m->source,
                     opt->spacing, c.nline, total, GEOM_MAX_FRAMES);
  }
  if (total > GEOM_WARN_FRAMES)
    hexi_warn("%s: %lld frames (spacing %g m, %d lines) take about %.1f GB and a while to sample; a cuff's frames are "
              "usually 10-20 mm apart", m->source, total, opt->spacing, c.nline,
              (double)total * sizeof(hexi_frame) / 1e9);
  if (geom_frameset_reserve(set, set->nframe + (int)total, err)) {
    free(c.line);
    return err->status;
  }
  int base = set->nframe;
  c.slot = set->frame + base;
  geom_parallel_for(c.nline, nthread, frames_block, &c);
  /* drop the missed slots, keeping line order */
  int w = 0;
  for (int i = 0; i < (int)total; i++)
    if (c.slot[i].name[0]) {
      if (w != i) c.slot[w] = c.slot[i];
      w++;
    }
  set->nframe = base + w;
  for (int k = 0; k < GEOM_MAX_THREADS; k++) stats->nmissed += c.nmiss[k];
  for (int i = base; i < set->nframe; i++) stats->area += set->frame[i].area;
  free(c.line);
  return HEXI_OK;
}
