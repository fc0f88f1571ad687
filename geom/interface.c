/* One interface sampled: mesh (file or memory) -> contact frames -> nodes on the limb.
 * geom_interface_run and geom_interface_sample are the same two stages (frames, then
 * limb nodes); the file variant only reads and prepares the meshes before each. */
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "geom/geom.h"

void geom_interface_defaults(geom_interface_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->kind = GEOM_INTERFACE_CUFF;
  opt->every_deg = GEOM_INTERFACE_EVERY_DEG;
  opt->from_deg = 0;
  opt->to_deg = 360;
  opt->spacing = GEOM_INTERFACE_SPACING;
  hexi_v3_set(opt->up, 0, 0, 1);
  opt->max_tilt_deg = GEOM_INTERFACE_MAX_TILT_DEG;
  opt->limb_cone.aspect = 1;
  opt->max_gap = GEOM_INTERFACE_MAX_GAP;
  opt->nthread = geom_default_threads();
}

/* ---------------------------------------------------------------- stage progress */

/* Stage progress of one interface (bar.label NULL: none shown). */
typedef struct stages {
  hexi_progress bar;
  int done;  /* stages completed */
} stages;

/* Show progress over total stages, labelled label (which must outlive it), when the
 * interface mesh is large enough for the options' threshold. */
static void stages_begin(stages *s, const geom_interface_options *opt, const hexi_mesh *mesh, const char *label,
                         int total) {
  if (opt->progress_min_triangles <= 0 || mesh->ntri < opt->progress_min_triangles) return;
  hexi_progress_begin(&s->bar, label, total);
  hexi_progress_update(&s->bar, s->done);
}

static void stage_done(stages *s) {
  s->done++;
  if (s->bar.label) hexi_progress_update(&s->bar, s->done);
}

/* Finish the bar: complete on success; after a failure end the bar's line so the
 * error message starts on its own. */
static void stages_end(stages *s, hexi_status status) {
  if (!s->bar.label) return;
  if (status == HEXI_OK)
    hexi_progress_end(&s->bar);
  else if (s->bar.tty && !hexi_log_quiet())
    fputc('\n', stderr);
}

/* Stages of geom_interface_sample: scene, axis fit (cuff without axis), sampling;
 * limb mesh: its scene and the nodes; limb cone: the nodes. */
static int sample_nstage(const geom_interface_options *opt, int has_limb_mesh) {
  return 1 + (opt->kind == GEOM_INTERFACE_CUFF && !opt->has_axis) + 1 + (has_limb_mesh ? 2 : opt->has_limb_cone);
}

/* ---------------------------------------------------------------- options and results */

static hexi_status check_options(const geom_interface_options *opt, int has_limb_mesh, hexi_error *err) {
  if (opt->kind != GEOM_INTERFACE_CUFF && opt->kind != GEOM_INTERFACE_SEAT)
    return hexi_fail(err, HEXI_EINPUT, "interface kind %d is neither a cuff nor a seat", (int)opt->kind);
  if (!opt->name || !opt->name[0])
    return hexi_fail(err, HEXI_EINPUT, "the interface has no name (the prefix of its frame names)");
  if (!(opt->spacing > 0)) return hexi_fail(err, HEXI_EINPUT, "frame spacing %g m must be positive", opt->spacing);
  if (!(opt->every_deg > 0))
    return hexi_fail(err, HEXI_EINPUT, "cuff line step %g deg must be positive", opt->every_deg);
  if (!(opt->max_gap > 0))
    return hexi_fail(err, HEXI_EINPUT, "largest gap to the limb %g m must be positive", opt->max_gap);
  if (!(opt->limb_cone.aspect > 0))
    return hexi_fail(err, HEXI_EINPUT, "limb cone aspect ratio %g must be positive", opt->limb_cone.aspect);
  if (opt->nthread < 1) return hexi_fail(err, HEXI_EINPUT, "thread count %d must be at least 1", opt->nthread);
  if (opt->kind == GEOM_INTERFACE_SEAT && opt->has_cell && !(opt->cell_w > 0 && opt->cell_l > 0))
    return hexi_fail(err, HEXI_EINPUT, "seat cell %g x %g m: width and length must be positive", opt->cell_w,
                     opt->cell_l);
  if (opt->kind == GEOM_INTERFACE_CUFF && opt->has_axis && hexi_v3_norm(opt->axis.d) == 0)
    return hexi_fail(err, HEXI_EINPUT, "cuff axis direction %g,%g,%g is zero; give the direction proximal->distal",
                     opt->axis.d[0], opt->axis.d[1], opt->axis.d[2]);
  if (opt->has_limb_cone && has_limb_mesh)
    return hexi_fail(err, HEXI_EINPUT, "the limb is given both as a mesh and as a cone; give one of them");
  if (opt->has_limb_cone) {
    const geom_limb_cone *c = &opt->limb_cone;
    double axis[3];
    hexi_v3_sub(axis, c->p_distal, c->p_proximal);
    if (!(c->radius_proximal > 0) || !(c->radius_distal > 0))
      return hexi_fail(err, HEXI_EINPUT, "limb cone radii %g and %g m must be positive", c->radius_proximal,
                       c->radius_distal);
    if (!(hexi_v3_norm(axis) > 0))
      return hexi_fail(err, HEXI_EINPUT, "limb cone: the proximal and distal centres %g,%g,%g m are the same point",
                       c->p_proximal[0], c->p_proximal[1], c->p_proximal[2]);
  }
  return HEXI_OK;
}

