/* Sampling one interface: the pipeline behind `hexi frames` and `hexi demo`. */
#include "app/frames_job.h"

#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "cad_in/cad_in.h"

#define FRAMES_REPORT_NAMES 20 /* frames named in a warning before "... and N more" */

void frames_job_defaults(frames_job *job) {
  memset(job, 0, sizeof *job);
  job->every = 15;
  job->from = 0;
  job->to = 360;
  job->spacing = 0.018;
  hexi_v3_set(job->up, 0, 0, 1);
  job->max_tilt = 60;
  job->limb_aspect = 1;
  job->max_gap = 0.02;
  job->nthread = geom_default_threads();
}

/* Stage progress of one job on a large mesh (pr->label NULL: none shown). */
static void stage_done(hexi_progress *pr, int *stage) {
  ++*stage;
  if (pr->label) hexi_progress_update(pr, *stage);
}

/* Load a mesh and make it fit for sampling (repair with a warning). Implausible
 * extents are refused: frames on a mis-scaled mesh are meaningless. Once the
 * interface mesh (first load, *stage 0) is read, a large one starts the stage
 * progress pr for nstage stages. */
static hexi_status load_and_prepare_mesh(const char *path, const char *unit, const char *part, hexi_mesh **mesh,
                                         hexi_progress *pr, int nstage, int *stage, hexi_error *err) {
  cadin_mesh_options mo = {unit, part, 1};
  if (cadin_mesh_load(path, &mo, mesh, err)) return err->status;
  if (*stage == 0 && (*mesh)->ntri >= CLI_PROGRESS_MIN_TRIANGLES) {
    hexi_progress_begin(pr, path, nstage);
    hexi_progress_update(pr, 0);
  }
  stage_done(pr, stage);
  if (geom_mesh_prepare(*mesh, err)) {
    hexi_mesh_free(*mesh);
    *mesh = NULL;
    return err->status;
  }
  return HEXI_OK;
}

/* Interface name from a path: the base name without its extension. */
static void base_name(const char *path, char *out, size_t size) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(out, size, "%s", b);
  char *dot = strrchr(out, '.');
  if (dot && dot != out) *dot = '\0';
}

static void warn_names(const char *iface, const hexi_frameset *set, const int *ids, int n, const char *what) {
  if (!n) return;
  char list[2048] = "";
  size_t len = 0;
  int shown = n < FRAMES_REPORT_NAMES ? n : FRAMES_REPORT_NAMES;
  for (int i = 0; i < shown && len + 100 < sizeof list; i++)
    len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", set->frame[ids[i]].name);
  if (n > shown) snprintf(list + len, sizeof list - len, " ... and %d more", n - shown);
  hexi_warn("%s: %d frames %s: %s", iface, n, what, list);
}

static hexi_status check_job(const frames_job *job, hexi_error *err) {
  if (job->has_cell && !(job->cell[0] > 0 && job->cell[1] > 0))
    return hexi_fail(err, HEXI_EINPUT, "--cell %g,%g m: width and length must be positive", job->cell[0], job->cell[1]);
  if (!(job->spacing > 0) || !(job->every > 0) || !(job->max_gap > 0) || !(job->limb_aspect > 0) || job->nthread < 1)
    return hexi_fail(err, HEXI_EINPUT, "--spacing, --every, --max-gap, --limb-aspect and --threads must be positive");
  if (job->limb_path && job->has_cone)
    return hexi_fail(err, HEXI_EINPUT, "give either --limb MESH or --limb-cone, not both");
  return HEXI_OK;
}

