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
  geom_mesh_stats stats;
  geom_repair_report report;
  int *count = calloc((size_t)mesh->npart, sizeof *count);
  if (!count) {
    hexi_fail(&err, HEXI_ECOMPUTE, "%s: out of memory", pos[0]);
    goto done;
  }
  /* stages: analysis (self-intersections take the time), repair */
  hexi_progress pr = {0};
  if (mesh->ntri >= CLI_PROGRESS_MIN_TRIANGLES) {
    hexi_progress_begin(&pr, pos[0], 2);
    hexi_progress_update(&pr, 0);
  }
  hexi_mesh_part_triangles(mesh, count);
  if (!geom_mesh_analyse(mesh, &stats, &err)) {
    if (pr.label) hexi_progress_update(&pr, 1);
    /* Everything printed describes the mesh as given; the repair (which changes
     * the mesh, its parts and unit excepted) only says what hexi would fix. */
    double lo[3], hi[3];
    hexi_mesh_bounds(mesh, lo, hi);
    if (!geom_mesh_repair(mesh, &report, &err)) {
      if (pr.label) hexi_progress_end(&pr);
      report_mesh_info(stdout, pos[0], mesh, count, lo, hi, &stats, &report, json, &err);
    }
  }
  if (pr.label && err.status && pr.tty && !hexi_log_quiet()) fputc('\n', stderr); /* end the bar */
done:
  free(count);
  hexi_mesh_free(mesh);
  if (err.status) return cli_report("mesh-info", &err);
  return rc;
}
