/* hexi mesh-info MESH: what an engineer checks before sampling a CAD export. */
#include "app/cli.h"
#include "cad_in/cad_in.h"
#include "geom/geom.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#define CM2_PER_M2 1e4
#define REPAIR_TEXT 512

static cJSON *json_v3(const double v[3]) {
  cJSON *a = cJSON_CreateArray();
  for (int k = 0; k < 3; k++) cJSON_AddItemToArray(a, cJSON_CreateNumber(v[k]));
  return a;
}

/* Triangles of each part (npart), malloc'd; NULL when out of memory. */
static int *part_counts(const hexi_mesh *m) {
  int *count = calloc((size_t)m->npart, sizeof(int));
  if (count)
    for (int t = 0; t < m->ntri; t++)
      if (m->tri_part[t] >= 0 && m->tri_part[t] < m->npart) count[m->tri_part[t]]++;
  return count;
}

static int print_json(const char *path, const hexi_mesh *m, const int *count, const double lo[3], const double hi[3],
                      const geom_mesh_stats *s, const geom_repair_report *r, const char *repair) {
  double ext[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "file", path);
  cJSON_AddStringToObject(o, "unit", m->unit);
  cJSON_AddNumberToObject(o, "unit_m", m->unit_scale);
  cJSON *parts = cJSON_AddArrayToObject(o, "parts");
  for (int p = 0; p < m->npart; p++) {
    cJSON *part = cJSON_CreateObject();
    cJSON_AddStringToObject(part, "name", m->part_name[p]);
    cJSON_AddNumberToObject(part, "triangles", count[p]);
    cJSON_AddItemToArray(parts, part);
  }
  cJSON_AddItemToObject(o, "extents_m", json_v3(ext));
  cJSON_AddItemToObject(o, "min_m", json_v3(lo));
  cJSON_AddItemToObject(o, "max_m", json_v3(hi));
  cJSON_AddNumberToObject(o, "triangles", s->ntri);
  cJSON_AddNumberToObject(o, "vertices", s->nvert);
  cJSON_AddNumberToObject(o, "components", s->ncomponent);
  cJSON_AddBoolToObject(o, "closed", s->closed);
  cJSON_AddNumberToObject(o, "border_edges", s->nborder_edge);
  cJSON_AddNumberToObject(o, "border_loops", s->nborder_loop);
  cJSON_AddBoolToObject(o, "consistent_orientation", s->consistent);
  cJSON_AddNumberToObject(o, "inconsistent_edges", s->ninconsistent_edge);
  cJSON_AddNumberToObject(o, "inward_components", s->ninward_component);
  cJSON_AddNumberToObject(o, "nonmanifold_edges", s->nnonmanifold_edge);
  cJSON_AddNumberToObject(o, "nonmanifold_vertices", s->nnonmanifold_vertex);
  cJSON_AddNumberToObject(o, "duplicate_triangles", s->nduplicate_tri);
  cJSON_AddNumberToObject(o, "degenerate_triangles", s->ndegenerate_tri);
  cJSON_AddNumberToObject(o, "self_intersections", (double)s->nself_intersection);
  cJSON_AddNumberToObject(o, "area_m2", s->area);
  cJSON_AddNumberToObject(o, "area_cm2", s->area * CM2_PER_M2);
  if (isfinite(s->volume)) cJSON_AddNumberToObject(o, "volume_m3", s->volume);
  else cJSON_AddNullToObject(o, "volume_m3");
  cJSON *rep = cJSON_AddObjectToObject(o, "repair");
  cJSON_AddBoolToObject(rep, "needed", r->changed);
  cJSON_AddStringToObject(rep, "summary", repair);
  cJSON_AddNumberToObject(rep, "vertices_merged", r->nvertex_merged);
  cJSON_AddNumberToObject(rep, "invalid_triangles_removed", r->ninvalid_removed);
  cJSON_AddNumberToObject(rep, "duplicate_triangles_removed", r->nduplicate_removed);
  cJSON_AddNumberToObject(rep, "unused_vertices_removed", r->nvertex_removed);
  cJSON_AddNumberToObject(rep, "vertices_split", r->nvertex_split);
  cJSON_AddNumberToObject(rep, "triangles_reversed", r->nflipped);
  cJSON_AddNumberToObject(rep, "components_turned_outwards", r->ncomponent_reversed);
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  if (!text) {
    fprintf(stderr, "hexi mesh-info: out of memory writing JSON\n");
    return 1;
  }
  printf("%s\n", text);
  free(text);
  return 0;
}

