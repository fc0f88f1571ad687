/* Contact frames as CSV: the lossless exchange format between hexi's commands. */
#include "reports/reports.h"

#include <string.h>

static void put(FILE *fp, double x) {
  char buf[32];
  fputc(',', fp);
  fputs(hexi_fmt_double(buf, x), fp);
}

hexi_status report_frames_csv(const hexi_frameset *set, const char *path, hexi_error *err) {
  hexi_outfile out;
  if (hexi_outfile_open(&out, path, err)) return err->status;
  FILE *fp = out.fp;
  fputs(REPORT_FRAMES_CSV_HEADER, fp);
  if (set->has_nodes) fputs(",hx,hy,hz,gap_m", fp);
  fputc('\n', fp);
  for (int i = 0; i < set->nframe; i++) {
    const hexi_frame *f = &set->frame[i];
    if (strpbrk(f->name, ",\"\n\r")) {
      hexi_outfile_abort(&out);
      return hexi_fail(err, HEXI_EINPUT, "%s: frame name '%s' contains a comma, quote or line break", path, f->name);
    }
    fprintf(fp, "%s,%d,%d,", f->name, f->line, f->node);
    if (isfinite(f->angle_deg)) {
      char buf[32];
      fputs(hexi_fmt_double(buf, f->angle_deg), fp);
    }
    for (int k = 0; k < 3; k++) put(fp, f->o[k]);
    for (int k = 0; k < 3; k++) put(fp, f->n[k]);
    for (int k = 0; k < 3; k++) put(fp, f->t[k]);
    for (int k = 0; k < 3; k++) put(fp, f->b[k]);
    put(fp, f->area);
    if (set->has_nodes) {
      for (int k = 0; k < 3; k++) put(fp, f->h[k]);
      put(fp, f->gap);
    }
    fputc('\n', fp);
  }
  return hexi_outfile_commit(&out, err);
}
