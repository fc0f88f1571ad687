/* Contact frames as IGES 5.3 points and axis lines in millimetres. Written by
 * hand: no Debian library without OpenCASCADE (tests only) writes IGES, and the
 * subset needed here (entities 110, 116, 406 form 15) is small and fixed.
 *
 * Layout of the fixed 80-column file: Start (S), Global (G), Directory Entry (D,
 * two lines per entity), Parameter Data (P, columns 1-64 data, 65-72 the DE
 * pointer) and Terminate (T) sections, each line ending in its letter and a
 * sequence number. */
#include "reports/export_util.h"

#include <string.h>

enum {
  IGES_LINE = 110,
  IGES_POINT = 116,
  IGES_PROPERTY = 406,
  IGES_NAME_FORM = 15,   /* property 406 form 15: the entity's name */
  IGES_UNIT_MM = 2,      /* global section unit flag for millimetres */
  IGES_VERSION_5_3 = 11, /* global section version flag */
  IGES_G_WIDTH = 72,     /* data columns of S and G lines */
  IGES_P_WIDTH = 64,     /* data columns of P lines */
  IGES_BLACK = 1, IGES_RED = 2, IGES_GREEN = 3, IGES_BLUE = 4, IGES_MAGENTA = 6
};

/* Free-format parameter stream cut into fixed-width lines. */
typedef struct iges_stream {
  FILE *fp;
  char section;  /* 'S', 'G' or 'P' */
  int width;     /* data columns */
  int de;        /* P: DE pointer printed in columns 65-72 */
  char line[80]; /* current line (width data columns) */
  int len;       /* characters in line */
  int seq;       /* lines written in this section */
} iges_stream;

static void iges_flush(iges_stream *s) {
  if (s->section == 'P')
    fprintf(s->fp, "%-64.*s%8d%c%7d\n", s->len, s->line, s->de, s->section, ++s->seq);
  else
    fprintf(s->fp, "%-72.*s%c%7d\n", s->len, s->line, s->section, ++s->seq);
  s->len = 0;
}

/* Append one parameter and its delimiter (',' or ';'). A parameter starts a new
 * line when it does not fit; only strings longer than a line are split. */
static void iges_param(iges_stream *s, const char *tok, char delim) {
  size_t n = strlen(tok) + 1;
  if (s->len > 0 && s->len + (int)n > s->width) iges_flush(s);
  char buf[1024];
  snprintf(buf, sizeof buf, "%s%c", tok, delim);
  for (const char *p = buf; *p; p++) {
    if (s->len == s->width) iges_flush(s);
    s->line[s->len++] = *p;
  }
}

static void iges_end(iges_stream *s) {
  if (s->len > 0) iges_flush(s);
}

static void iges_real(iges_stream *s, double x, char delim) {
  char buf[64];
  iges_param(s, export_real(buf, x), delim);
}

static void iges_int(iges_stream *s, int x, char delim) {
  char buf[16];
  snprintf(buf, sizeof buf, "%d", x);
  iges_param(s, buf, delim);
}

/* Longest string written, characters (longer ones are cut, keeping the count right). */
#define IGES_MAX_STRING 512

/* A Hollerith string "<n>H<text>". */
static void iges_string(iges_stream *s, const char *text, char delim) {
  char buf[IGES_MAX_STRING + 16];
  int n = (int)strnlen(text, IGES_MAX_STRING);
  snprintf(buf, sizeof buf, "%dH%.*s", n, n, text);
  iges_param(s, buf, delim);
}

/* One directory entry, remembered until the parameter data has been laid out. */
typedef struct iges_entry {
  int type, form, color;
  int p_start, p_count; /* first P line and number of P lines */
  char label[9];        /* up to 8 characters */
  int subscript;
  int subordinate;      /* 1: physically dependent (a property of another entity) */
} iges_entry;

typedef struct iges_writer {
  iges_stream p;     /* parameter data, into a memory stream */
  iges_entry *entry; /* entries (nentry) */
  int nentry;
} iges_writer;

