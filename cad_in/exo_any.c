/* Reader for the subset of AnyScript that AnyExp4SOLIDWORKS writes for an
 * assembly: AnySeg objects with r0, Axes0, Mass, Jii, Jij, sCoM (and
 * JaboutCoMOnOff), their AnyRefNode children with sRel/ARel, and AnyDrawSTL
 * with FileName and ScaleXYZ. Written by hand: AnyScript is the AnyBody
 * Modeling System's own language and no library parses it; we do not parse the
 * language either, only declarations `Type Name = { ... };`, assignments
 * `name = value;` with numbers, strings, braces and + - * / ( ) in values,
 * `//` and block comments, and `#` preprocessor lines (skipped). Everything
 * else (joints, drivers, references `&x`, function calls) is skipped when it is
 * not one of the fields above, and an error (with its line) when it is.
 *
 * Conventions (AnyBody reference manual, as AnyExp4SOLIDWORKS uses them):
 * r0 position of the segment frame in global coordinates, m; Axes0 its rotation
 * matrix (global = Axes0 * local), written row by row; sCoM mass centre in the
 * segment frame; Jii = {Jxx, Jyy, Jzz}, Jij = {Jxy, Jxz, Jyz} (the off-diagonal
 * entries of the tensor, row-wise upper triangle), about the mass centre unless
 * JaboutCoMOnOff = Off (then about the segment origin, moved to the mass centre
 * here); sRel/ARel a node's pose in its parent (segment or node) frame;
 * ScaleXYZ multiplies STL coordinates into metres. */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/text_private.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

typedef enum tok_kind { TK_END, TK_IDENT, TK_NUMBER, TK_STRING, TK_PUNCT } tok_kind;

typedef struct token {
  tok_kind kind;
  int line;
  double number;     /* TK_NUMBER */
  char text[4096];   /* identifier, string contents, or the punctuation character */
} token;

typedef struct any_ctx {
  const char *path;
  char *src;         /* whole file */
  size_t pos;
  int line;
  token tok;         /* current token */
  cadin_exo *exo;
  int cap_seg, cap_frame;
  hexi_error *err;
} any_ctx;

static hexi_status fail_at(any_ctx *c, int line, const char *what) {
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: %s", c->path, line, what);
}

/* Advance to the next token, skipping white space, comments and # lines. */
static hexi_status next(any_ctx *c) {
  const char *s = c->src;
  for (;;) {
    while (s[c->pos] && isspace((unsigned char)s[c->pos])) {
      if (s[c->pos] == '\n') c->line++;
      c->pos++;
    }
    if (s[c->pos] == '/' && s[c->pos + 1] == '/') {
      while (s[c->pos] && s[c->pos] != '\n') c->pos++;
    } else if (s[c->pos] == '/' && s[c->pos + 1] == '*') {
      int start = c->line;
      c->pos += 2;
      while (s[c->pos] && !(s[c->pos] == '*' && s[c->pos + 1] == '/')) {
        if (s[c->pos] == '\n') c->line++;
        c->pos++;
      }
      if (!s[c->pos]) return fail_at(c, start, "comment '/*' is not closed");
      c->pos += 2;
    } else if (s[c->pos] == '#') {
      while (s[c->pos] && s[c->pos] != '\n') c->pos++;
    } else {
      break;
    }
  }
  token *t = &c->tok;
  t->line = c->line;
  t->text[0] = '\0';
  char ch = s[c->pos];
  if (!ch) {
    t->kind = TK_END;
    return HEXI_OK;
  }
  if (isalpha((unsigned char)ch) || ch == '_' || (ch == '.' && !isdigit((unsigned char)s[c->pos + 1]))) {
    size_t n = 0;
    while (isalnum((unsigned char)s[c->pos]) || s[c->pos] == '_' || s[c->pos] == '.') {
      if (n + 1 < sizeof t->text) t->text[n++] = s[c->pos];
      c->pos++;
    }
    t->text[n] = '\0';
    t->kind = TK_IDENT;
    return HEXI_OK;
  }
  if (isdigit((unsigned char)ch) || ch == '.') {
    char *end;
    errno = 0;
    t->number = strtod(s + c->pos, &end);
    if (errno == ERANGE) return fail_at(c, c->line, "number out of range");
    c->pos = (size_t)(end - s);
    t->kind = TK_NUMBER;
    return HEXI_OK;
  }
  if (ch == '"') {
    size_t n = 0;
    c->pos++;
    while (s[c->pos] && s[c->pos] != '"' && s[c->pos] != '\n') {
      if (n + 1 < sizeof t->text) t->text[n++] = s[c->pos];
      c->pos++;
    }
    if (s[c->pos] != '"') return fail_at(c, c->line, "string is not closed on its line");
    c->pos++;
    t->text[n] = '\0';
    t->kind = TK_STRING;
    return HEXI_OK;
  }
  t->kind = TK_PUNCT;
  t->text[0] = ch;
  t->text[1] = '\0';
  c->pos++;
  return HEXI_OK;
}