hexi_status frames_job_run(const frames_job *job, frames_result *res, hexi_error *err) {
  memset(res, 0, sizeof *res);
  hexi_frameset_init(&res->set);
  if (check_job(job, err)) return err->status;
  hexi_mesh *mesh = NULL, *limb_mesh = NULL;
  geom_scene *scene = NULL, *limb_scene = NULL;
  int *miss_ids = NULL, *far_ids = NULL;
  if (job->name)
    snprintf(res->iface, sizeof res->iface, "%s", job->name);
  else
    base_name(job->mesh_path, res->iface, sizeof res->iface);

  /* stages: read, repair, acceleration structures, axis fit (when fitted), sampling; limb mesh: read,
   * repair, acceleration structures, nodes; parametric limb: nodes */
  hexi_progress pr = {0};
  int stage = 0, nstage = 3 + (!job->seat && !job->has_axis) + 1 + (job->limb_path ? 4 : job->has_cone);
  if (load_and_prepare_mesh(job->mesh_path, job->unit, job->part, &mesh, &pr, nstage, &stage, err)) goto done;
  stage_done(&pr, &stage);
  if (geom_scene_create(mesh, &scene, err)) goto done;
  stage_done(&pr, &stage);

  if (!job->seat) {
    if (job->has_axis) {
      hexi_v3_set(res->ax.p, job->axis[0], job->axis[1], job->axis[2]);
      hexi_v3_set(res->ax.d, job->axis[3], job->axis[4], job->axis[5]);
      if (hexi_v3_normalize(res->ax.d) == 0) {
        hexi_fail(err, HEXI_EINPUT, "--axis: the direction DX,DY,DZ is zero");
        goto done;
      }
    } else {
      if (geom_fit_axis(scene, &res->ax, &res->fit_radius, &res->fit_rms, err)) goto done;
      stage_done(&pr, &stage);
    }
    geom_cuff_options co = {res->iface, res->ax, job->has_front, {0, 0, 0}, job->every, job->from, job->to,
                            job->spacing, job->nthread};
    if (job->has_front) hexi_v3_copy(co.front, job->front);
    if (geom_cuff_frames(scene, &co, &res->set, &res->st, err)) goto done;
    stage_done(&pr, &stage);
  } else {
    geom_seat_options so = {res->iface, {job->up[0], job->up[1], job->up[2]}, {1, 0, 0}, job->rows, job->cols, 0, 0,
                            job->max_tilt, job->nthread};
    if (job->has_front) hexi_v3_copy(so.front, job->front);
    if (job->has_cell) {
      so.cell_w = job->cell[0];
      so.cell_l = job->cell[1];
    } else if (!job->rows) {
      so.cell_w = so.cell_l = job->spacing;
    }
    if (geom_seat_frames(scene, &so, &res->set, &res->st, err)) goto done;
    stage_done(&pr, &stage);
  }

  res->gap_lo = INFINITY;
  res->gap_hi = -INFINITY;
  if (job->limb_path || job->has_cone) {
    geom_limb_cone cone;
    geom_limb limb = {NULL, NULL};
    if (job->limb_path) {
      if (load_and_prepare_mesh(job->limb_path, job->limb_unit, NULL, &limb_mesh, &pr, nstage, &stage, err))
        goto done;
      stage_done(&pr, &stage);
      if (geom_scene_create(limb_mesh, &limb_scene, err)) goto done;
      stage_done(&pr, &stage);
      limb.scene = limb_scene;
    } else {
      const double *c = job->limb_cone;
      hexi_v3_set(cone.p_proximal, c[0], c[1], c[2]);
      hexi_v3_set(cone.p_distal, c[3], c[4], c[5]);
      cone.radius_proximal = c[6];
      cone.radius_distal = c[7];
      cone.aspect = job->limb_aspect;
      if (!job->seat) hexi_v3_copy(cone.u, res->st.ref);
      else hexi_v3_set(cone.u, 1, 0, 0);
      if (job->has_front) hexi_v3_copy(cone.u, job->front);
      double axv[3];
      hexi_v3_sub(axv, cone.p_distal, cone.p_proximal);
      if (!(cone.radius_proximal > 0) || !(cone.radius_distal > 0) || hexi_v3_norm(axv) == 0) {
        hexi_fail(err, HEXI_EINPUT, "--limb-cone: the radii must be positive and the two centres distinct");
        goto done;
      }
      limb.cone = &cone;
    }
    miss_ids = malloc(sizeof(int) * FRAMES_REPORT_NAMES);
    far_ids = malloc(sizeof(int) * FRAMES_REPORT_NAMES);
    if (!miss_ids || !far_ids) {
      hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
      goto done;
    }
    if (geom_limb_nodes(&limb, job->max_gap, job->nthread, &res->set, 0, &res->nmiss, &res->nfar, miss_ids, far_ids,
                        FRAMES_REPORT_NAMES, err))
      goto done;
    stage_done(&pr, &stage);
    if (res->set.nframe > 0 && res->nmiss == res->set.nframe) {
      hexi_fail(err, HEXI_EINPUT,
                "%s: the ray along n from every one of the %d frames of %s misses the limb; give the limb worn in "
                "this interface, in the same coordinates%s",
                job->limb_path ? job->limb_path : "--limb-cone", res->set.nframe, job->mesh_path,
                job->limb_path ? " and unit (--limb-unit)" : " (centres X0,Y0,Z0 and X1,Y1,Z1 in m)");
      goto done;
    }
    res->has_limb = 1;
    for (int i = 0; i < res->set.nframe; i++) {
      if (res->set.frame[i].gap < res->gap_lo) res->gap_lo = res->set.frame[i].gap;
      if (res->set.frame[i].gap > res->gap_hi) res->gap_hi = res->set.frame[i].gap;
    }
    char what[128];
    warn_names(res->iface, &res->set, miss_ids, res->nmiss, "have no limb along their normal (closest point used)");
    snprintf(what, sizeof what, "are farther than --max-gap %.1f mm from the limb", 1e3 * job->max_gap);
    warn_names(res->iface, &res->set, far_ids, res->nfar, what);
  }
  if (pr.label) hexi_progress_end(&pr);
done:
  if (pr.label && err->status && pr.tty && !hexi_log_quiet()) fputc('\n', stderr); /* end the bar */
  free(miss_ids);
  free(far_ids);
  geom_scene_destroy(limb_scene);
  geom_scene_destroy(scene);
  hexi_mesh_free(limb_mesh);
  hexi_mesh_free(mesh);
  return err->status;
}