/* Start an entity's parameters; returns its DE pointer (odd line number). */
static int iges_begin(iges_writer *w, int type, int form, int color, const char *label, int subscript, int sub) {
  iges_entry *e = &w->entry[w->nentry++];
  e->type = type, e->form = form, e->color = color, e->subscript = subscript, e->subordinate = sub;
  snprintf(e->label, sizeof e->label, "%s", label);
  e->p_start = w->p.seq + 1;
  w->p.de = 2 * (w->nentry - 1) + 1;
  iges_int(&w->p, type, ',');
  return w->p.de;
}

static void iges_finish(iges_writer *w) {
  iges_end(&w->p);
  iges_entry *e = &w->entry[w->nentry - 1];
  e->p_count = w->p.seq + 1 - e->p_start;
}

/* A name property; returns its DE pointer. */
static int iges_name(iges_writer *w, const char *name) {
  int de = iges_begin(w, IGES_PROPERTY, IGES_NAME_FORM, 0, "NAME", 0, 1);
  iges_int(&w->p, 1, ',');
  iges_string(&w->p, name, ';');
  iges_finish(w);
  return de;
}

/* The pointer groups that end an entity's parameters: no associativities, one
 * property (the name). */
static void iges_tail(iges_writer *w, int name_de) {
  iges_int(&w->p, 0, ',');
  iges_int(&w->p, 1, ',');
  iges_int(&w->p, name_de, ';');
  iges_finish(w);
}

static void iges_point(iges_writer *w, const char *name, const char *label, int subscript, const double p[3],
                       int color) {
  int nm = iges_name(w, name);
  iges_begin(w, IGES_POINT, 0, color, label, subscript, 0);
  for (int k = 0; k < 3; k++) iges_real(&w->p, p[k] * EXPORT_MM_PER_M, ',');
  iges_int(&w->p, 0, ','); /* no display symbol */
  iges_tail(w, nm);
}

static void iges_line(iges_writer *w, const char *name, const char *label, int subscript, const double a[3],
                      const double dir[3], double len, int color) {
  int nm = iges_name(w, name);
  iges_begin(w, IGES_LINE, 0, color, label, subscript, 0);
  double b[3];
  hexi_v3_axpy(b, a, len, dir);
  for (int k = 0; k < 3; k++) iges_real(&w->p, a[k] * EXPORT_MM_PER_M, ',');
  for (int k = 0; k < 3; k++) iges_real(&w->p, b[k] * EXPORT_MM_PER_M, ',');
  iges_tail(w, nm);
}

