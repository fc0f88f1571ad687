/* Contact frames on a seat: a grid over the load-bearing surface. */
#include <stdlib.h>
#include <string.h>

#include "geom/internal.h"
#include "geom/parallel.h"

#define SEAT_MAX_CELLS 10000000
#define SEAT_RAY_MARGIN 0.01 /* rays start this far above the seat's highest point, m */

typedef struct seat_ctx {
  const geom_scene *scene;
  const geom_seat_options *opt;
  double up[3], front[3], side[3]; /* side: the direction columns run along (= b of a level seat) */
  double a_mid, c_mid, h_top;      /* centre of the extent along front and side, top along up, m */
  int rows, cols;
  double cell_w, cell_l;           /* m */
  double cos_tilt;
  hexi_frame *slot;
  int nmiss[GEOM_MAX_THREADS];
} seat_ctx;

static void seat_block(void *ctx, int begin, int end, int worker) {
  seat_ctx *c = ctx;
  double rear[3], down[3];
  hexi_v3_scale(rear, c->front, -1);
  hexi_v3_scale(down, c->up, -1);
  for (int id = begin; id < end; id++) {
    int i = id / c->cols, j = id % c->cols;
    hexi_frame *f = &c->slot[id];
    f->name[0] = '\0';
    double a = c->a_mid + (0.5 * c->rows - i - 0.5) * c->cell_l; /* row 0 at the front */
    double s = c->c_mid + (j + 0.5 - 0.5 * c->cols) * c->cell_w;
    double o[3];
    for (int k = 0; k < 3; k++) o[k] = a * c->front[k] + s * c->side[k] + c->h_top * c->up[k];
    geom_hit h;
    if (!geom_ray_first_hit(c->scene, o, down, INFINITY, &h) || fabs(hexi_v3_dot(h.n_face, c->up)) < c->cos_tilt) {
      c->nmiss[worker]++;
      continue;
    }
    double n[3];
    hexi_v3_copy(n, h.n);
    if (hexi_v3_dot(n, c->up) < 0) hexi_v3_scale(n, n, -1); /* towards the thigh */
    double cosang = hexi_v3_dot(n, c->up);
    if (cosang <= 0 || !geom_frame_axes(f, n, rear)) {
      c->nmiss[worker]++;
      continue;
    }
    geom_frame_name(f->name, sizeof f->name, c->opt->name, 'R', i, 'C', j);
    f->line = i;
    f->node = j;
    f->angle_deg = NAN;
    hexi_v3_copy(f->o, h.p);
    f->area = c->cell_w * c->cell_l / cosang; /* the surface above the cell */
    f->has_node = 0;
    hexi_v3_set(f->h, 0, 0, 0);
    f->gap = 0;
  }
}