static int is_punct(const any_ctx *c, char ch) { return c->tok.kind == TK_PUNCT && c->tok.text[0] == ch; }

static hexi_status expect(any_ctx *c, char ch) {
  if (!is_punct(c, ch)) {
    char msg[700];
    snprintf(msg, sizeof msg, "expected '%c' but found '%.200s'", ch, c->tok.kind == TK_END ? "end of file" : c->tok.text);
    return fail_at(c, c->tok.line, msg);
  }
  return next(c);
}

/* Skip a value up to (not including) the ';' that ends it, balancing brackets. */
static hexi_status skip_value(any_ctx *c) {
  int depth = 0, start = c->tok.line;
  for (;;) {
    if (c->tok.kind == TK_END) return fail_at(c, start, "value is not closed by ';'");
    if (depth == 0 && is_punct(c, ';')) return HEXI_OK;
    if (is_punct(c, '{') || is_punct(c, '(')) depth++;
    if (is_punct(c, '}') || is_punct(c, ')')) depth--;
    hexi_status st = next(c);
    if (st) return st;
  }
}

/* ---------------------------------------------------------------- numeric values */

static hexi_status expr(any_ctx *c, double *x);

static hexi_status factor(any_ctx *c, double *x) {
  hexi_status st;
  if (is_punct(c, '-') || is_punct(c, '+')) {
    int neg = is_punct(c, '-');
    if ((st = next(c)) || (st = factor(c, x))) return st;
    if (neg) *x = -*x;
    return HEXI_OK;
  }
  if (is_punct(c, '(')) {
    if ((st = next(c)) || (st = expr(c, x))) return st;
    return expect(c, ')');
  }
  if (c->tok.kind == TK_NUMBER) {
    *x = c->tok.number;
    return next(c);
  }
  if (c->tok.kind == TK_IDENT && !strcmp(c->tok.text, "pi")) {
    *x = HEXI_PI;
    return next(c);
  }
  char msg[700];
  snprintf(msg, sizeof msg,
           "'%.200s' in a value hexi needs: only numbers, pi and + - * / ( ) are understood here (not references or functions); "
           "write the number",
           c->tok.kind == TK_END ? "end of file" : c->tok.text);
  return fail_at(c, c->tok.line, msg);
}

static hexi_status term(any_ctx *c, double *x) {
  hexi_status st = factor(c, x);
  while (!st && (is_punct(c, '*') || is_punct(c, '/'))) {
    int div = is_punct(c, '/');
    double y;
    if ((st = next(c)) || (st = factor(c, &y))) return st;
    *x = div ? *x / y : *x * y;
  }
  return st;
}

static hexi_status expr(any_ctx *c, double *x) {
  hexi_status st = term(c, x);
  while (!st && (is_punct(c, '+') || is_punct(c, '-'))) {
    int sub = is_punct(c, '-');
    double y;
    if ((st = next(c)) || (st = term(c, &y))) return st;
    *x = sub ? *x - y : *x + y;
  }
  return st;
}

/* A value of rows x cols numbers: a scalar (1x1), {a,b,c} (1x3) or {{..},{..},{..}} (3x3). */
static hexi_status numbers(any_ctx *c, const char *field, int rows, int cols, double *x) {
  hexi_status st;
  int line = c->tok.line;
  char msg[256];
  snprintf(msg, sizeof msg, "%.100s needs %s", field, rows * cols == 1 ? "a number" : rows == 1 ? "{x, y, z}" : "a 3x3 matrix {{..},{..},{..}}");
  if (rows * cols == 1) return expr(c, x);
  if (!is_punct(c, '{')) return fail_at(c, line, msg);
  if ((st = next(c))) return st;
  for (int r = 0; r < rows; r++) {
    if (rows > 1 && (st = expect(c, '{'))) return st;
    for (int k = 0; k < cols; k++) {
      if ((st = expr(c, &x[r * cols + k]))) return st;
      if (k + 1 < cols && !is_punct(c, ',')) return fail_at(c, line, msg);
      if (k + 1 < cols && (st = next(c))) return st;
    }
    if (rows > 1 && (st = expect(c, '}'))) return st;
    if (r + 1 < rows && !is_punct(c, ',')) return fail_at(c, line, msg);
    if (r + 1 < rows && (st = next(c))) return st;
  }
  if (!is_punct(c, '}')) return fail_at(c, line, msg);
  return next(c);
}

