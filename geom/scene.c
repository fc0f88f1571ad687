/* Embree scene per mesh: first-hit rays refined in double precision, smoothed
 * normals, closest points through rtcPointQuery. */
#include <embree3/rtcore.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "geom/geom.h"
#include "geom/internal.h"
#include "geom/parallel.h"

struct geom_scene {
  const hexi_mesh *mesh; /* not owned */
  RTCDevice device;
  RTCScene rtc;
  double shift[3];       /* Embree sees vertex - shift (the bounds' centre), for float accuracy */
  float *face_n;         /* unit face normals (ntri x 3); float: 1e-7 rad is ample and halves the memory */
  float *corner_n;       /* unit smoothed normals per triangle corner (ntri x 3 x 3) */
};

/* Below this |determinant| the double-precision refinement trusts Embree's float hit. */
#define REFINE_DET_MIN 1e-300

const hexi_mesh *geom_scene_mesh(const geom_scene *s) { return s->mesh; }

static void face_normal(const geom_scene *s, int f, double n[3]) {
  for (int k = 0; k < 3; k++) n[k] = s->face_n[3 * f + k];
  hexi_v3_normalize(n);
}

int geom_default_threads(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  if (n < 1) n = 1;
  if (n > GEOM_MAX_THREADS) n = GEOM_MAX_THREADS;
  return (int)n;
}

void geom_scene_destroy(geom_scene *s) {
  if (!s) return;
  if (s->rtc) rtcReleaseScene(s->rtc);
  if (s->device) rtcReleaseDevice(s->device);
  free(s->face_n);
  free(s->corner_n);
  free(s);
}

/* ---- welding by position, only to decide which faces meet at a vertex */

static uint64_t hash_pos(const double *p) {
  uint64_t h = 1469598103934665603ULL;
  for (int k = 0; k < 3; k++) {
    double x = p[k] == 0 ? 0.0 : p[k]; /* -0 and +0 weld */
    uint64_t bits;
    memcpy(&bits, &x, 8);
    h ^= bits + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    h *= 1099511628211ULL;
  }
  return h;
}

/* canon[i] = smallest vertex id at the same position as vertex i. */
static int weld_positions(const hexi_mesh *m, int *canon) {
  size_t cap = 1;
  while (cap < 2 * (size_t)m->nvert) cap <<= 1;
  int *table = malloc(sizeof(int) * cap);
  if (!table) return 0;
  for (size_t i = 0; i < cap; i++) table[i] = -1;
  for (int i = 0; i < m->nvert; i++) {
    const double *p = m->vert + 3 * i;
    size_t h = (size_t)hash_pos(p) & (cap - 1);
    canon[i] = i;
    for (;; h = (h + 1) & (cap - 1)) {
      int j = table[h];
      if (j < 0) {
        table[h] = i;
        break;
      }
      const double *q = m->vert + 3 * j;
      if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) {
        canon[i] = j;
        break;
      }
    }
  }
  free(table);
  return 1;
}

/* Corner angle at a between edges to b and c, rad. */
static double corner_angle(const double a[3], const double b[3], const double c[3]) {
  double u[3], v[3], w[3];
  hexi_v3_sub(u, b, a);
  hexi_v3_sub(v, c, a);
  hexi_v3_cross(w, u, v);
  return atan2(hexi_v3_norm(w), hexi_v3_dot(u, v));
}

typedef struct normals_job {
  const hexi_mesh *m;
  geom_scene *s;
  float *angle;      /* corner angles (ntri x 3), rad */
  const int *canon;  /* welded vertex of each vertex (nvert) */
  const int *start;  /* corners around welded vertex v: adj[start[v] .. start[v+1]) */
  const int *adj;    /* corner ids 3 f + k */
  double cos_crease;
} normals_job;

static void face_block(void *ctx, int begin, int end, int worker) {
  normals_job *j = ctx;
  const hexi_mesh *m = j->m;
  for (int f = begin; f < end; f++) {
    const int *t = m->tri + 3 * f;
    const double *p0 = m->vert + 3 * t[0], *p1 = m->vert + 3 * t[1], *p2 = m->vert + 3 * t[2];
    double n[3];
    hexi_mesh_tri_cross(m, f, n);
    hexi_v3_normalize(n);
    for (int k = 0; k < 3; k++) j->s->face_n[3 * f + k] = (float)n[k];
    j->angle[3 * f] = (float)corner_angle(p0, p1, p2);
    j->angle[3 * f + 1] = (float)corner_angle(p1, p2, p0);
    j->angle[3 * f + 2] = (float)corner_angle(p2, p0, p1);
  }
}

