/* hexi frames MESH (--cuff | --seat) [options] -o frames.csv: contact frames on
 * an interface surface exported from CAD, optionally with their nodes on the limb. */
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "geom/geom.h"
#include "reports/reports.h"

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

int cmd_frames(int argc, char **argv) {
  geom_interface_options opt;
  geom_interface_defaults(&opt);
  geom_interface_files files = {NULL};
  int cuff = 0, seat = 0;
  const char *out = NULL, *grid = NULL;
  double axis[6] = {0}, cell[2] = {0}, cone[8] = {0}; /* --axis, --cell, --limb-cone as typed */
  int has_grid = 0, has_spacing = 0, has_from = 0, has_to = 0, has_every = 0, has_up = 0;
  const cli_opt opts[] = {
      {"cuff", CLI_FLAG, &cuff, 0, NULL, NULL, NULL, "sample a cuff: lines about its axis"},
      {"seat", CLI_FLAG, &seat, 0, NULL, NULL, NULL, "sample a seat: a grid over its load-bearing surface"},
      CLI_OPT_OUTPUT(&out, "FILE", NULL, "frames CSV to write (required)"),
      {"name", CLI_STRING, &opt.name, 0, "INTERFACE", NULL, "the mesh file's base name",
       "interface name, prefix of frame names"},
      {"unit", CLI_STRING, &files.unit, 0, "mm|cm|m|in", NULL, "the file's own unit (mm for STL/OBJ/PLY/OFF)",
       "unit of the mesh coordinates"},
      {"part", CLI_STRING, &files.part, 0, "NAME", NULL, "all parts merged", "sample only the named part"},
      {"axis", CLI_DOUBLES, axis, 6, "PX,PY,PZ,DX,DY,DZ", "m", "fitted (least-squares cylinder/cone)",
       "cuff axis: a point inside the cuff and the direction proximal->distal", &opt.has_axis},
      {"front", CLI_DOUBLES, opt.front, 3, "DX,DY,DZ", NULL,
       "cuff: the middle of the largest opening, else +x; seat: +x",
       "cuff: 0 deg direction of the lines; seat: the seat's front (towards the knees)", &opt.has_front},
      {"every", CLI_DOUBLE, &opt.every_deg, 0, "DEG", "deg", "15", "cuff: angle between lines", &has_every},
      {"from", CLI_DOUBLE, &opt.from_deg, 0, "DEG", "deg", "0", "cuff: angle of the first line", &has_from},
      {"to", CLI_DOUBLE, &opt.to_deg, 0, "DEG", "deg", "360 (all round)", "cuff: largest line angle", &has_to},
      {"spacing", CLI_DOUBLE, &opt.spacing, 0, "M", "m", "0.018",
       "cuff: frame spacing along a line (along the axis); seat: square cell size without --grid/--cell",
       &has_spacing},
      {"grid", CLI_STRING, &grid, 0, "ROWSxCOLS", NULL, "from --cell or --spacing",
       "seat: grid of rows (front->rear) by columns", &has_grid},
      {"cell", CLI_DOUBLES, cell, 2, "W,L", "m", "the seat's extent divided by the grid",
       "seat: cell width (across) and length (along the seat), grid centred on the seat", &opt.has_cell},
      {"up", CLI_DOUBLES, opt.up, 3, "DX,DY,DZ", NULL, "0,0,1", "seat: direction towards the thigh", &has_up},
      {"max-tilt", CLI_DOUBLE, &opt.max_tilt_deg, 0, "DEG", "deg", "60",
       "seat: surfaces tilted more than this from --up do not bear load"},
      {"limb", CLI_STRING, &files.limb_path, 0, "MESH", NULL, "none", "limb surface: give each frame its human node"},
      {"limb-unit", CLI_STRING, &files.limb_unit, 0, "mm|cm|m|in", NULL, "the limb file's own unit",
       "unit of the limb mesh"},
      {"limb-cone", CLI_DOUBLES, cone, 8, "X0,Y0,Z0,X1,Y1,Z1,R0,R1", "m", "none",
       "parametric limb: proximal and distal centres and radii of a truncated cone", &opt.has_limb_cone},
      {"limb-aspect", CLI_DOUBLE, &opt.limb_cone.aspect, 0, "RATIO", NULL, "1",
       "parametric limb: semi-axis ratio (across / along the 0 deg direction) of the elliptic sections"},
      {"max-gap", CLI_DOUBLE, &opt.max_gap, 0, "M", "m", "0.02",
       "frames whose gap to the limb exceeds this are reported; rays start this far behind the surface"},
      CLI_OPT_THREADS(&opt.nthread, "the machine's cores"),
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
  if (has_grid && !parse_grid(grid, &opt.rows, &opt.cols)) {
    fprintf(stderr, "hexi frames: --grid '%s' must be ROWSxCOLS with both positive, e.g. 40x20\n", grid);
    return 2;
  }
  /* each option that must be positive, named with the value given */
  const struct {
    const char *name;
    double value;
  } positive[] = {{"--spacing", opt.spacing},
                  {"--every", opt.every_deg},
                  {"--max-gap", opt.max_gap},
                  {"--limb-aspect", opt.limb_cone.aspect},
                  {"--threads", opt.nthread}};
  for (size_t k = 0; k < sizeof positive / sizeof positive[0]; k++)
    if (!(positive[k].value > 0)) {
      fprintf(stderr, "hexi frames: %s %g must be positive; see 'hexi frames --help'\n", positive[k].name,
              positive[k].value);
      return 2;
    }
  if (cuff && (has_grid || opt.has_cell || has_up)) {
    fprintf(stderr, "hexi frames: --grid, --cell and --up are for --seat\n");
    return 2;
  }
  if (seat && (opt.has_axis || has_every || has_from || has_to)) {
    fprintf(stderr, "hexi frames: --axis, --every, --from and --to are for --cuff\n");
    return 2;
  }
  files.mesh_path = pos[0];
  opt.kind = seat ? GEOM_INTERFACE_SEAT : GEOM_INTERFACE_CUFF;
  if (opt.has_axis) {
    hexi_v3_set(opt.axis.p, axis[0], axis[1], axis[2]);
    hexi_v3_set(opt.axis.d, axis[3], axis[4], axis[5]);
  }
  if (opt.has_cell) {
    opt.cell_w = cell[0];
    opt.cell_l = cell[1];
  }
  if (opt.has_limb_cone) {
    hexi_v3_set(opt.limb_cone.p_proximal, cone[0], cone[1], cone[2]);
    hexi_v3_set(opt.limb_cone.p_distal, cone[3], cone[4], cone[5]);
    opt.limb_cone.radius_proximal = cone[6];
    opt.limb_cone.radius_distal = cone[7];
  }
  opt.progress_min_triangles = CLI_PROGRESS_MIN_TRIANGLES;

  hexi_error err;
  hexi_error_clear(&err);
  if (files.limb_path && opt.has_limb_cone) {
    hexi_fail(&err, HEXI_EINPUT, "give either --limb MESH or --limb-cone, not both");
    return cli_report("frames", &err);
  }
  const char *outputs[] = {out}, *inputs[] = {files.mesh_path, files.limb_path};
  if (hexi_output_paths_check(outputs, 1, inputs, 2, &err)) return cli_report("frames", &err);
  geom_interface_result res;
  if (geom_interface_run(&files, &opt, &res, &err) || report_frames_csv(&res.set, out, &err)) {
    rc = cli_report("frames", &err);
  } else {
    report_interface_summary(stdout, &res);
    printf("wrote       %s\n", out);
    rc = 0;
  }
  geom_interface_result_free(&res);
  return rc;
}