/* ---------------------------------------------------------------- objects */

typedef enum obj_kind { OBJ_OTHER, OBJ_SEG, OBJ_NODE, OBJ_STL } obj_kind;

/* What a body belongs to while parsing. Poses of nodes are read relative to
 * their parent; when a node's body ends, every frame and mesh made inside it is
 * moved into the parent's frame (left-multiplied by the node's sRel/ARel), so at
 * the segment level all of them are in the segment frame. */
typedef struct scope {
  int seg;            /* segment index, -1 outside any AnySeg */
  cadin_pose pose;    /* a node's sRel/ARel as read so far (relative to its parent) */
  char prefix[256];   /* "<segment>.<node>..." for frame names */
} scope;

static hexi_status body(any_ctx *c, obj_kind kind, const char *name, const scope *outer, int line);

/* A body starts when '{' is followed by '}' or by NAME (NAME | '&' | '=' ...),
 * i.e. statements, and not by a value list. */
static int looks_like_body(any_ctx *c) {
  size_t save_pos = c->pos;
  int save_line = c->line;
  token save = c->tok;
  int yes = 0;
  if (next(c) == HEXI_OK) {
    if (is_punct(c, '}')) yes = 1;
    else if (c->tok.kind == TK_IDENT) {
      if (next(c) == HEXI_OK) yes = c->tok.kind == TK_IDENT || is_punct(c, '&') || is_punct(c, '=');
    }
  }
  c->pos = save_pos;
  c->line = save_line;
  c->tok = save;
  return yes;
}

/* One statement inside a body (or at file level): a declaration, an
 * assignment or a stray ';'. sc->seg >= 0 inside an AnySeg. */