hexi_status geom_seat_frames(const geom_scene *scene, const geom_seat_options *opt, hexi_frameset *set,
                             geom_sample_stats *stats, hexi_error *err) {
  const hexi_mesh *m = geom_scene_mesh(scene);
  memset(stats, 0, sizeof *stats);
  seat_ctx c;
  memset(&c, 0, sizeof c);
  c.scene = scene;
  c.opt = opt;
  hexi_v3_copy(c.up, opt->up);
  if (hexi_v3_normalize(c.up) == 0) return hexi_fail(err, HEXI_EINPUT, "the seat's up direction is zero");
  hexi_v3_axpy(c.front, opt->front, -hexi_v3_dot(opt->front, c.up), c.up);
  if (hexi_v3_normalize(c.front) < GEOM_REL_EPS * hexi_v3_norm(opt->front) || hexi_v3_norm(opt->front) == 0)
    return hexi_fail(err, HEXI_EINPUT, "the seat's front direction %g,%g,%g is parallel to up; give a front along "
                     "the seat", opt->front[0], opt->front[1], opt->front[2]);
  /* columns run along b = n x t = up x rear = front x up for a level seat */
  hexi_v3_cross(c.side, c.front, c.up);
  double amin = INFINITY, amax = -INFINITY, smin = INFINITY, smax = -INFINITY, htop = -INFINITY;
  for (int v = 0; v < m->nvert; v++) {
    const double *x = m->vert + 3 * v;
    double a = hexi_v3_dot(x, c.front), s = hexi_v3_dot(x, c.side), h = hexi_v3_dot(x, c.up);
    if (a < amin) amin = a;
    if (a > amax) amax = a;
    if (s < smin) smin = s;
    if (s > smax) smax = s;
    if (h > htop) htop = h;
  }
  c.a_mid = 0.5 * (amin + amax);
  c.c_mid = 0.5 * (smin + smax);
  c.h_top = htop + SEAT_RAY_MARGIN + (amax - amin) + (smax - smin);
  c.rows = opt->rows;
  c.cols = opt->cols;
  c.cell_w = opt->cell_w;
  c.cell_l = opt->cell_l;
  if (c.rows < 0 || c.cols < 0 || (c.rows == 0) != (c.cols == 0))
    return hexi_fail(err, HEXI_EINPUT, "seat grid %dx%d: rows and columns must both be positive", c.rows, c.cols);
  if (c.cell_w < 0 || c.cell_l < 0 || (c.cell_w == 0) != (c.cell_l == 0))
    return hexi_fail(err, HEXI_EINPUT, "seat cell %g x %g m: width and length must both be positive", c.cell_w,
                     c.cell_l);
  if (c.rows == 0 && c.cell_w == 0)
    return hexi_fail(err, HEXI_EINPUT, "seat sampling needs a grid (rows x columns) or a cell size");
  if (c.cell_w == 0) {
    c.cell_l = (amax - amin) / c.rows;
    c.cell_w = (smax - smin) / c.cols;
    if (!(c.cell_l > 0) || !(c.cell_w > 0))
      return hexi_fail(err, HEXI_EINPUT, "%s: the seat has no extent across up (%g x %g m); check the up direction",
                       m->source, amax - amin, smax - smin);
  } else if (c.rows == 0) {
    c.rows = (int)floor((amax - amin) / c.cell_l + GEOM_REL_EPS);
    c.cols = (int)floor((smax - smin) / c.cell_w + GEOM_REL_EPS);
    if (c.rows < 1) c.rows = 1;
    if (c.cols < 1) c.cols = 1;
  }
  if ((double)c.rows * c.cols > SEAT_MAX_CELLS)
    return hexi_fail(err, HEXI_EINPUT, "a seat grid of %d x %d is too large (at most %d cells); a pressure mat has tens "
                     "of rows and columns (40 x 20), and a cell size is in m", c.rows, c.cols, SEAT_MAX_CELLS);
  if ((double)c.rows * c.cols > GEOM_WARN_FRAMES)
    hexi_warn("%s: a seat grid of %d x %d is %.3g cells: about %.1f GB of frames and a while to sample; a pressure mat "
              "has tens of rows and columns (40 x 20)", m->source, c.rows, c.cols, (double)c.rows * c.cols,
              (double)c.rows * c.cols * sizeof(hexi_frame) / 1e9);
  c.cos_tilt = cos(opt->max_tilt_deg * GEOM_DEG);
  int ncell = c.rows * c.cols;
  if (geom_frameset_reserve(set, set->nframe + ncell, err)) return err->status;
  int base = set->nframe;
  c.slot = set->frame + base;
  geom_parallel_for(ncell, opt->nthread > 0 ? opt->nthread : 1, seat_block, &c);
  int w = 0;
  for (int i = 0; i < ncell; i++)
    if (c.slot[i].name[0]) {
      if (w != i) c.slot[w] = c.slot[i];
      w++;
    }
  set->nframe = base + w;
  stats->nline = c.rows;
  for (int k = 0; k < GEOM_MAX_THREADS; k++) stats->nmissed += c.nmiss[k];
  for (int i = base; i < set->nframe; i++) stats->area += set->frame[i].area;
  hexi_v3_copy(stats->ref, c.front);
  if (w == 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: no ray cast down along up meets a load-bearing surface (all %d cells "
                     "missed); check the up direction (towards the thigh) and the seat's position", m->source, ncell);
  return HEXI_OK;
}
