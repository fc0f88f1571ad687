/* hexi mesh-info MESH: what an engineer checks before sampling a CAD export. */
#include "app/cli.h"
#include "cad_in/cad_in.h"

int cmd_mesh_info(int argc, char **argv) {
  const char *unit = NULL, *part = NULL;
  const cli_opt opts[] = {
      {"unit", CLI_STRING, &unit, 0, "mm|cm|m|in", NULL, "the file's own unit (mm for STL/OBJ/PLY/OFF)",
       "unit of the coordinates in the file"},
      {"part", CLI_STRING, &part, 0, "NAME", NULL, "all parts merged", "describe only the named part"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("mesh-info", "MESH [options]", "Describe a mesh file as hexi reads it (sizes in metres).", opts,
                     argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  cadin_mesh_options mo = {unit, part};
  hexi_mesh *mesh = NULL;
  if (cadin_mesh_load(pos[0], &mo, &mesh, &err)) return cli_report("mesh-info", &err);
  double lo[3], hi[3];
  hexi_mesh_bounds(mesh, lo, hi);
  printf("file        %s\n", pos[0]);
  printf("unit        %s (x %.6g m)\n", mesh->unit, mesh->unit_scale);
  printf("extents     %.4f x %.4f x %.4f m  (min %.4f %.4f %.4f m, max %.4f %.4f %.4f m)\n", hi[0] - lo[0],
         hi[1] - lo[1], hi[2] - lo[2], lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  printf("triangles   %d\n", mesh->ntri);
  printf("vertices    %d\n", mesh->nvert);
  printf("area        %.6g m^2\n", hexi_mesh_area(mesh));
  hexi_mesh_free(mesh);
  return 0;
}
