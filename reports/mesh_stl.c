/* Binary STL writer. Written by hand: the format is 50 bytes per triangle and
 * assimp's exporter cannot scale to millimetres on the way out. */
#include "reports/reports.h"

#include <stdint.h>
#include <string.h>

static void put_f32(FILE *fp, double x) {
  float f = (float)x;
  fwrite(&f, 4, 1, fp);
}

hexi_status report_mesh_stl(const hexi_mesh *mesh, const char *path, const char *unit, hexi_error *err) {
  double scale; /* file units per metre */
  if (!unit || !strcmp(unit, "mm")) scale = 1000.0;
  else if (!strcmp(unit, "m")) scale = 1.0;
  else return hexi_fail(err, HEXI_EINPUT, "STL unit '%s' not supported; use mm or m", unit);
  hexi_outfile out;
  if (hexi_outfile_open(&out, path, err)) return err->status;
  char header[80];
  memset(header, 0, sizeof header);
  snprintf(header, sizeof header, "hexi, unit %s, %.50s", unit ? unit : "mm", mesh->source);
  fwrite(header, 1, 80, out.fp);
  uint32_t n = (uint32_t)mesh->ntri;
  fwrite(&n, 4, 1, out.fp);
  for (int i = 0; i < mesh->ntri; i++) {
    const double *a = mesh->vert + 3 * mesh->tri[3 * i], *b = mesh->vert + 3 * mesh->tri[3 * i + 1],
                 *c = mesh->vert + 3 * mesh->tri[3 * i + 2];
    double nrm[3];
    hexi_mesh_tri_cross(mesh, i, nrm);
    hexi_v3_normalize(nrm);
    for (int k = 0; k < 3; k++) put_f32(out.fp, nrm[k]);
    for (int k = 0; k < 3; k++) put_f32(out.fp, scale * a[k]);
    for (int k = 0; k < 3; k++) put_f32(out.fp, scale * b[k]);
    for (int k = 0; k < 3; k++) put_f32(out.fp, scale * c[k]);
    uint16_t attr = 0;
    fwrite(&attr, 2, 1, out.fp);
  }
  return hexi_outfile_commit(&out, err);
}