hexi_status report_frames_iges(const hexi_frameset *set, const report_export_options *opt, const char *path,
                               hexi_error *err) {
  if (report_frames_check(set, path, err)) return err->status;
  export_settings es = export_settings_of(set, opt);
  int per_frame = 8 + (es.with_nodes ? 2 : 0); /* (name + entity) x (point, 3 lines, node) */
  iges_writer w;
  memset(&w, 0, sizeof w);
  w.entry = calloc((size_t)set->nframe * (size_t)per_frame, sizeof *w.entry);
  char *pbuf = NULL;
  size_t plen = 0;
  w.p.fp = open_memstream(&pbuf, &plen);
  w.p.section = 'P';
  w.p.width = IGES_P_WIDTH;
  if (!w.entry || !w.p.fp) {
    free(w.entry);
    if (w.p.fp) fclose(w.p.fp);
    free(pbuf);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for %d frames", path, set->nframe);
  }
  double max_coord = 0;
  for (int i = 0; i < set->nframe; i++) {
    const hexi_frame *f = &set->frame[i];
    char name[sizeof f->name + 4];
    iges_point(&w, f->name, "ORIGIN", i + 1, f->o, IGES_BLACK);
    snprintf(name, sizeof name, "%s_n", f->name);
    iges_line(&w, name, "NORMAL", i + 1, f->o, f->n, es.glyph, IGES_RED);
    snprintf(name, sizeof name, "%s_t", f->name);
    iges_line(&w, name, "TANGENT", i + 1, f->o, f->t, es.glyph, IGES_GREEN);
    snprintf(name, sizeof name, "%s_b", f->name);
    iges_line(&w, name, "BINORMAL", i + 1, f->o, f->b, es.glyph, IGES_BLUE);
    for (int k = 0; k < 3; k++) max_coord = fmax(max_coord, fabs(f->o[k]) + es.glyph);
    if (es.with_nodes) {
      snprintf(name, sizeof name, "%s_h", f->name);
      iges_point(&w, name, "HUMAN", i + 1, f->h, IGES_MAGENTA);
      for (int k = 0; k < 3; k++) max_coord = fmax(max_coord, fabs(f->h[k]));
    }
  }
  fclose(w.p.fp);

  hexi_outfile out;
  if (hexi_outfile_open(&out, path, err)) {
    free(w.entry);
    free(pbuf);
    return err->status;
  }
  FILE *fp = out.fp;
  iges_stream s = {fp, 'S', IGES_G_WIDTH};
  char text[256];
  snprintf(text, sizeof text, "hexi contact frames '%s': %d frames; per frame a point (116) and lines (110) along n, "
           "t, b of %g mm; millimetres.", es.title, set->nframe, es.glyph * EXPORT_MM_PER_M);
  for (const char *p = text; *p; p++) {
    if (s.len == s.width) iges_flush(&s);
    s.line[s.len++] = *p;
  }
  iges_end(&s);
  int nstart = s.seq;

  struct tm tm = export_time();
  char stamp[32];
  strftime(stamp, sizeof stamp, "%Y%m%d.%H%M%S", &tm);
  iges_stream g = {fp, 'G', IGES_G_WIDTH};
  iges_string(&g, ",", ',');                    /* 1 parameter delimiter */
  iges_string(&g, ";", ',');                    /* 2 record delimiter */
  iges_string(&g, es.title, ',');               /* 3 product id of the sender */
  iges_string(&g, export_basename(path), ',');  /* 4 file name */
  iges_string(&g, "hexi", ',');                 /* 5 native system */
  iges_string(&g, "hexi export", ',');          /* 6 preprocessor */
  iges_int(&g, 32, ',');                        /* 7 bits per integer */
  iges_int(&g, 38, ',');                        /* 8-9 single precision: max power, digits */
  iges_int(&g, 6, ',');
  iges_int(&g, 308, ',');                       /* 10-11 double precision */
  iges_int(&g, 15, ',');
  iges_string(&g, es.title, ',');               /* 12 product id of the receiver */
  iges_real(&g, 1.0, ',');                      /* 13 model space scale */
  iges_int(&g, IGES_UNIT_MM, ',');              /* 14 unit flag */
  iges_string(&g, "MM", ',');                   /* 15 unit name */
  iges_int(&g, 1, ',');                         /* 16 line weight gradations */
  iges_real(&g, 0.1, ',');                      /* 17 maximum line width, mm */
  iges_string(&g, stamp, ',');                  /* 18 date of generation */
  iges_real(&g, 1e-3, ',');                     /* 19 resolution, mm */
  iges_real(&g, max_coord * EXPORT_MM_PER_M, ','); /* 20 largest coordinate, mm */
  iges_string(&g, "hexi", ',');                 /* 21 author */
  iges_string(&g, "hexi", ',');                 /* 22 organisation */
  iges_int(&g, IGES_VERSION_5_3, ',');          /* 23 version 5.3 */
  iges_int(&g, 0, ',');                         /* 24 drafting standard: none */
  iges_string(&g, stamp, ';');                  /* 25 date of the model */
  iges_end(&g);

  int dseq = 0;
  for (int j = 0; j < w.nentry; j++) {
    const iges_entry *e = &w.entry[j];
    fprintf(fp, "%8d%8d%8d%8d%8d%8d%8d%8d%02d%02d%02d%02d%c%7d\n", e->type, e->p_start, 0, e->subordinate ? 0 : 1, 0,
            0, 0, 0, 0, e->subordinate, 0, 0, 'D', ++dseq);
    fprintf(fp, "%8d%8d%8d%8d%8d%8s%8s", e->type, 0, e->color, e->p_count, e->form, "", "");
    fprintf(fp, "%8.8s%8d%c%7d\n", e->label, e->subscript, 'D', ++dseq); /* label right-justified */
  }
  fwrite(pbuf, 1, plen, fp);
  fprintf(fp, "S%7dG%7dD%7dP%7d%40s%c%7d\n", nstart, g.seq, dseq, w.p.seq, "", 'T', 1);
  free(w.entry);
  free(pbuf);
  return hexi_outfile_commit(&out, err);
}