static void corner_block(void *ctx, int begin, int end, int worker) {
  normals_job *j = ctx;
  const float *fn = j->s->face_n;
  for (int f = begin; f < end; f++) {
    const float *nf = fn + 3 * f;
    for (int k = 0; k < 3; k++) {
      int c = j->canon[j->m->tri[3 * f + k]];
      double sum[3] = {0, 0, 0};
      for (int a = j->start[c]; a < j->start[c + 1]; a++) {
        const float *ng = fn + 3 * (j->adj[a] / 3);
        double dot = (double)nf[0] * ng[0] + (double)nf[1] * ng[1] + (double)nf[2] * ng[2];
        /* a neighbour facing the other way is a flipped triangle, not a crease:
         * smooth with it turned round, so inconsistent orientation does not spoil normals */
        double w = dot < 0 ? -j->angle[j->adj[a]] : j->angle[j->adj[a]];
        if (fabs(dot) >= j->cos_crease)
          for (int q = 0; q < 3; q++) sum[q] += w * ng[q];
      }
      float *out = j->s->corner_n + 9 * f + 3 * k;
      if (hexi_v3_normalize(sum) > 0)
        for (int q = 0; q < 3; q++) out[q] = (float)sum[q];
      else
        for (int q = 0; q < 3; q++) out[q] = nf[q];
    }
  }
}

/* Smoothed normals weighted by the faces' corner angles at the vertex (Thuermer
 * and Wuethrich): unlike area weights they do not depend on how a grid's
 * quads were split into triangles, so a tessellated cylinder gets radial
 * normals also on its rim. */
static hexi_status compute_normals(geom_scene *s, hexi_error *err) {
  const hexi_mesh *m = s->mesh;
  int nt = m->ntri, nv = m->nvert;
  float *angle = geom_big_alloc(sizeof(float) * 3 * (size_t)nt);
  int *canon = malloc(sizeof(int) * (size_t)nv);
  int *start = calloc((size_t)nv + 1, sizeof(int));
  int *adj = geom_big_alloc(sizeof(int) * 3 * (size_t)nt);
  int *fill = malloc(sizeof(int) * (size_t)nv);
  s->face_n = geom_big_alloc(sizeof(float) * 3 * (size_t)nt);
  s->corner_n = geom_big_alloc(sizeof(float) * 9 * (size_t)nt);
  hexi_status st = HEXI_OK;
  if (!angle || !canon || !start || !adj || !fill || !s->face_n || !s->corner_n || !weld_positions(m, canon)) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for normals of %d triangles", m->source, nt);
    goto done;
  }
  normals_job job = {m, s, angle, canon, start, adj, cos(GEOM_CREASE_DEG * GEOM_DEG)};
  int nthread = geom_default_threads();
  geom_parallel_for(nt, nthread, face_block, &job);
  for (int i = 0; i < 3 * nt; i++) start[canon[m->tri[i]] + 1]++;
  for (int i = 0; i < nv; i++) start[i + 1] += start[i];
  memcpy(fill, start, sizeof(int) * (size_t)nv);
  for (int i = 0; i < 3 * nt; i++) adj[fill[canon[m->tri[i]]]++] = i;
  geom_parallel_for(nt, nthread, corner_block, &job);
done:
  free(angle);
  free(canon);
  free(start);
  free(adj);
  free(fill);
  return st;
}

