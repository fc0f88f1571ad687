/* hexi mesh-info MESH: what an engineer checks before sampling a CAD export. */
#include "app/cli.h"
#include "cad_in/cad_in.h"
#include "geom/geom.h"
#include "reports/reports.h"

#include <stdlib.h>

int cmd_mesh_info(int argc, char **argv) {
  const char *unit = NULL, *part = NULL;
  int json = 0;
  const cli_opt opts[] = {
      {"unit", CLI_STRING, &unit, 0, "mm|cm|m|in", NULL, "the file's own unit (mm for STL/OBJ/PLY/OFF)",
       "unit of the coordinates in the file"},
      {"part", CLI_STRING, &part, 0, "NAME", NULL, "all parts merged", "describe only the named part"},
      CLI_OPT_JSON(&json, "print one JSON object instead of text"),
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("mesh-info", "MESH [options]",
                     "Describe a mesh file as hexi reads it: unit, parts, extents, counts, connected components, "
                     "open/closed, border loops, orientation, non-manifold elements, self-intersections, area (sizes "
                     "in metres), and what hexi would repair automatically. See docs/mesh-info.md.",
                     opts, argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  cadin_mesh_options mo = {unit, part};
  hexi_mesh *mesh = NULL;
  if (cadin_mesh_load(pos[0], &mo, &mesh, &err)) return cli_report("mesh-info", &err);
  /* everything printed describes the mesh as given; the repair only says what hexi would fix */
  geom_mesh_inspection in;
  int *count = calloc((size_t)mesh->npart, sizeof *count);
  if (!count) hexi_fail(&err, HEXI_ECOMPUTE, "%s: out of memory", pos[0]);
  else hexi_mesh_part_triangles(mesh, count);
  if (count && !geom_mesh_inspect(mesh, pos[0], CLI_PROGRESS_MIN_TRIANGLES, &in, &err))
    report_mesh_info(stdout, pos[0], mesh, count, in.lo, in.hi, &in.stats, &in.repair, json, &err);
  free(count);
  hexi_mesh_free(mesh);
  if (err.status) return cli_report("mesh-info", &err);
  return rc;
}
