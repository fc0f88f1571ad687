/* hexi shape cuff|seat|limb [options] -o FILE.stl: parametric interface shapes. */
#include <string.h>

#include "app/cli.h"
#include "geom/geom.h"
#include "reports/reports.h"

#define SHAPE_MAX_SEGMENTS 100000

/* Segments so that no edge is longer than res over a length len (at least min). */
static int segments(double len, double res, int min) {
  double n = ceil(len / res - 1e-9);
  if (n < min) n = min;
  if (n > SHAPE_MAX_SEGMENTS) n = SHAPE_MAX_SEGMENTS;
  return (int)n;
}

int cmd_shape(int argc, char **argv) {
  const char *out = NULL, *stl_unit = "mm";
  double radius = 0.065, radius_y = 0, radius_distal = 0, distal_scale = 1, extent = 180, length = 0, width = 0.115;
  double thickness = -1, z0 = 0, res = 0.003, axial_res = 0.01, curvature = 0, concavity = 0, inclination = 0,
         aspect = 1;
  double ends[6];
  int has_radius_y = 0, has_radius_distal = 0, has_length = 0, has_thickness = 0, has_res = 0, has_ends = 0;
  const cli_opt opts[] = {
      CLI_OPT_OUTPUT(&out, "FILE.stl", NULL, "STL file to write (required)"),
      {"unit", CLI_STRING, &stl_unit, 0, "mm|m", NULL, "mm", "unit of the STL coordinates"},
      {"radius", CLI_DOUBLE, &radius, 0, "M", "m", "0.065",
       "cuff: inner semi-axis along x at the proximal end; limb: proximal semi-axis"},
      {"radius-y", CLI_DOUBLE, &radius_y, 0, "M", "m", "= --radius", "cuff: inner semi-axis along y (elliptic cuff)",
       &has_radius_y},
      {"distal-scale", CLI_DOUBLE, &distal_scale, 0, "S", NULL, "1", "cuff: distal radii / proximal radii (cone)"},
      {"radius-distal", CLI_DOUBLE, &radius_distal, 0, "M", "m", "= --radius", "limb: distal semi-axis",
       &has_radius_distal},
      {"aspect", CLI_DOUBLE, &aspect, 0, "RATIO", NULL, "1", "limb: semi-axis along y / along x"},
      {"extent", CLI_DOUBLE, &extent, 0, "DEG", "deg", "180", "cuff: angular extent about the axis, centred on +x"},
      {"length", CLI_DOUBLE, &length, 0, "M", "m", "cuff 0.12, seat 0.205, limb 0.4",
       "cuff and limb: along the axis; seat: front to rear", &has_length},
      {"width", CLI_DOUBLE, &width, 0, "M", "m", "0.115", "seat: side to side"},
      {"thickness", CLI_DOUBLE, &thickness, 0, "M", "m", "cuff 0.004, seat 0.01",
       "wall thickness (0: a single open surface)", &has_thickness},
      {"curvature", CLI_DOUBLE, &curvature, 0, "K", "1/m", "0", "seat: curvature along the length (front and rear rise)"},
      {"concavity", CLI_DOUBLE, &concavity, 0, "M", "m", "0", "seat: rise of the side edges above the centre line"},
      {"inclination", CLI_DOUBLE, &inclination, 0, "DEG", "deg", "0", "seat: front edge up"},
      {"z0", CLI_DOUBLE, &z0, 0, "M", "m", "0", "cuff and limb: z of the proximal end (the shape runs towards -z)"},
      {"ends", CLI_DOUBLES, ends, 6, "X0,Y0,Z0,X1,Y1,Z1", "m", "0,0,--z0 and 0,0,--z0 - --length",
       "limb: centres of the proximal and distal sections (any axis; overrides --z0 and --length)", &has_ends},
      {"resolution", CLI_DOUBLE, &res, 0, "M", "m", "0.003 (seat 0.005)",
       "longest triangle edge around (cuff, limb) or over the seat", &has_res},
      {"axial-resolution", CLI_DOUBLE, &axial_res, 0, "M", "m", "0.01",
       "cuff and limb: longest triangle edge along the axis"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("shape", "cuff|seat|limb [options] -o FILE.stl",
                     "Write a parametric interface shape as STL. Cuffs and limbs run from z = --z0 (proximal)\n"
                     "towards -z (distal); seats are centred on the origin with the front at +x and the top at +z.",
                     opts, argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  if (!out) {
    fprintf(stderr, "hexi shape: give the output file with -o FILE.stl\n");
    return 2;
  }
  if (!(res > 0) || !(axial_res > 0)) {
    fprintf(stderr, "hexi shape: --resolution and --axial-resolution must be positive\n");
    return 2;
  }
  hexi_error err;
  hexi_error_clear(&err);
  if (hexi_output_path_check(out, &err)) return cli_report("shape", &err);
  hexi_mesh *mesh = NULL;
  if (!strcmp(pos[0], "cuff")) {
    geom_cuff_shape c = {radius, has_radius_y ? radius_y : radius, distal_scale, extent, has_length ? length : 0.12,
                         has_thickness ? thickness : 0.004, z0, 0, 0};
    double rmax = c.radius_x > c.radius_y ? c.radius_x : c.radius_y;
    c.nseg = segments(extent * 3.14159265358979323846 / 180 * rmax, res, 3);
    c.nring = segments(c.length, axial_res, 1);
    if (geom_shape_cuff(&c, &mesh, &err)) return cli_report("shape", &err);
  } else if (!strcmp(pos[0], "seat")) {
    double r = has_res ? res : 0.005;
    geom_seat_shape s = {has_length ? length : 0.205, width, curvature, concavity, inclination,
                         has_thickness ? thickness : 0.01, 0, 0};
    s.nlen = segments(s.length, r, 1);
    s.nwid = segments(s.width, r, 1);
    if (geom_shape_seat(&s, &mesh, &err)) return cli_report("shape", &err);
  } else if (!strcmp(pos[0], "limb")) {
    double len = has_length ? length : 0.4;
    geom_limb_cone l = {{0, 0, z0}, {0, 0, z0 - len}, radius, has_radius_distal ? radius_distal : radius, aspect,
                        {1, 0, 0}};
    if (has_ends) {
      double axis[3];
      hexi_v3_copy(l.p_proximal, ends);
      hexi_v3_copy(l.p_distal, ends + 3);
      hexi_v3_sub(axis, l.p_distal, l.p_proximal);
      len = hexi_v3_normalize(axis);
      if (len == 0) {
        fprintf(stderr, "hexi shape: --ends: the proximal and distal centres coincide\n");
        return 2;
      }
      /* Reference direction of the sections: +x, or +z for a limb lying along x. */
      if (fabs(axis[0]) > 0.9) hexi_v3_set(l.u, 0, 0, 1);
    }
    double rmax = radius > l.radius_distal ? radius : l.radius_distal;
    if (aspect > 1) rmax *= aspect;
    if (geom_shape_limb(&l, segments(2 * 3.14159265358979323846 * rmax, res, 3), segments(len, axial_res, 1), &mesh,
                        &err))
      return cli_report("shape", &err);
  } else {
    fprintf(stderr, "hexi shape: unknown shape '%s'; use cuff, seat or limb\n", pos[0]);
    return 2;
  }
  char ext[16];
  if (strcmp(hexi_path_ext(out, ext, sizeof ext), "stl")) {
    fprintf(stderr, "hexi shape: -o %s: hexi shape writes STL only; name the file .stl (a mesh tool such as "
            "MeshLab or Blender converts it to other formats)\n", out);
    hexi_mesh_free(mesh);
    return 2;
  }
  if (report_mesh_stl(mesh, out, stl_unit, &err)) {
    hexi_mesh_free(mesh);
    return cli_report("shape", &err);
  }
  printf("wrote %s: %s, %d triangles, area %.2f cm^2 (unit %s)\n", out, pos[0], mesh->ntri, 1e4 * hexi_mesh_area(mesh),
         stl_unit);
  hexi_mesh_free(mesh);
  return 0;
}
