/* hexi mesh-info's text and JSON: what an engineer checks before sampling a CAD export
 * (docs/mesh-info.md). */
#include "reports/reports.h"
#include "reports/json_private.h"
#include "geom/geom.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#define CM2_PER_M2 1e4

static int print_json(FILE *fp, const char *path, const hexi_mesh *m, const int *count, const double lo[3], const double hi[3],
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
  cJSON_AddItemToObject(o, "extents_m", cJSON_CreateDoubleArray(ext, 3));
  cJSON_AddItemToObject(o, "min_m", cJSON_CreateDoubleArray(lo, 3));
  cJSON_AddItemToObject(o, "max_m", cJSON_CreateDoubleArray(hi, 3));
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
  return report_put_json(fp, o);
}

static void print_text(FILE *fp, const char *path, const hexi_mesh *m, const int *count, const double lo[3], const double hi[3],
                       const geom_mesh_stats *s, const char *repair) {
  fprintf(fp, "file                  %s\n", path);
  fprintf(fp, "unit                  %s in the file (1 %s = %.6g m); lengths below are in metres\n", m->unit, m->unit,
         m->unit_scale);
  fprintf(fp, "parts                 %d:", m->npart);
  for (int p = 0; p < m->npart; p++) fprintf(fp, "%s %s (%d triangles)", p ? "," : "", m->part_name[p], count[p]);
  fprintf(fp, "\n");
  fprintf(fp, "extents               %.6g x %.6g x %.6g m (min %.6g %.6g %.6g m, max %.6g %.6g %.6g m)\n", hi[0] - lo[0],
         hi[1] - lo[1], hi[2] - lo[2], lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  fprintf(fp, "triangles             %d\n", s->ntri);
  fprintf(fp, "vertices              %d\n", s->nvert);
  fprintf(fp, "components            %d\n", s->ncomponent);
  fprintf(fp, "closed                %s (%d border edges)\n", s->closed ? "yes" : "no", s->nborder_edge);
  fprintf(fp, "border loops          %d\n", s->nborder_loop);
  fprintf(fp, "consistent            %s (%d edges used twice in the same direction)\n", s->consistent ? "yes" : "no",
         s->ninconsistent_edge);
  fprintf(fp, "inward components     %d (closed components facing inwards)\n", s->ninward_component);
  fprintf(fp, "non-manifold          %d edges, %d vertices\n", s->nnonmanifold_edge, s->nnonmanifold_vertex);
  fprintf(fp, "duplicate triangles   %d\n", s->nduplicate_tri);
  fprintf(fp, "degenerate triangles  %d (zero area)\n", s->ndegenerate_tri);
  fprintf(fp, "self-intersections    %ld (intersecting triangle pairs)\n", s->nself_intersection);
  fprintf(fp, "surface area          %.6g m^2 (%.6g cm^2)\n", s->area, s->area * CM2_PER_M2);
  if (isfinite(s->volume)) fprintf(fp, "volume                %.6g m^3 (%.6g cm^3)\n", s->volume, s->volume * 1e6);
  else fprintf(fp, "volume                - (open or inconsistently oriented)\n");
  fprintf(fp, "automatic repair      %s\n", repair);
}

hexi_status report_mesh_info(FILE *fp, const char *path, const hexi_mesh *m, const int *part_triangles,
                             const double lo[3], const double hi[3], const geom_mesh_stats *stats,
                             const geom_repair_report *repair, int json, hexi_error *err) {
  char summary[512];
  geom_repair_report_describe(repair, summary, sizeof summary);
  if (!repair->changed) snprintf(summary, sizeof summary, "none needed");
  if (!json) {
    print_text(fp, path, m, part_triangles, lo, hi, stats, summary);
    return HEXI_OK;
  }
  if (print_json(fp, path, m, part_triangles, lo, hi, stats, repair, summary))
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory writing the JSON of %s", path);
  return HEXI_OK;
}