static void result_init(geom_interface_result *res) {
  memset(res, 0, sizeof *res);
  hexi_frameset_init(&res->set);
  res->fit_radius = res->fit_rms = NAN;
  res->gap_min = res->gap_max = NAN;
}

void geom_interface_result_free(geom_interface_result *res) {
  if (!res) return;
  hexi_frameset_free(&res->set);
  free(res->limb_missed_frame);
  free(res->limb_far_frame);
  result_init(res);
}

/* ---------------------------------------------------------------- the two stages */

/* Stage 1: frames on the interface mesh into res (name, source, kind, max_gap already set). */
static hexi_status sample_frames(const hexi_mesh *mesh, const geom_interface_options *opt,
                                 geom_interface_result *res, stages *pr, hexi_error *err) {
  geom_scene *scene = NULL;
  hexi_status st = geom_scene_create(mesh, &scene, err);
  if (st) return st;
  stage_done(pr);
  if (opt->kind == GEOM_INTERFACE_CUFF) {
    if (opt->has_axis) {
      res->axis = opt->axis;
      hexi_v3_normalize(res->axis.d);
    } else {
      st = geom_fit_axis(scene, &res->axis, &res->fit_radius, &res->fit_rms, err);
      if (st) goto done;
      res->axis_fitted = 1;
      stage_done(pr);
    }
    geom_cuff_options co = {res->name, res->axis, opt->has_front, {0, 0, 0}, opt->every_deg, opt->from_deg,
                            opt->to_deg, opt->spacing, opt->nthread};
    if (opt->has_front) hexi_v3_copy(co.front, opt->front);
    st = geom_cuff_frames(scene, &co, &res->set, &res->stats, err);
  } else {
    geom_seat_options so = {res->name, {opt->up[0], opt->up[1], opt->up[2]}, {1, 0, 0}, opt->rows, opt->cols, 0, 0,
                            opt->max_tilt_deg, opt->nthread};
    if (opt->has_front) hexi_v3_copy(so.front, opt->front);
    if (opt->has_cell) {
      so.cell_w = opt->cell_w;
      so.cell_l = opt->cell_l;
    } else if (!opt->rows) {
      so.cell_w = so.cell_l = opt->spacing;
    }
    st = geom_seat_frames(scene, &so, &res->set, &res->stats, err);
  }
  if (!st) stage_done(pr);
done:
  geom_scene_destroy(scene);
  return st;
}

/* "<interface>: <n> frames <what>: name, name, ... and N more" */
static void warn_frames(const geom_interface_result *res, const int *ids, int n, const char *what) {
  if (!n) return;
  char list[2048] = "";
  size_t len = 0;
  int shown = n < GEOM_INTERFACE_WARN_NAMES ? n : GEOM_INTERFACE_WARN_NAMES;
  for (int i = 0; i < shown && len + 100 < sizeof list; i++)
    len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", res->set.frame[ids[i]].name);
  if (n > shown) snprintf(list + len, sizeof list - len, " ... and %d more", n - shown);
  hexi_warn("%s: %d frames %s: %s", res->name, n, what, list);
}

/* Stage 2: every frame's node on limb_mesh or on opt->limb_cone (nothing when neither). */
static hexi_status limb_nodes(const hexi_mesh *limb_mesh, const geom_interface_options *opt,
                              geom_interface_result *res, stages *pr, hexi_error *err) {
  if (!limb_mesh && !opt->has_limb_cone) return HEXI_OK;
  geom_scene *limb_scene = NULL;
  geom_limb_cone cone = opt->limb_cone;
  geom_limb limb = {NULL, NULL};
  hexi_status st = HEXI_OK;
  if (limb_mesh) {
    if ((st = geom_scene_create(limb_mesh, &limb_scene, err))) return st;
    stage_done(pr);
    limb.scene = limb_scene;
  } else {
    if (opt->has_front) hexi_v3_copy(cone.u, opt->front);
    else if (opt->kind == GEOM_INTERFACE_CUFF) hexi_v3_copy(cone.u, res->stats.ref);
    else hexi_v3_set(cone.u, 1, 0, 0);
    limb.cone = &cone;
  }
  int n = res->set.nframe;
  res->limb_missed_frame = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  res->limb_far_frame = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  if (!res->limb_missed_frame || !res->limb_far_frame) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "out of memory for the limb nodes of %d frames", n);
    goto done;
  }
  st = geom_limb_nodes(&limb, opt->max_gap, opt->nthread, &res->set, 0, &res->nlimb_missed, &res->nlimb_far,
                       res->limb_missed_frame, res->limb_far_frame, n, err);
  if (st) goto done;
  stage_done(pr);
  if (n > 0 && res->nlimb_missed == n) {
    st = hexi_fail(err, HEXI_EINPUT,
                   "%s: the ray along n from every one of the %d frames of %s misses the limb; give the limb worn in "
                   "this interface, in the same coordinates%s",
                   limb_mesh ? limb_mesh->source : "limb cone", n, res->source,
                   limb_mesh ? " and unit" : " (centres in m)");
    goto done;
  }
  res->has_limb = 1;
  for (int i = 0; i < n; i++) {
    double gap = res->set.frame[i].gap;
    if (i == 0 || gap < res->gap_min) res->gap_min = gap;
    if (i == 0 || gap > res->gap_max) res->gap_max = gap;
  }
  if (!res->nlimb_missed) {
    free(res->limb_missed_frame);
    res->limb_missed_frame = NULL;
  }
  if (!res->nlimb_far) {
    free(res->limb_far_frame);
    res->limb_far_frame = NULL;
  }
  char what[128];
  warn_frames(res, res->limb_missed_frame, res->nlimb_missed, "have no limb along their normal (closest point used)");
  snprintf(what, sizeof what, "are farther than the largest gap %.1f mm from the limb", 1e3 * opt->max_gap);
  warn_frames(res, res->limb_far_frame, res->nlimb_far, what);
