/* Summaries of sampled interfaces (geom_interface_result) for people: `hexi frames`
 * prints one, `hexi demo` a table of its interfaces. */
#include "geom/geom.h"
#include "reports/reports.h"

void report_interface_summary(FILE *fp, const geom_interface_result *res) {
  const geom_sample_stats *st = &res->stats;
  const geom_axis *ax = &res->axis;
  fprintf(fp, "interface   %s (%s)\n", res->name, res->source);
  if (res->kind == GEOM_INTERFACE_CUFF) {
    fprintf(fp, "frames      %d on %d lines (%d lines skipped: no surface; %d frames missed)\n", res->set.nframe,
            st->nline - st->nline_skipped, st->nline_skipped, st->nmissed);
    if (!res->axis_fitted)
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
            1e3 * res->gap_min, 1e3 * res->gap_max, res->nlimb_missed, res->nlimb_far, 1e3 * res->max_gap);
}

void report_interface_table(FILE *fp, int ninterface, const geom_interface_result *res) {
  int total = 0;
  double total_area = 0;
  fprintf(fp, "%-12s %-5s %7s %14s %9s %12s  %s\n", "interface", "kind", "frames", "lines/rows", "skipped", "area",
          "gap to limb");
  for (int i = 0; i < ninterface; i++) {
    const geom_interface_result *r = &res[i];
    int seat = r->kind == GEOM_INTERFACE_SEAT;
    char lines[32], skipped[32], gap[64];
    if (seat) {
      snprintf(lines, sizeof lines, "%d rows", r->stats.nline);
      snprintf(skipped, sizeof skipped, "%d cells", r->stats.nmissed);
    } else {
      snprintf(lines, sizeof lines, "%d lines", r->stats.nline - r->stats.nline_skipped);
      snprintf(skipped, sizeof skipped, "%d lines", r->stats.nline_skipped);
    }
    if (r->has_limb)
      snprintf(gap, sizeof gap, "%.1f .. %.1f mm", 1e3 * r->gap_min, 1e3 * r->gap_max);
    else
      snprintf(gap, sizeof gap, "no limb");
    fprintf(fp, "%-12s %-5s %7d %14s %9s %9.2f cm^2  %s\n", r->name, seat ? "seat" : "cuff", r->set.nframe, lines,
            skipped, 1e4 * r->stats.area, gap);
    total += r->set.nframe;
    total_area += r->stats.area;
  }
  fprintf(fp, "%-12s %-5s %7d %14s %9s %9.2f cm^2\n", "total", "", total, "", "", 1e4 * total_area);
}