static hexi_status statement(any_ctx *c, obj_kind kind, scope *sc, int *seen_jabout) {
  hexi_status st;
  if (is_punct(c, ';')) return next(c);
  if (c->tok.kind != TK_IDENT) {
    char msg[600];
    snprintf(msg, sizeof msg, "unexpected '%.200s'; expected a declaration 'Type Name = {...};' or an assignment 'name = value;'",
             c->tok.text);
    return fail_at(c, c->tok.line, msg);
  }
  char first[512];
  int line = c->tok.line;
  snprintf(first, sizeof first, "%.500s", c->tok.text);
  if ((st = next(c))) return st;
  if (is_punct(c, '=')) { /* assignment */
    if ((st = next(c))) return st;
    cadin_exo *exo = c->exo;
    cadin_exo_segment *seg = sc->seg >= 0 ? &exo->segment[sc->seg] : NULL;
    if (kind == OBJ_SEG) {
      if (!strcmp(first, "r0")) { seg->has_pose0 = 1; return numbers(c, first, 1, 3, seg->pose0.p); }
      if (!strcmp(first, "Axes0")) { seg->has_pose0 = 1; return numbers(c, first, 3, 3, seg->pose0.R); }
      if (!strcmp(first, "Mass")) return numbers(c, first, 1, 1, &seg->mass);
      if (!strcmp(first, "sCoM")) return numbers(c, first, 1, 3, seg->com);
      if (!strcmp(first, "Jii")) {
        double d[3];
        if ((st = numbers(c, first, 1, 3, d))) return st;
        seg->inertia[0] = d[0]; seg->inertia[4] = d[1]; seg->inertia[8] = d[2];
        return HEXI_OK;
      }
      if (!strcmp(first, "Jij")) {
        double o[3];
        if ((st = numbers(c, first, 1, 3, o))) return st;
        seg->inertia[1] = seg->inertia[3] = o[0];
        seg->inertia[2] = seg->inertia[6] = o[1];
        seg->inertia[5] = seg->inertia[7] = o[2];
        return HEXI_OK;
      }
      if (!strcmp(first, "JaboutCoMOnOff")) {
        if (c->tok.kind != TK_IDENT || (strcmp(c->tok.text, "On") && strcmp(c->tok.text, "Off")))
          return fail_at(c, line, "JaboutCoMOnOff must be On or Off");
        *seen_jabout = !strcmp(c->tok.text, "On") ? 1 : 2;
        return next(c);
      }
    } else if (kind == OBJ_NODE) {
      if (!strcmp(first, "sRel")) return numbers(c, first, 1, 3, sc->pose.p);
      if (!strcmp(first, "ARel")) return numbers(c, first, 3, 3, sc->pose.R);
    } else if (kind == OBJ_STL && seg) {
      cadin_exo_mesh *m = &seg->mesh[seg->nmesh - 1];
      if (!strcmp(first, "FileName")) {
        if (c->tok.kind != TK_STRING) return fail_at(c, line, "FileName needs a string \"...\"");
        if (cadin_path_relative_to(c->path, c->tok.text, m->file, sizeof m->file))
          return fail_at(c, line, "FileName is too long");
        return next(c);
      }
      if (!strcmp(first, "ScaleXYZ")) return numbers(c, first, 1, 3, m->scale);
    }
    return skip_value(c);
  }
  /* declaration: Type [&] Name = value-or-body ; */
  int is_ref = 0;
  if (is_punct(c, '&')) {
    is_ref = 1;
    if ((st = next(c))) return st;
  }
  if (c->tok.kind != TK_IDENT) {
    char msg[700];
    snprintf(msg, sizeof msg, "after '%.200s' expected a name or '=', found '%.200s'", first, c->tok.text);
    return fail_at(c, line, msg);
  }
  char name[CADIN_LABEL_MAX];
  if (strlen(c->tok.text) >= sizeof name) return fail_at(c, line, "name longer than 127 characters");
  memcpy(name, c->tok.text, strlen(c->tok.text) + 1);
  if ((st = next(c))) return st;
  if (is_punct(c, ';')) return HEXI_OK; /* declaration without a value */
  if ((st = expect(c, '='))) return st;
  if (!is_ref && is_punct(c, '{') && looks_like_body(c)) {
    obj_kind k = !strcmp(first, "AnySeg") ? OBJ_SEG
                 : !strcmp(first, "AnyRefNode") ? OBJ_NODE
                 : !strcmp(first, "AnyDrawSTL") ? OBJ_STL
                                                 : OBJ_OTHER;
    if (k == OBJ_SEG && sc->seg >= 0) return fail_at(c, line, "an AnySeg inside an AnySeg is not supported");
    if ((k == OBJ_NODE || k == OBJ_STL) && sc->seg < 0) k = OBJ_OTHER; /* not on a segment: nothing to attach to */
    if ((st = next(c)) || (st = body(c, k, name, sc, line))) return st;
    return expect(c, '}');
  }
  return skip_value(c);
}

/* Statements up to the closing '}' (not consumed) or end of file, of an object
 * declared on line. */
