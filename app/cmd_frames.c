/* hexi frames MESH (--cuff | --seat) [options] -o frames.csv: contact frames on
 * an interface surface exported from CAD, optionally with their nodes on the limb. */
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "cad_in/cad_in.h"
#include "geom/geom.h"
#include "reports/reports.h"

#define FRAMES_REPORT_NAMES 20 /* frames named in a warning before "... and N more" */

/* Read a mesh and make it ready for sampling. Every mesh the command samples or
 * projects onto comes through here (the interface and the limb). */
static hexi_status load_and_prepare_mesh(const char *path, const char *unit, const char *part, hexi_mesh **mesh,
                                         hexi_error *err) {
  cadin_mesh_options mo = {unit, part};
  return cadin_mesh_load(path, &mo, mesh, err);
}

/* "ROWSxCOLS" with both positive. */
static int parse_grid(const char *s, int *rows, int *cols) {
  char *end;
  long r = strtol(s, &end, 10);
  if (end == s || (*end != 'x' && *end != 'X')) return 0;
  const char *c0 = end + 1;
  long c = strtol(c0, &end, 10);
  if (end == c0 || *end) return 0;
  if (r < 1 || c < 1 || r > 100000 || c > 100000) return 0;
  *rows = (int)r;
  *cols = (int)c;
  return 1;
}

/* Interface name from a path: the base name without its extension. */
static void base_name(const char *path, char *out, size_t size) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(out, size, "%s", b);
  char *dot = strrchr(out, '.');
  if (dot && dot != out) *dot = '\0';
}

static void warn_names(const hexi_frameset *set, const int *ids, int n, const char *what) {
  if (!n) return;
  char list[2048] = "";
  size_t len = 0;
  int shown = n < FRAMES_REPORT_NAMES ? n : FRAMES_REPORT_NAMES;
  for (int i = 0; i < shown && len + 100 < sizeof list; i++)
    len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", set->frame[ids[i]].name);
  if (n > shown) snprintf(list + len, sizeof list - len, " ... and %d more", n - shown);
  hexi_warn("%d frames %s: %s", n, what, list);
}

