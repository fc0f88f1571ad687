/* Validation of contact frames before they go to CAD: a CAD system silently
 * re-orthogonalises a skewed placement, so a bad frame must be stopped here. */
#include "reports/reports.h"

#include <stdlib.h>
#include <string.h>

static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

static int cmp_name(const void *a, const void *b) {
  const hexi_frame *const *fa = a, *const *fb = b;
  return strcmp((*fa)->name, (*fb)->name);
}

hexi_status report_frames_check(const hexi_frameset *set, const char *source, hexi_error *err) {
  if (!set || set->nframe <= 0) return hexi_fail(err, HEXI_EINPUT, "%s: no frames to export", source);
  for (int i = 0; i < set->nframe; i++) {
    const hexi_frame *f = &set->frame[i];
    if (!f->name[0]) return hexi_fail(err, HEXI_EINPUT, "%s: frame #%d has an empty name", source, i + 1);
    if (!finite3(f->o) || !finite3(f->n) || !finite3(f->t) || !finite3(f->b) ||
        (set->has_nodes && !finite3(f->h)))
      return hexi_fail(err, HEXI_EINPUT, "%s: frame #%d '%s' has a coordinate that is not a finite number", source,
                       i + 1, f->name);
    double nxt[3];
    hexi_v3_cross(nxt, f->n, f->t);
    double dev = fabs(hexi_v3_norm(f->n) - 1.0);
    dev = fmax(dev, fabs(hexi_v3_norm(f->t) - 1.0));
    dev = fmax(dev, fabs(hexi_v3_dot(f->n, f->t)));
    double d[3];
    hexi_v3_sub(d, nxt, f->b);
    dev = fmax(dev, hexi_v3_norm(d));
    if (dev > REPORT_FRAME_ORTHO_TOL)
      return hexi_fail(err, HEXI_EINPUT,
                       "%s: frame #%d '%s' is not a right-handed orthonormal frame (deviation %.3g > %.0e): n and t "
                       "must be unit vectors at right angles and b = n x t; regenerate the frames with 'hexi frames'",
                       source, i + 1, f->name, dev, REPORT_FRAME_ORTHO_TOL);
  }
  /* Names identify components in CAD: they must be unique. */
  const hexi_frame **sorted = malloc((size_t)set->nframe * sizeof *sorted);
  if (!sorted) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory checking %d frames", source, set->nframe);
  for (int i = 0; i < set->nframe; i++) sorted[i] = &set->frame[i];
  qsort(sorted, (size_t)set->nframe, sizeof *sorted, cmp_name);
  hexi_status st = HEXI_OK;
  for (int i = 1; i < set->nframe; i++)
    if (!strcmp(sorted[i - 1]->name, sorted[i]->name)) {
      st = hexi_fail(err, HEXI_EINPUT, "%s: frame name '%s' appears more than once; names must be unique", source,
                     sorted[i]->name);
      break;
    }
  free(sorted);
  return st;
}