hexi_status geom_scene_create(const hexi_mesh *m, geom_scene **out, hexi_error *err) {
  *out = NULL;
  if (!m || m->ntri <= 0 || m->nvert <= 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: the mesh has no triangles; export the surface as a mesh",
                     m ? m->source : "mesh");
  for (int i = 0; i < 3 * m->nvert; i++)
    if (!isfinite(m->vert[i]))
      return hexi_fail(err, HEXI_EINPUT, "%s: vertex %d has a non-finite coordinate (NaN or infinity); re-export "
                       "the mesh from CAD", m->source, i / 3);
  for (int i = 0; i < 3 * m->ntri; i++)
    if (m->tri[i] < 0 || m->tri[i] >= m->nvert)
      return hexi_fail(err, HEXI_EINPUT, "%s: triangle %d refers to vertex %d of %d", m->source, i / 3, m->tri[i],
                       m->nvert);
  geom_scene *s = calloc(1, sizeof *s);
  if (!s) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for a scene");
  s->mesh = m;
  double lo[3], hi[3];
  hexi_mesh_bounds(m, lo, hi);
  for (int k = 0; k < 3; k++) s->shift[k] = 0.5 * (lo[k] + hi[k]);
  if (compute_normals(s, err)) goto fail;
  s->device = rtcNewDevice(NULL);
  if (!s->device) {
    hexi_fail(err, HEXI_ECOMPUTE, "Embree could not start (error %d)", (int)rtcGetDeviceError(NULL));
    goto fail;
  }
  s->rtc = rtcNewScene(s->device);
  rtcSetSceneFlags(s->rtc, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s->rtc, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  float *vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                      (size_t)m->nvert);
  unsigned *ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                         (size_t)m->ntri);
  if (!vb || !ib) {
    rtcReleaseGeometry(g);
    hexi_fail(err, HEXI_ECOMPUTE, "%s: Embree could not allocate buffers for %d triangles", m->source, m->ntri);
    goto fail;
  }
  for (int i = 0; i < m->nvert; i++)
    for (int k = 0; k < 3; k++) vb[3 * i + k] = (float)(m->vert[3 * i + k] - s->shift[k]);
  for (int i = 0; i < 3 * m->ntri; i++) ib[i] = (unsigned)m->tri[i];
  rtcCommitGeometry(g);
  rtcAttachGeometry(s->rtc, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(s->rtc);
  if (rtcGetDeviceError(s->device) != RTC_ERROR_NONE) {
    hexi_fail(err, HEXI_ECOMPUTE, "%s: Embree could not build the scene", m->source);
    goto fail;
  }
  *out = s;
  return HEXI_OK;
fail:
  geom_scene_destroy(s);
  return err ? err->status : HEXI_ECOMPUTE;
}

/* Smoothed normal at barycentrics (u, v) of triangle f. */
static void smooth_normal(const geom_scene *s, int f, double u, double v, double n[3]) {
  if (u < 0) u = 0;
  if (v < 0) v = 0;
  if (u + v > 1) {
    double sum = u + v;
    u /= sum;
    v /= sum;
  }
  const float *c = s->corner_n + 9 * f;
  double w = 1 - u - v;
  for (int k = 0; k < 3; k++) n[k] = w * c[k] + u * c[3 + k] + v * c[6 + k];
  if (hexi_v3_normalize(n) == 0) face_normal(s, f, n);
}

/* Complete a hit on triangle f of the ray o + t d (d unit) that Embree found
 * at (t, u, v) in float: refine in double (Moller-Trumbore on that triangle),
 * since the frames need the exact plane of the triangle. */
static void finish_hit(const geom_scene *s, int f, const double o[3], const double d[3], double t, double u, double v,
                       geom_hit *hit) {
  const hexi_mesh *m = s->mesh;
  const double *a = m->vert + 3 * m->tri[3 * f], *b = m->vert + 3 * m->tri[3 * f + 1],
               *c = m->vert + 3 * m->tri[3 * f + 2];
  double e1[3], e2[3], pv[3], tv[3], qv[3];
  hexi_v3_sub(e1, b, a);
  hexi_v3_sub(e2, c, a);
  hexi_v3_cross(pv, d, e2);
  double det = hexi_v3_dot(e1, pv);
  if (fabs(det) > REFINE_DET_MIN) {
    hexi_v3_sub(tv, o, a);
    u = hexi_v3_dot(tv, pv) / det;
    hexi_v3_cross(qv, tv, e1);
    v = hexi_v3_dot(d, qv) / det;
    t = hexi_v3_dot(e2, qv) / det;
  }
  hit->dist = t;
  hit->tri = f;
  hit->u = u;
  hit->v = v;
  hexi_v3_axpy(hit->p, o, t, d);
  face_normal(s, f, hit->n_face);
  smooth_normal(s, f, u, v, hit->n);
}