void frames_result_print(const frames_job *job, const frames_result *res, FILE *fp) {
  const geom_sample_stats *st = &res->st;
  const geom_axis *ax = &res->ax;
  fprintf(fp, "interface   %s (%s)\n", res->iface, job->mesh_path);
  if (!job->seat) {
    fprintf(fp, "frames      %d on %d lines (%d lines skipped: no surface; %d frames missed)\n", res->set.nframe,
            st->nline - st->nline_skipped, st->nline_skipped, st->nmissed);
    if (job->has_axis)
      fprintf(fp, "axis        given: point %.4f %.4f %.4f m, direction %.4f %.4f %.4f\n", ax->p[0], ax->p[1],
              ax->p[2], ax->d[0], ax->d[1], ax->d[2]);
    else
      fprintf(fp,
              "axis        fitted: point %.4f %.4f %.4f m, direction %.4f %.4f %.4f, radius %.2f mm (rms %.3f mm)\n",
              ax->p[0], ax->p[1], ax->p[2], ax->d[0], ax->d[1], ax->d[2], 1e3 * res->fit_radius, 1e3 * res->fit_rms);
    fprintf(fp, "0 deg       along %.4f %.4f %.4f\n", st->ref[0], st->ref[1], st->ref[2]);
  } else {
    fprintf(fp, "frames      %d in %d rows (%d cells dropped: outside the load-bearing surface)\n", res->set.nframe,
            st->nline, st->nmissed);
  }
  fprintf(fp, "area        %.2f cm^2\n", 1e4 * st->area);
  if (res->has_limb)
    fprintf(fp, "limb        gap %.2f .. %.2f mm; %d frames without limb along n, %d beyond %.1f mm\n",
            1e3 * res->gap_lo, 1e3 * res->gap_hi, res->nmiss, res->nfar, 1e3 * job->max_gap);
}

void frames_result_free(frames_result *res) { hexi_frameset_free(&res->set); }
