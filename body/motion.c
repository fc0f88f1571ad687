/* Helpers for commands that read recorded motions: coordinates to motion columns (with the
 * degree conversion), range warnings, and the tibia next to a joint (body.h). */
#include "body/body_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

hexi_status body_motion_columns(const body_model *m, cadin_motion *mo, const int *fixed, int *col, hexi_error *err) {
  int *rot = calloc((size_t)mo->ncol + 1, sizeof *rot);
  if (!rot) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory reading %s", mo->source);
  for (int c = 0; c < m->ncoord; c++) {
    col[c] = cadin_motion_column(mo, m->coord_name[c]);
    if (col[c] < 0 && !m->coord_locked[c] && m->coord_coupler[c] < 0 && !(fixed && fixed[c])) {
      free(rot);
      return hexi_fail(err, HEXI_EINPUT, "%s: no column for coordinate '%s' of model '%s'; give every unlocked "
                       "coordinate a column named after it", mo->source, m->coord_name[c], m->name);
    }
    if (col[c] >= 0) rot[col[c]] = m->coord_motion[c] != BODY_TRANSLATIONAL;
  }
  cadin_motion_to_radians(mo, rot);
  free(rot);
  return HEXI_OK;
}

void body_motion_warn_ranges(const body_model *m, const body_motion_frames *fr, const int *col, const char *source,
                             int no_in_degrees) {
  for (int c = 0; c < m->ncoord; c++) {
    if (col[c] < 0) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (int f = 0; f < fr->nframe; f++) {
      double v = fr->q[(size_t)f * fr->ncol + (size_t)col[c]];
      lo = fmin(lo, v);
      hi = fmax(hi, v);
    }
    const double *range = m->coord_range + 2 * c;
    if (lo >= range[0] && hi <= range[1]) continue;
    int rot = m->coord_motion[c] != BODY_TRANSLATIONAL;
    double s = rot ? 180.0 / HEXI_PI : 1.0;
    /* a full turn and more, read as radians: the numbers are most likely degrees */
    int looks_deg = no_in_degrees && rot && fmax(fabs(lo), fabs(hi)) > 2 * HEXI_PI;
    hexi_warn("%s: coordinate '%s' reaches %.4g .. %.4g %s, outside its range %.4g .. %.4g %s in the model%s", source,
              m->coord_name[c], lo * s, hi * s, rot ? "deg" : "m", range[0] * s, range[1] * s, rot ? "deg" : "m",
              looks_deg ? "; the file has no inDegrees line, so its angles are read as radians (OpenSim's default), "
                          "but these look like degrees: add inDegrees=yes to its header" : "");
  }
}

int body_joint_tibia(const body_model *m, int j) {
  int b[2] = {m->joint_child[j], m->joint_parent[j]};
  for (int i = 0; i < 2; i++)
    if (strncmp(m->body_name[b[i]], "tibia", 5) == 0) return b[i];
  return -1;
}