int geom_ray_first_hit(const geom_scene *s, const double o[3], const double d_in[3], double tmax, geom_hit *hit) {
  double d[3];
  hexi_v3_copy(d, d_in);
  if (hexi_v3_normalize(d) == 0) return 0;
  struct RTCRayHit rh;
  rh.ray.org_x = (float)(o[0] - s->shift[0]);
  rh.ray.org_y = (float)(o[1] - s->shift[1]);
  rh.ray.org_z = (float)(o[2] - s->shift[2]);
  rh.ray.dir_x = (float)d[0];
  rh.ray.dir_y = (float)d[1];
  rh.ray.dir_z = (float)d[2];
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = isfinite(tmax) ? (float)tmax : INFINITY;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  struct RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(s->rtc, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return 0;
  finish_hit(s, (int)rh.hit.primID, o, d, rh.ray.tfar, rh.hit.u, rh.hit.v, hit);
  return 1;
}

void geom_ray_packet(const geom_scene *s, int n, const double *orig, const double *dir, double tmax, geom_hit *hits,
                     int *hit_flag) {
  struct RTCRayHit16 rh __attribute__((aligned(64)));
  int valid[GEOM_PACKET] __attribute__((aligned(64)));
  double d[GEOM_PACKET][3];
  if (n > GEOM_PACKET) n = GEOM_PACKET;
  for (int i = 0; i < GEOM_PACKET; i++) {
    /* Inactive lanes are also made inactive by their data (tnear > tfar, finite origin):
     * on CPUs without 16-wide kernels Embree 3.13 splits the packet into a ray stream
     * that decides activity from tnear <= tfar, not from the valid mask, and its
     * debug assertions (enabled in Debian's build) abort on garbage lanes. */
    valid[i] = 0;
    rh.ray.org_x[i] = rh.ray.org_y[i] = rh.ray.org_z[i] = 0.0f;
    rh.ray.dir_x[i] = rh.ray.dir_y[i] = 0.0f;
    rh.ray.dir_z[i] = 1.0f;
    rh.ray.tnear[i] = 0.0f;
    rh.ray.tfar[i] = -INFINITY;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = (unsigned)i;
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    if (i >= n) continue;
    hexi_v3_copy(d[i], dir + 3 * i);
    if (hexi_v3_normalize(d[i]) == 0) continue;
    valid[i] = -1;
    rh.ray.org_x[i] = (float)(orig[3 * i] - s->shift[0]);
    rh.ray.org_y[i] = (float)(orig[3 * i + 1] - s->shift[1]);
    rh.ray.org_z[i] = (float)(orig[3 * i + 2] - s->shift[2]);
    rh.ray.dir_x[i] = (float)d[i][0];
    rh.ray.dir_y[i] = (float)d[i][1];
    rh.ray.dir_z[i] = (float)d[i][2];
    rh.ray.tnear[i] = 0.0f;
    rh.ray.tfar[i] = isfinite(tmax) ? (float)tmax : INFINITY;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = (unsigned)i;
    rh.ray.flags[i] = 0;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  struct RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, s->rtc, &ctx, &rh);
  for (int i = 0; i < n; i++) {
    hit_flag[i] = valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    if (hit_flag[i])
      finish_hit(s, (int)rh.hit.primID[i], orig + 3 * i, d[i], rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i], &hits[i]);
  }
}

typedef struct rays_job {
  const geom_scene *scene;
  const double *orig, *dir;
  double tmax;
  geom_hit *hits;
  int *flag;
  int nray;
} rays_job;

/* Blocks of whole packets, so the packets (and so the results) do not depend on the thread count. */
static void rays_block(void *ctx, int begin, int end, int worker) {
  rays_job *j = ctx;
  for (int p = begin; p < end; p++) {
    int i = p * GEOM_PACKET, n = j->nray - i < GEOM_PACKET ? j->nray - i : GEOM_PACKET;
    geom_ray_packet(j->scene, n, j->orig + 3 * i, j->dir + 3 * i, j->tmax, j->hits + i, j->flag + i);
  }
}

hexi_status geom_ray_first_hits(const geom_scene *s, int nray, const double *orig, const double *dir, double tmax,
                                int nthread, geom_hit *hits, int *hit_flag, hexi_error *err) {
  if (nray < 0) return hexi_fail(err, HEXI_EINPUT, "negative ray count %d", nray);
  rays_job job = {s, orig, dir, tmax, hits, hit_flag, nray};
  geom_parallel_for((nray + GEOM_PACKET - 1) / GEOM_PACKET, nthread, rays_block, &job);
  return HEXI_OK;
}