done:
  geom_scene_destroy(limb_scene);
  return st;
}

/* res ready for the stages: empty, named, with its source. */
static void result_begin(geom_interface_result *res, const geom_interface_options *opt, const char *source) {
  snprintf(res->name, sizeof res->name, "%s", opt->name);
  snprintf(res->source, sizeof res->source, "%s", source);
  res->kind = opt->kind;
  res->max_gap = opt->max_gap;
}

/* ---------------------------------------------------------------- the calls */

hexi_status geom_interface_sample(const hexi_mesh *mesh, const hexi_mesh *limb_mesh,
                                  const geom_interface_options *opt, geom_interface_result *res, hexi_error *err) {
  result_init(res);
  if (!mesh) return hexi_fail(err, HEXI_EINPUT, "no interface mesh given");
  hexi_status st = check_options(opt, limb_mesh != NULL, err);
  if (st) return st;
  result_begin(res, opt, mesh->source);
  stages pr = {0};
  stages_begin(&pr, opt, mesh, mesh->source, sample_nstage(opt, limb_mesh != NULL));
  st = sample_frames(mesh, opt, res, &pr, err);
  if (!st) st = limb_nodes(limb_mesh, opt, res, &pr, err);
  stages_end(&pr, st);
  if (st) geom_interface_result_free(res);
  return st;
}

/* Read a mesh (implausible extents refused: frames on a mis-scaled mesh are
 * meaningless) and make it fit for sampling, one stage each. The first mesh read (the
 * interface) starts the progress over total stages when it is large. */
static hexi_status load_mesh(const char *path, const char *unit, const char *part, const geom_interface_options *opt,
                             int total, hexi_mesh **mesh, stages *pr, hexi_error *err) {
  cadin_mesh_options mo = {unit, part, 1};
  hexi_status st = cadin_mesh_load(path, &mo, mesh, err);
  if (st) return st;
  if (pr->done == 0) stages_begin(pr, opt, *mesh, path, total);
  stage_done(pr);
  if ((st = geom_mesh_prepare(*mesh, err))) return st;
  stage_done(pr);
  return HEXI_OK;
}

/* A path's base name without its extension. */
static void base_name(const char *path, char *out, size_t size) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(out, size, "%s", b);
  char *dot = strrchr(out, '.');
  if (dot && dot != out) *dot = '\0';
}

hexi_status geom_interface_run(const geom_interface_files *files, const geom_interface_options *opt,
                               geom_interface_result *res, hexi_error *err) {
  result_init(res);
  if (!files->mesh_path || !files->mesh_path[0]) return hexi_fail(err, HEXI_EINPUT, "no interface mesh file given");
  geom_interface_options o = *opt;
  char name[sizeof res->name];
  if (!o.name) {
    base_name(files->mesh_path, name, sizeof name);
    o.name = name;
  }
  int has_limb_mesh = files->limb_path != NULL;
  hexi_status st = check_options(&o, has_limb_mesh, err);
  if (st) return st;
  result_begin(res, &o, files->mesh_path);
  hexi_mesh *mesh = NULL, *limb_mesh = NULL;
  stages pr = {0};
  /* as geom_interface_sample, with each mesh read and prepared before its stage */
  int total = 2 + 2 * has_limb_mesh + sample_nstage(&o, has_limb_mesh);
  if ((st = load_mesh(files->mesh_path, files->unit, files->part, &o, total, &mesh, &pr, err))) goto done;
  if ((st = sample_frames(mesh, &o, res, &pr, err))) goto done;
  if (has_limb_mesh && (st = load_mesh(files->limb_path, files->limb_unit, NULL, &o, total, &limb_mesh, &pr, err)))
    goto done;
  st = limb_nodes(limb_mesh, &o, res, &pr, err);
done:
  stages_end(&pr, st);
  if (st) geom_interface_result_free(res);
  hexi_mesh_free(limb_mesh);
  hexi_mesh_free(mesh);
  return st;
}
