/* Contact frames as an AnyScript include for AnyBody: one AnyRefNode per frame,
 * ready to paste into (or #include in) a segment. Written by hand: AnyScript is
 * a small text language with no library to write it.
 *
 * AnyBody's ARel is the rotation from the node to its parent (its columns are
 * the node's axes in the parent's coordinates); AnyScript matrices are written
 * row by row. hexi's convention: node x = t, y = b, z = n (normal into the
 * limb), so the columns of ARel are (t, b, n). */
#include "reports/export_util.h"

#include <ctype.h>
#include <string.h>

/* A number AnyScript reads as a float that strtod reads back bit-exactly:
 * the shortest round-trip form, with ".0" added to integers. */
static const char *any_real(char *buf, double x) {
  hexi_fmt_double(buf, x == 0 ? 0.0 : x);
  if (!strpbrk(buf, ".eE")) strcat(buf, ".0");
  return buf;
}

/* name made into an AnyScript identifier: letters, digits, '_', not starting
 * with a digit. */
static void any_identifier(char *dst, size_t size, const char *name) {
  size_t k = 0;
  if (isdigit((unsigned char)name[0]) && k + 1 < size) dst[k++] = '_';
  for (const char *p = name; *p && k + 1 < size; p++)
    dst[k++] = (isalnum((unsigned char)*p) || *p == '_') ? *p : '_';
  dst[k] = '\0';
}

static void any_node(FILE *fp, const char *id, const double pos[3], const hexi_frame *f, const char *indent) {
  char a[32], b[32], c[32];
  fprintf(fp, "%sAnyRefNode %s = {\n", indent, id);
  fprintf(fp, "%s  sRel = {%s, %s, %s};\n", indent, any_real(a, pos[0]), any_real(b, pos[1]), any_real(c, pos[2]));
  fprintf(fp, "%s  ARel = {", indent);
  for (int r = 0; r < 3; r++)
    fprintf(fp, "%s{%s, %s, %s}", r ? ", " : "", any_real(a, f->t[r]), any_real(b, f->b[r]), any_real(c, f->n[r]));
  fputs("};\n", fp);
  fprintf(fp, "%s};\n", indent);
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void any_block(FILE *fp, const hexi_frameset *set, char **ids, int human, const char *title) {
  fprintf(fp,
          "\n// %s: %s.\n"
          "// Paste this block into the %s segment (or #include the file there). Its own sRel/ARel place\n"
          "// the CAD coordinate system of the frames in that segment: identity when they coincide.\n",
          human ? "Human-side nodes" : "Contact frames", human ? "the matching nodes on the limb surface (h), same "
          "names and axes as the frames" : "origin o on the exoskeleton surface", human ? "human (limb)" :
          "exoskeleton");
  fprintf(fp, "AnyRefNode %s = {\n", human ? "HexiHumanNodes" : "HexiFrames");
  fputs("  sRel = {0.0, 0.0, 0.0};\n  ARel = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};\n", fp);
  for (int i = 0; i < set->nframe; i++) {
    const hexi_frame *f = &set->frame[i];
    any_node(fp, ids[i], human ? f->h : f->o, f, "  ");
  }
  fprintf(fp, "}; // %s %s\n", human ? "HexiHumanNodes" : "HexiFrames", title);
}

hexi_status report_frames_anyscript(const hexi_frameset *set, const report_export_options *opt, const char *path,
                                    hexi_error *err) {
  if (report_frames_check(set, path, err)) return err->status;
  export_settings es = export_settings_of(set, opt);
  size_t idlen = sizeof set->frame[0].name + 2;
  char **ids = calloc((size_t)set->nframe, sizeof *ids), **sorted = calloc((size_t)set->nframe, sizeof *sorted);
  char *idbuf = malloc((size_t)set->nframe * idlen);
  hexi_status st = HEXI_OK;
  if (!ids || !sorted || !idbuf) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for %d frames", path, set->nframe);
    goto done;
  }
  for (int i = 0; i < set->nframe; i++) {
    ids[i] = sorted[i] = idbuf + (size_t)i * idlen;
    any_identifier(ids[i], idlen, set->frame[i].name);
  }
  qsort(sorted, (size_t)set->nframe, sizeof *sorted, cmp_str);
  for (int i = 1; i < set->nframe; i++)
    if (!strcmp(sorted[i - 1], sorted[i])) {
      st = hexi_fail(err, HEXI_EINPUT, "%s: two frame names both become the AnyScript name '%s'; rename the frames "
                     "so that they differ in letters, digits or '_'", path, sorted[i]);
      goto done;
    }
  hexi_outfile out;
  if ((st = hexi_outfile_open(&out, path, err))) goto done;
  FILE *fp = out.fp;
  struct tm tm = export_time();
  char stamp[32];
  strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S UTC", &tm);
  fprintf(fp,
          "// hexi contact frames '%s' for AnyBody: %d frames%s, written %s.\n"
          "// sRel: origin in metres, in the coordinates of the CAD model the frames were sampled on.\n"
          "// ARel: rotation node -> parent; its columns are the node's axes (t, b, n):\n"
          "//   x = t along the limb (proximal->distal; seats: front->rear), y = b = n x t,\n"
          "//   z = n normal from the exoskeleton surface into the limb (the direction it pushes).\n",
          es.title, set->nframe, es.with_nodes ? " with their human-side nodes" : "", stamp);
  any_block(fp, set, ids, 0, es.title);
  if (es.with_nodes) any_block(fp, set, ids, 1, es.title);
  st = hexi_outfile_commit(&out, err);
done:
  free(ids);
  free(sorted);
  free(idbuf);
  return st;
}