static hexi_status body(any_ctx *c, obj_kind kind, const char *name, const scope *outer, int line) {
  cadin_exo *exo = c->exo;
  hexi_status st;
  scope sc = *outer;
  int jabout = 0;
  if (kind == OBJ_SEG) {
    if ((st = cadin_exo_grow((void **)&exo->segment, &c->cap_seg, exo->nsegment + 1, sizeof *exo->segment, c->err)))
      return st;
    sc.seg = exo->nsegment++;
    cadin_exo_segment *s = &exo->segment[sc.seg];
    snprintf(s->name, sizeof s->name, "%s", name);
    s->line = line;
    s->mass = NAN;
    cadin_pose_identity(&s->pose0);
    cadin_pose_identity(&sc.pose);
    snprintf(sc.prefix, sizeof sc.prefix, "%s", name);
  } else if (kind == OBJ_NODE) {
    cadin_pose_identity(&sc.pose);
    snprintf(sc.prefix, sizeof sc.prefix, "%.126s.%.126s", outer->prefix, name);
  } else if (kind == OBJ_STL) {
    cadin_exo_segment *s = &exo->segment[sc.seg];
    int cap = s->nmesh;
    if ((st = cadin_exo_grow((void **)&s->mesh, &cap, s->nmesh + 1, sizeof *s->mesh, c->err))) return st;
    cadin_exo_mesh *m = &s->mesh[s->nmesh++];
    snprintf(m->unit, sizeof m->unit, "m");
    m->scale[0] = m->scale[1] = m->scale[2] = 1.0;
    cadin_pose_identity(&m->pose);
  }
  int mesh_start = sc.seg >= 0 ? exo->segment[sc.seg].nmesh : 0, frame_start = exo->nframe;
  while (c->tok.kind != TK_END && !is_punct(c, '}'))
    if ((st = statement(c, kind, &sc, &jabout))) return st;
  if ((kind == OBJ_SEG || kind == OBJ_NODE) &&
      cadin_rotation_error(kind == OBJ_SEG ? exo->segment[sc.seg].pose0.R : sc.pose.R) > CADIN_ROTATION_TOL)
    return fail_at(c, line, kind == OBJ_SEG ? "Axes0 is not a rotation matrix (orthonormal, determinant +1)"
                                            : "ARel is not a rotation matrix (orthonormal, determinant +1)");
  if (kind == OBJ_SEG) {
    cadin_exo_segment *s = &exo->segment[sc.seg];
    if (jabout == 2) { /* about the segment origin: parallel-axis theorem to the mass centre */
      const double *r = s->com;
      double rr = hexi_v3_dot(r, r);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) s->inertia[3 * i + j] -= s->mass * ((i == j ? rr : 0.0) - r[i] * r[j]);
    }
  } else if (kind == OBJ_NODE) {
    cadin_exo_segment *s = &exo->segment[sc.seg];
    for (int i = mesh_start; i < s->nmesh; i++) cadin_pose_compose(&sc.pose, &s->mesh[i].pose, &s->mesh[i].pose);
    for (int i = frame_start; i < exo->nframe; i++) cadin_pose_compose(&sc.pose, &exo->frame[i].pose, &exo->frame[i].pose);
    if ((st = cadin_exo_grow((void **)&exo->frame, &c->cap_frame, exo->nframe + 1, sizeof *exo->frame, c->err))) return st;
    cadin_exo_frame *f = &exo->frame[exo->nframe++];
    if (strlen(sc.prefix) >= sizeof f->name) return fail_at(c, line, "node path longer than 127 characters");
    memcpy(f->name, sc.prefix, strlen(sc.prefix) + 1);
    snprintf(f->segment, sizeof f->segment, "%s", s->name);
    f->pose = sc.pose;
    f->line = line;
  } else if (kind == OBJ_STL) {
    cadin_exo_mesh *m = &exo->segment[sc.seg].mesh[exo->segment[sc.seg].nmesh - 1];
    if (!m->file[0]) return fail_at(c, line, "AnyDrawSTL without FileName");
    const char *bad = cadin_file_problem(m->file);
    if (bad) {
      char msg[4400];
      snprintf(msg, sizeof msg, "segment '%s': STL file '%s' %s (FileName is taken relative to the .any file)",
               exo->segment[sc.seg].name, m->file, bad);
      return fail_at(c, line, msg);
    }
  }
  return HEXI_OK;
}

hexi_status cadin_exo_read_any(const char *path, cadin_exo **out, hexi_error *err) {
  *out = NULL;
  FILE *fp = fopen(path, "rb");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open AnyScript file (%s)", path, strerror(errno));
  any_ctx c = {path, NULL, 0, 1, {0}, calloc(1, sizeof(cadin_exo)), 0, 0, err};
  hexi_status st = HEXI_OK;
  fseek(fp, 0, SEEK_END);
  long len = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  c.src = len >= 0 ? malloc((size_t)len + 1) : NULL;
  if (!c.src || !c.exo || fread(c.src, 1, (size_t)len, fp) != (size_t)len) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: cannot read the file", path);
    goto done;
  }
  c.src[len] = '\0';
  snprintf(c.exo->source, sizeof c.exo->source, "%s", path);
  snprintf(c.exo->format, sizeof c.exo->format, "AnyExp");
  scope top = {.seg = -1};
  cadin_pose_identity(&top.pose);
  if ((st = next(&c)) || (st = body(&c, OBJ_OTHER, "", &top, 1))) goto done;
  if (c.tok.kind != TK_END) {
    st = fail_at(&c, c.tok.line, "'}' without a matching '{'");
    goto done;
  }
  st = cadin_exo_validate(c.exo, err);
done:
  fclose(fp);
  free(c.src);
  if (st) cadin_exo_free(c.exo);
  else *out = c.exo;
  return st;
}