int cmd_frames(int argc, char **argv) {
  int cuff = 0, seat = 0;
  const char *out = NULL, *name = NULL, *unit = NULL, *part = NULL, *grid = NULL, *limb_path = NULL,
             *limb_unit = NULL;
  double axis[6], front[3], up[3] = {0, 0, 1}, cell[2] = {0, 0}, limb_cone[8];
  double every = 15, spacing = 0.018, from = 0, to = 360, max_gap = 0.02, limb_aspect = 1, max_tilt = 60;
  int has_axis = 0, has_front = 0, has_grid = 0, has_cell = 0, has_cone = 0, has_spacing = 0, has_from = 0,
      has_to = 0, has_every = 0, has_up = 0;
  int nthread = geom_default_threads();
  const cli_opt opts[] = {
      {"cuff", CLI_FLAG, &cuff, 0, NULL, NULL, NULL, "sample a cuff: lines about its axis"},
      {"seat", CLI_FLAG, &seat, 0, NULL, NULL, NULL, "sample a seat: a grid over its load-bearing surface"},
      {"output", CLI_STRING, &out, 0, "FILE", NULL, NULL, "frames CSV to write (-o FILE; required)"},
      {"name", CLI_STRING, &name, 0, "INTERFACE", NULL, "the mesh file's base name", "interface name, prefix of frame names"},
      {"unit", CLI_STRING, &unit, 0, "mm|cm|m|in", NULL, "the file's own unit (mm for STL/OBJ/PLY/OFF)",
       "unit of the mesh coordinates"},
      {"part", CLI_STRING, &part, 0, "NAME", NULL, "all parts merged", "sample only the named part"},
      {"axis", CLI_DOUBLES, axis, 6, "PX,PY,PZ,DX,DY,DZ", "m", "fitted (least-squares cylinder/cone)",
       "cuff axis: a point inside the cuff and the direction proximal->distal", &has_axis},
      {"front", CLI_DOUBLES, front, 3, "DX,DY,DZ", NULL, "cuff: the middle of the largest opening, else +x; seat: +x",
       "cuff: 0 deg direction of the lines; seat: the seat's front (towards the knees)", &has_front},
      {"every", CLI_DOUBLE, &every, 0, "DEG", "deg", "15", "cuff: angle between lines", &has_every},
      {"from", CLI_DOUBLE, &from, 0, "DEG", "deg", "0", "cuff: angle of the first line", &has_from},
      {"to", CLI_DOUBLE, &to, 0, "DEG", "deg", "360 (all round)", "cuff: largest line angle", &has_to},
      {"spacing", CLI_DOUBLE, &spacing, 0, "M", "m", "0.018",
       "cuff: frame spacing along a line (along the axis); seat: square cell size without --grid/--cell", &has_spacing},
      {"grid", CLI_STRING, &grid, 0, "ROWSxCOLS", NULL, "from --cell or --spacing",
       "seat: grid of rows (front->rear) by columns", &has_grid},
      {"cell", CLI_DOUBLES, cell, 2, "W,L", "m", "the seat's extent divided by the grid",
       "seat: cell width (across) and length (along the seat), grid centred on the seat", &has_cell},
      {"up", CLI_DOUBLES, up, 3, "DX,DY,DZ", NULL, "0,0,1", "seat: direction towards the thigh", &has_up},
      {"max-tilt", CLI_DOUBLE, &max_tilt, 0, "DEG", "deg", "60",
       "seat: surfaces tilted more than this from --up do not bear load"},
      {"limb", CLI_STRING, &limb_path, 0, "MESH", NULL, NULL, "limb surface: give each frame its human node"},
      {"limb-unit", CLI_STRING, &limb_unit, 0, "mm|cm|m|in", NULL, "the limb file's own unit", "unit of the limb mesh"},
      {"limb-cone", CLI_DOUBLES, limb_cone, 8, "X0,Y0,Z0,X1,Y1,Z1,R0,R1", "m", NULL,
       "parametric limb: proximal and distal centres and radii of a truncated cone", &has_cone},
      {"limb-aspect", CLI_DOUBLE, &limb_aspect, 0, "RATIO", NULL, "1",
       "parametric limb: semi-axis ratio (across / along the 0 deg direction) of the elliptic sections"},
      {"max-gap", CLI_DOUBLE, &max_gap, 0, "M", "m", "0.02",
       "frames whose gap to the limb exceeds this are reported; rays start this far behind the surface"},
      {"threads", CLI_INT, &nthread, 0, "N", NULL, "the machine's cores", "threads for sampling"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("frames", "MESH (--cuff | --seat) [options] -o frames.csv",
                     "Place contact frames on an interface surface (all coordinates in metres in the CSV).\n"
                     "Cuff: lines about the axis every --every deg, frames every --spacing along each line,\n"
                     "n towards the axis (into the limb), t along the axis, b = n x t.\n"
                     "Seat: a grid over the load-bearing surface, n towards the thigh, t towards the rear.",
                     opts, argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  if (cuff + seat != 1) {
    fprintf(stderr, "hexi frames: give exactly one of --cuff and --seat\n");
    return 2;
  }
  if (!out) {
    fprintf(stderr, "hexi frames: give the output file with -o frames.csv\n");
    return 2;
  }
  int rows = 0, cols = 0;
  if (has_grid && !parse_grid(grid, &rows, &cols)) {
    fprintf(stderr, "hexi frames: --grid '%s' must be ROWSxCOLS with both positive, e.g. 40x20\n", grid);
    return 2;
  }
  if (has_cell && !(cell[0] > 0 && cell[1] > 0)) {
    fprintf(stderr, "hexi frames: --cell %g,%g m: width and length must be positive\n", cell[0], cell[1]);
    return 2;
  }
  if (!(spacing > 0) || !(every > 0) || !(max_gap > 0) || !(limb_aspect > 0) || nthread < 1) {
    fprintf(stderr, "hexi frames: --spacing, --every, --max-gap, --limb-aspect and --threads must be positive\n");
    return 2;
  }
  if (limb_path && has_cone) {
    fprintf(stderr, "hexi frames: give either --limb MESH or --limb-cone, not both\n");
    return 2;
  }
  if (cuff && (has_grid || has_cell || has_up)) {
    fprintf(stderr, "hexi frames: --grid, --cell and --up are for --seat\n");
    return 2;
  }
  if (seat && (has_axis || has_every || has_from || has_to)) {
    fprintf(stderr, "hexi frames: --axis, --every, --from and --to are for --cuff\n");
    return 2;
  }

  hexi_error err;
  hexi_error_clear(&err);
  hexi_mesh *mesh = NULL, *limb_mesh = NULL;
  geom_scene *scene = NULL, *limb_scene = NULL;
  hexi_frameset set;
  hexi_frameset_init(&set);
  geom_sample_stats st;
  int *miss_ids = NULL, *far_ids = NULL;
  char iface[96];
  if (name)
    snprintf(iface, sizeof iface, "%s", name);
  else
    base_name(pos[0], iface, sizeof iface);

  if (load_and_prepare_mesh(pos[0], unit, part, &mesh, &err)) goto fail;
  if (geom_scene_create(mesh, &scene, &err)) goto fail;

  geom_axis ax;
  double fit_radius = 0, fit_rms = 0;
  if (cuff) {
    if (has_axis) {
      hexi_v3_set(ax.p, axis[0], axis[1], axis[2]);
      hexi_v3_set(ax.d, axis[3], axis[4], axis[5]);
      if (hexi_v3_normalize(ax.d) == 0) {
        hexi_fail(&err, HEXI_EINPUT, "--axis: the direction DX,DY,DZ is zero");
        goto fail;
      }
    } else if (geom_fit_axis(scene, &ax, &fit_radius, &fit_rms, &err)) {
      goto fail;
    }
    geom_cuff_options co = {iface, ax, has_front, {0, 0, 0}, every, from, to, spacing, nthread};
    if (has_front) hexi_v3_copy(co.front, front);
    if (geom_cuff_frames(scene, &co, &set, &st, &err)) goto fail;
  } else {
    geom_seat_options so = {iface, {up[0], up[1], up[2]}, {1, 0, 0}, rows, cols, 0, 0, max_tilt, nthread};
    if (has_front) hexi_v3_copy(so.front, front);
    if (has_cell) {
      so.cell_w = cell[0];
      so.cell_l = cell[1];
    } else if (!has_grid) {
      so.cell_w = so.cell_l = spacing;
    }
    if (geom_seat_frames(scene, &so, &set, &st, &err)) goto fail;
  }

  int nmiss = 0, nfar = 0;
  double gap_lo = INFINITY, gap_hi = -INFINITY;
  if (limb_path || has_cone) {
    geom_limb_cone cone;
    geom_limb limb = {NULL, NULL};
    if (limb_path) {
      if (load_and_prepare_mesh(limb_path, limb_unit, NULL, &limb_mesh, &err)) goto fail;
      if (geom_scene_create(limb_mesh, &limb_scene, &err)) goto fail;
      limb.scene = limb_scene;
    } else {
      hexi_v3_set(cone.p_proximal, limb_cone[0], limb_cone[1], limb_cone[2]);
      hexi_v3_set(cone.p_distal, limb_cone[3], limb_cone[4], limb_cone[5]);
      cone.radius_proximal = limb_cone[6];
      cone.radius_distal = limb_cone[7];
      cone.aspect = limb_aspect;
      if (cuff) hexi_v3_copy(cone.u, st.ref);
      else hexi_v3_set(cone.u, 1, 0, 0);
      if (has_front) hexi_v3_copy(cone.u, front);
      double axv[3];
      hexi_v3_sub(axv, cone.p_distal, cone.p_proximal);
      if (!(cone.radius_proximal > 0) || !(cone.radius_distal > 0) || hexi_v3_norm(axv) == 0) {
        hexi_fail(&err, HEXI_EINPUT, "--limb-cone: the radii must be positive and the two centres distinct");
        goto fail;
      }
      limb.cone = &cone;
    }
    miss_ids = malloc(sizeof(int) * FRAMES_REPORT_NAMES);
    far_ids = malloc(sizeof(int) * FRAMES_REPORT_NAMES);
    if (!miss_ids || !far_ids) {
      hexi_fail(&err, HEXI_ECOMPUTE, "out of memory");
      goto fail;
    }
    if (geom_limb_nodes(&limb, max_gap, nthread, &set, 0, &nmiss, &nfar, miss_ids, far_ids, FRAMES_REPORT_NAMES,
                        &err))
      goto fail;
    for (int i = 0; i < set.nframe; i++) {
      if (set.frame[i].gap < gap_lo) gap_lo = set.frame[i].gap;
      if (set.frame[i].gap > gap_hi) gap_hi = set.frame[i].gap;
    }
    char what[128];
    warn_names(&set, miss_ids, nmiss, "have no limb along their normal (closest point used)");
    snprintf(what, sizeof what, "are farther than --max-gap %.1f mm from the limb", 1e3 * max_gap);
    warn_names(&set, far_ids, nfar, what);
  }

  if (report_frames_csv(&set, out, &err)) goto fail;

  printf("interface   %s (%s)\n", iface, pos[0]);
  if (cuff) {
    printf("frames      %d on %d lines (%d lines skipped: no surface; %d frames missed)\n", set.nframe,
           st.nline - st.nline_skipped, st.nline_skipped, st.nmissed);
    if (has_axis)
      printf("axis        given: point %.4f %.4f %.4f m, direction %.4f %.4f %.4f\n", ax.p[0], ax.p[1], ax.p[2],
             ax.d[0], ax.d[1], ax.d[2]);
    else
      printf("axis        fitted: point %.4f %.4f %.4f m, direction %.4f %.4f %.4f, radius %.2f mm (rms %.3f mm)\n",
             ax.p[0], ax.p[1], ax.p[2], ax.d[0], ax.d[1], ax.d[2], 1e3 * fit_radius, 1e3 * fit_rms);
    printf("0 deg       along %.4f %.4f %.4f\n", st.ref[0], st.ref[1], st.ref[2]);
  } else {
    printf("frames      %d in %d rows (%d cells dropped: outside the load-bearing surface)\n", set.nframe, st.nline,
           st.nmissed);
  }
  printf("area        %.2f cm^2\n", 1e4 * st.area);
  if (limb_path || has_cone)
    printf("limb        gap %.2f .. %.2f mm; %d frames without limb along n, %d beyond %.1f mm\n", 1e3 * gap_lo,
           1e3 * gap_hi, nmiss, nfar, 1e3 * max_gap);
  printf("wrote       %s\n", out);
  rc = 0;
  goto done;
fail:
  rc = cli_report("frames", &err);
done:
  free(miss_ids);
  free(far_ids);
  hexi_frameset_free(&set);
  geom_scene_destroy(limb_scene);
  geom_scene_destroy(scene);
  hexi_mesh_free(limb_mesh);
  hexi_mesh_free(mesh);
  return rc;
}