/* ---- closest point */

typedef struct closest_query {
  const geom_scene *scene;
  double q[3];
  double best;     /* distance of the best point so far, m */
  int tri;
  double u, v, p[3];
} closest_query;

/* Closest point to p on triangle abc (Ericson, Real-Time Collision Detection,
 * 5.1.5), with its barycentrics (u for b, v for c). */
static void closest_on_triangle(const double p[3], const double a[3], const double b[3], const double c[3],
                                double out[3], double *u_out, double *v_out) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  hexi_v3_sub(ab, b, a);
  hexi_v3_sub(ac, c, a);
  hexi_v3_sub(ap, p, a);
  double d1 = hexi_v3_dot(ab, ap), d2 = hexi_v3_dot(ac, ap);
  double u, v;
  if (d1 <= 0 && d2 <= 0) { u = 0; v = 0; goto out; }
  hexi_v3_sub(bp, p, b);
  double d3 = hexi_v3_dot(ab, bp), d4 = hexi_v3_dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) { u = 1; v = 0; goto out; }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { u = d1 / (d1 - d3); v = 0; goto out; }
  hexi_v3_sub(cp, p, c);
  double d5 = hexi_v3_dot(ab, cp), d6 = hexi_v3_dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) { u = 0; v = 1; goto out; }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) { u = 0; v = d2 / (d2 - d6); goto out; }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    u = 1 - w;
    v = w;
    goto out;
  }
  double denom = 1.0 / (va + vb + vc);
  u = vb * denom;
  v = vc * denom;
out:
  for (int k = 0; k < 3; k++) out[k] = a[k] + u * ab[k] + v * ac[k];
  *u_out = u;
  *v_out = v;
}

/* Relative and absolute slack when shrinking the float query radius, so float
 * rounding never cuts off a triangle as close as the best one. */
#define QUERY_RADIUS_SLACK_REL 1e-6
#define QUERY_RADIUS_SLACK_ABS 1e-9

static bool closest_cb(struct RTCPointQueryFunctionArguments *args) {
  closest_query *cq = args->userPtr;
  const hexi_mesh *m = cq->scene->mesh;
  int f = (int)args->primID;
  double p[3], u, v;
  closest_on_triangle(cq->q, m->vert + 3 * m->tri[3 * f], m->vert + 3 * m->tri[3 * f + 1],
                      m->vert + 3 * m->tri[3 * f + 2], p, &u, &v);
  double dv[3];
  hexi_v3_sub(dv, p, cq->q);
  double dist = hexi_v3_norm(dv);
  if (dist < cq->best) {
    cq->best = dist;
    cq->tri = f;
    cq->u = u;
    cq->v = v;
    hexi_v3_copy(cq->p, p);
    args->query->radius = (float)(dist * (1 + QUERY_RADIUS_SLACK_REL) + QUERY_RADIUS_SLACK_ABS);
    return true;
  }
  return false;
}

int geom_closest_point(const geom_scene *s, const double q[3], double max_dist, geom_hit *hit) {
  closest_query cq;
  cq.scene = s;
  hexi_v3_copy(cq.q, q);
  cq.best = isfinite(max_dist) ? max_dist : INFINITY;
  cq.tri = -1;
  struct RTCPointQuery pq;
  pq.x = (float)(q[0] - s->shift[0]);
  pq.y = (float)(q[1] - s->shift[1]);
  pq.z = (float)(q[2] - s->shift[2]);
  pq.time = 0.0f;
  pq.radius = isfinite(max_dist) ? (float)(max_dist * (1 + QUERY_RADIUS_SLACK_REL) + QUERY_RADIUS_SLACK_ABS)
                                 : INFINITY;
  struct RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(s->rtc, &pq, &ctx, closest_cb, &cq);
  if (cq.tri < 0) return 0;
  hit->dist = cq.best;
  hit->tri = cq.tri;
  hit->u = cq.u;
  hit->v = cq.v;
  hexi_v3_copy(hit->p, cq.p);
  face_normal(s, cq.tri, hit->n_face);
  smooth_normal(s, cq.tri, cq.u, cq.v, hit->n);
  return 1;
}