static void print_text(const char *path, const hexi_mesh *m, const int *count, const double lo[3], const double hi[3],
                       const geom_mesh_stats *s, const char *repair) {
  printf("file                  %s\n", path);
  printf("unit                  %s in the file (1 %s = %.6g m); lengths below are in metres\n", m->unit, m->unit,
         m->unit_scale);
  printf("parts                 %d:", m->npart);
  for (int p = 0; p < m->npart; p++) printf("%s %s (%d triangles)", p ? "," : "", m->part_name[p], count[p]);
  printf("\n");
  printf("extents               %.6g x %.6g x %.6g m (min %.6g %.6g %.6g m, max %.6g %.6g %.6g m)\n", hi[0] - lo[0],
         hi[1] - lo[1], hi[2] - lo[2], lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  printf("triangles             %d\n", s->ntri);
  printf("vertices              %d\n", s->nvert);
  printf("components            %d\n", s->ncomponent);
  printf("closed                %s (%d border edges)\n", s->closed ? "yes" : "no", s->nborder_edge);
  printf("border loops          %d\n", s->nborder_loop);
  printf("consistent            %s (%d edges used twice in the same direction)\n", s->consistent ? "yes" : "no",
         s->ninconsistent_edge);
  printf("inward components     %d (closed components facing inwards)\n", s->ninward_component);
  printf("non-manifold          %d edges, %d vertices\n", s->nnonmanifold_edge, s->nnonmanifold_vertex);
  printf("duplicate triangles   %d\n", s->nduplicate_tri);
  printf("degenerate triangles  %d (zero area)\n", s->ndegenerate_tri);
  printf("self-intersections    %ld (intersecting triangle pairs)\n", s->nself_intersection);
  printf("surface area          %.6g m^2 (%.6g cm^2)\n", s->area, s->area * CM2_PER_M2);
  if (isfinite(s->volume)) printf("volume                %.6g m^3 (%.6g cm^3)\n", s->volume, s->volume * 1e6);
  else printf("volume                - (open or inconsistently oriented)\n");
  printf("automatic repair      %s\n", repair);
}

int cmd_mesh_info(int argc, char **argv) {
  const char *unit = NULL, *part = NULL;
  int json = 0;
  const cli_opt opts[] = {
      {"unit", CLI_STRING, &unit, 0, "mm|cm|m|in", NULL, "the file's own unit (mm for STL/OBJ/PLY/OFF)",
       "unit of the coordinates in the file"},
      {"part", CLI_STRING, &part, 0, "NAME", NULL, "all parts merged", "describe only the named part"},
      {"json", CLI_FLAG, &json, 0, NULL, NULL, "off", "print one JSON object instead of text"},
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
  char repair[REPAIR_TEXT];
  int *count = part_counts(mesh);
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
  if (!geom_mesh_analyse(mesh, &stats, &err)) {
    if (pr.label) hexi_progress_update(&pr, 1);
    /* Everything printed describes the mesh as given; the repair (which changes
     * the mesh, its parts and unit excepted) only says what hexi would fix. */
    double lo[3], hi[3];
    hexi_mesh_bounds(mesh, lo, hi);
    if (!geom_mesh_repair(mesh, &report, &err)) {
      if (pr.label) hexi_progress_end(&pr);
      geom_repair_report_describe(&report, repair, sizeof repair);
      if (!report.changed) snprintf(repair, sizeof repair, "none needed");
      if (json) rc = print_json(pos[0], mesh, count, lo, hi, &stats, &report, repair);
      else print_text(pos[0], mesh, count, lo, hi, &stats, repair);
    }
  }
  if (pr.label && err.status && pr.tty && !hexi_log_quiet()) fputc('\n', stderr); /* end the bar */
done:
  free(count);
  hexi_mesh_free(mesh);
  if (err.status) return cli_report("mesh-info", &err);
  return rc;
}
