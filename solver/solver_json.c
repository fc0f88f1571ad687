/* JSON I/O of problems and solutions (cJSON), in the format of docs/solver.md. */
#include "solver/solver.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Line and column (1-based) of pos in text. */
static void line_col(const char *text, const char *pos, int *line, int *col) {
  *line = 1;
  *col = 1;
  for (const char *c = text; *c && c < pos; c++) {
    if (*c == '\n') {
      (*line)++;
      *col = 1;
    } else {
      (*col)++;
    }
  }
}

/* Offsets of the object keys of a JSON text that cJSON has parsed, in document order: a key,
 * then the keys inside its value (the order of a pre-order walk of cJSON's tree, whose nodes
 * keep no position). Returns the count, or -1 when out of memory or nested too deeply to follow
 * (cJSON refuses deeper nesting anyway). */
static long key_offsets(const char *text, long **out) {
  enum { DEPTH = 1100 };
  char in_obj[DEPTH], want_key[DEPTH];
  int depth = 0;
  long n = 0, cap = 64;
  long *off = malloc(sizeof(long) * (size_t)cap);
  if (!off) return -1;
  for (const char *c = text; *c; c++) {
    if (*c == '{' || *c == '[') {
      if (++depth >= DEPTH) goto fail;
      in_obj[depth] = want_key[depth] = *c == '{';
    } else if (*c == '}' || *c == ']') {
      if (depth > 0) depth--;
    } else if (*c == ',') {
      if (depth > 0 && in_obj[depth]) want_key[depth] = 1;
    } else if (*c == '"') {
      if (depth > 0 && in_obj[depth] && want_key[depth]) {
        if (n == cap) {
          long *more = realloc(off, sizeof(long) * (size_t)(cap * 2));
          if (!more) goto fail;
          off = more;
          cap *= 2;
        }
        off[n++] = c - text;
        want_key[depth] = 0;
      }
      for (c++; *c && *c != '"'; c++)
        if (*c == '\\' && c[1]) c++;
      if (!*c) break;
    }
  }
  *out = off;
  return n;
fail:
  free(off);
  return -1;
}

/* The keys of a problem in document order, for the check of unknown and duplicate keys. */
typedef struct {
  const char *text, *src;
  const long *off; /* key offsets (key_offsets); NULL when unknown */
  long noff, k;    /* their count; the index of the next key */
} key_walk;

static long count_keys(const cJSON *v) {
  long n = 0;
  for (const cJSON *c = v->child; c; c = c->next) n += (cJSON_IsObject(v) ? 1 : 0) + count_keys(c);
  return n;
}

/* "SRC:LINE:COL" of key index k in buf (just "SRC" when its position is unknown); without src,
 * "line LINE, column COL" ("an unknown place"). */
static const char *key_where(const key_walk *w, long k, const char *src, char *buf, size_t size) {
  int line, col;
  if (!w->off || k < 0 || k >= w->noff) {
    snprintf(buf, size, "%s", src ? src : "an unknown place");
  } else {
    line_col(w->text, w->text + w->off[k], &line, &col);
    if (src) snprintf(buf, size, "%s:%d:%d", src, line, col);
    else snprintf(buf, size, "line %d, column %d", line, col);
  }
  return buf;
}

static const char *const ROOT_KEYS[] = {"m", "n", "d", "columns", "criterion", NULL};
static const char *const COLUMN_KEYS[] = {"name", "kind", "strength", "upper", "rows", "vals", NULL};
static const char *const CRITERION_KEYS[] = {"type", "power", NULL};

/* Every key of obj (described as what) one of allowed and none twice; the keys of the problem's
 * columns and criterion are checked the same way on the way down. */
static hexi_status check_keys(key_walk *w, const cJSON *obj, const char *what, const char *const *allowed,
                              hexi_error *err) {
  char at[1200], first[64];
  for (const cJSON *c = obj->child; c; c = c->next) {
    long k = w->k++;
    int a = 0;
    while (allowed[a] && strcmp(allowed[a], c->string)) a++;
    if (!allowed[a]) {
      char list[160] = "";
      for (int b = 0; allowed[b]; b++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s\"%s\"", b ? ", " : "", allowed[b]);
      return hexi_fail(err, HEXI_EINPUT, "%s: unknown key \"%s\" in %s; its keys are %s (docs/solver.md)",
                       key_where(w, k, w->src, at, sizeof at), c->string, what, list);
    }
    long kb = k;
    for (const cJSON *b = c->prev; b && b != obj->child->prev; b = b->prev) {
      kb -= 1 + count_keys(b);
      if (!strcmp(b->string, c->string))
        return hexi_fail(err, HEXI_EINPUT, "%s: duplicate key \"%s\" in %s (first at %s); keep one",
                         key_where(w, k, w->src, at, sizeof at), c->string, what, key_where(w, kb, NULL, first, sizeof first));
    }
    if (allowed == ROOT_KEYS && !strcmp(c->string, "columns") && cJSON_IsArray(c)) {
      int i = 0;
      for (const cJSON *e = c->child; e; e = e->next, i++) {
        char col[32];
        snprintf(col, sizeof col, "column %d", i);
        if (!cJSON_IsObject(e)) w->k += count_keys(e);
        else if (check_keys(w, e, col, COLUMN_KEYS, err)) return HEXI_EINPUT;
      }
    } else if (allowed == ROOT_KEYS && !strcmp(c->string, "criterion") && cJSON_IsObject(c)) {
      if (check_keys(w, c, "the criterion", CRITERION_KEYS, err)) return HEXI_EINPUT;
    } else {
      w->k += count_keys(c);
    }
  }
  return HEXI_OK;
}

static hexi_status get_int(const cJSON *obj, const char *key, const char *src, const char *where, int *out,
                           hexi_error *err) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (!v) return hexi_fail(err, HEXI_EINPUT, "%s: %s has no \"%s\"", src, where, key);
  if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble) || v->valuedouble != floor(v->valuedouble) ||
      fabs(v->valuedouble) > 2147483647.0)
    return hexi_fail(err, HEXI_EINPUT, "%s: %s \"%s\" must be an integer", src, where, key);
  *out = (int)v->valuedouble;
  return HEXI_OK;
}

static hexi_status get_number(const cJSON *v, const char *src, const char *what, double *out, hexi_error *err) {
  if (!cJSON_IsNumber(v))
    return hexi_fail(err, HEXI_EINPUT, "%s: %s must be a number", src, what);
  if (!isfinite(v->valuedouble))
    return hexi_fail(err, HEXI_EINPUT, "%s: %s is not finite (%g); use a finite number", src, what, v->valuedouble);
  *out = v->valuedouble;
  return HEXI_OK;
}

static hexi_status parse_criterion(const cJSON *c, const char *src, solver_criterion *crit, hexi_error *err) {
  const cJSON *type = cJSON_GetObjectItemCaseSensitive(c, "type");
  if (!cJSON_IsString(type))
    return hexi_fail(err, HEXI_EINPUT, "%s: criterion needs \"type\": \"polynomial\" or \"minmax\"", src);
  if (!strcmp(type->valuestring, "minmax")) {
    crit->type = SOLVER_MINMAX;
    return HEXI_OK;
  }
  if (strcmp(type->valuestring, "polynomial"))
    return hexi_fail(err, HEXI_EINPUT, "%s: criterion type \"%s\" is not \"polynomial\" or \"minmax\"", src,
                     type->valuestring);
  crit->type = SOLVER_POLYNOMIAL;
  crit->power = SOLVER_POWER_DEFAULT;
  const cJSON *pw = cJSON_GetObjectItemCaseSensitive(c, "power");
  if (pw && get_number(pw, src, "criterion power", &crit->power, err)) return HEXI_EINPUT;
  if (!(crit->power > SOLVER_POWER_MIN && crit->power <= SOLVER_POWER_MAX))
    return hexi_fail(err, HEXI_EINPUT, "%s: criterion power %g is outside (1, 5]", src, crit->power);
  return HEXI_OK;
}

static hexi_status parse_doc(const cJSON *root, const char *src, solver_problem **out, hexi_error *err) {
  if (!cJSON_IsObject(root)) return hexi_fail(err, HEXI_EINPUT, "%s: the problem must be a JSON object", src);
  int m, n;
  if (get_int(root, "m", src, "the problem", &m, err) || get_int(root, "n", src, "the problem", &n, err))
    return HEXI_EINPUT;
  if (m < 1 || n < 1) return hexi_fail(err, HEXI_EINPUT, "%s: m = %d and n = %d must both be >= 1", src, m, n);
  const cJSON *d = cJSON_GetObjectItemCaseSensitive(root, "d");
  const cJSON *cols = cJSON_GetObjectItemCaseSensitive(root, "columns");
  if (!cJSON_IsArray(d)) return hexi_fail(err, HEXI_EINPUT, "%s: \"d\" must be an array of m = %d numbers", src, m);
  if (cJSON_GetArraySize(d) != m)
    return hexi_fail(err, HEXI_EINPUT, "%s: \"d\" has %d numbers but m = %d", src, cJSON_GetArraySize(d), m);
  if (!cJSON_IsArray(cols))
    return hexi_fail(err, HEXI_EINPUT, "%s: \"columns\" must be an array of n = %d objects", src, n);
  if (cJSON_GetArraySize(cols) != n)
    return hexi_fail(err, HEXI_EINPUT, "%s: \"columns\" has %d entries but n = %d", src, cJSON_GetArraySize(cols), n);
  long nnz = 0;
  const cJSON *c;
  cJSON_ArrayForEach(c, cols) {
    const cJSON *rows = cJSON_GetObjectItemCaseSensitive(c, "rows");
    if (cJSON_IsArray(rows)) nnz += cJSON_GetArraySize(rows);
  }
  if (nnz > 2147483647L) return hexi_fail(err, HEXI_EINPUT, "%s: too many entries (%ld)", src, nnz);
  solver_problem *p = solver_problem_create(m, n, (int)nnz);
  if (!p) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for a problem of %d x %d with %ld entries", m, n, nnz);
  /* the column (+1) that last used each row, for duplicate rows within a column */
  int *row_col = calloc((size_t)m, sizeof(int));
  if (!row_col) {
    solver_problem_destroy(p);
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for a problem of %d x %d", m, n);
  }
  char what[160];
  int j = 0;
  const cJSON *v;
  cJSON_ArrayForEach(v, d) {
    snprintf(what, sizeof what, "d[%d]", j);
    if (get_number(v, src, what, &p->d[j], err)) goto bad;
    j++;
  }
  int i = 0, k = 0;
  cJSON_ArrayForEach(c, cols) {
    if (!cJSON_IsObject(c)) {
      hexi_fail(err, HEXI_EINPUT, "%s: column %d must be an object", src, i);
      goto bad;
    }
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(c, "name");
    if (name && !cJSON_IsString(name)) {
      hexi_fail(err, HEXI_EINPUT, "%s: column %d: \"name\" must be a string", src, i);
      goto bad;
    }
    if (name) p->name[i] = strdup(name->valuestring);
    const char *nm = name ? name->valuestring : "(unnamed)";
    const cJSON *kind = cJSON_GetObjectItemCaseSensitive(c, "kind");
    if (!kind || (cJSON_IsString(kind) && !strcmp(kind->valuestring, "unilateral"))) p->kind[i] = SOLVER_UNILATERAL;
    else if (cJSON_IsString(kind) && !strcmp(kind->valuestring, "free")) p->kind[i] = SOLVER_FREE;
    else {
      hexi_fail(err, HEXI_EINPUT, "%s: column %d '%s': \"kind\" must be \"unilateral\" or \"free\"", src, i, nm);
      goto bad;
    }
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(c, "strength");
    if (p->kind[i] == SOLVER_UNILATERAL) {
      snprintf(what, sizeof what, "column %d '%s': \"strength\"", i, nm);
      if (!s) {
        hexi_fail(err, HEXI_EINPUT, "%s: %s is missing; a unilateral unknown needs its strength in N", src, what);
        goto bad;
      }
      if (get_number(s, src, what, &p->strength[i], err)) goto bad;
      if (p->strength[i] < 0) {
        hexi_fail(err, HEXI_EINPUT, "%s: %s is %g N; strengths must be >= 0", src, what, p->strength[i]);
        goto bad;
      }
    } else {
      p->strength[i] = 0;
    }
    const cJSON *up = cJSON_GetObjectItemCaseSensitive(c, "upper");
    if (up && !cJSON_IsNull(up)) {
      snprintf(what, sizeof what, "column %d '%s': \"upper\"", i, nm);
      if (get_number(up, src, what, &p->upper[i], err)) goto bad;
      if (!(p->upper[i] > 0)) {
        hexi_fail(err, HEXI_EINPUT, "%s: %s is %g; an upper activation bound must be > 0", src, what, p->upper[i]);
        goto bad;
      }
    }
    const cJSON *rows = cJSON_GetObjectItemCaseSensitive(c, "rows");
    const cJSON *vals = cJSON_GetObjectItemCaseSensitive(c, "vals");
    if (!cJSON_IsArray(rows) || !cJSON_IsArray(vals) || cJSON_GetArraySize(rows) != cJSON_GetArraySize(vals)) {
      hexi_fail(err, HEXI_EINPUT, "%s: column %d '%s' needs \"rows\" and \"vals\" arrays of the same length", src, i,
                nm);
      goto bad;
    }
    p->col_start[i] = k;
    const cJSON *r = rows->child, *x = vals->child;
    for (int q = 0; r && x; r = r->next, x = x->next, q++, k++) {
      snprintf(what, sizeof what, "column %d '%s': rows[%d]", i, nm, q);
      double rv = 0;
      if (get_number(r, src, what, &rv, err)) goto bad;
      if (rv != floor(rv) || rv < 0 || rv >= m) {
        hexi_fail(err, HEXI_EINPUT, "%s: %s = %g is not a row index in [0, %d)", src, what, rv, m);
        goto bad;
      }
      if (row_col[(int)rv] == i + 1) {
        hexi_fail(err, HEXI_EINPUT, "%s: %s = %d appears twice in the column; give each row once (add the values)",
                  src, what, (int)rv);
        goto bad;
      }
      row_col[(int)rv] = i + 1;
      p->row[k] = (int)rv;
      snprintf(what, sizeof what, "column %d '%s': vals[%d]", i, nm, q);
      if (get_number(x, src, what, &p->val[k], err)) goto bad;
    }
    i++;
  }
  p->col_start[n] = k;
  const cJSON *crit = cJSON_GetObjectItemCaseSensitive(root, "criterion");
  if (crit && parse_criterion(crit, src, &p->criterion, err)) goto bad;
  if (solver_problem_check(p, err)) goto bad;
  free(row_col);
  *out = p;
  return HEXI_OK;
bad:
  free(row_col);
  solver_problem_destroy(p);
  return err && err->status ? err->status : HEXI_EINPUT;
}

hexi_status solver_problem_parse_json(const char *text, const char *source, solver_problem **prob,
                                      hexi_error *err) {
  *prob = NULL;
  const char *end = NULL;
  cJSON *root = cJSON_ParseWithOpts(text, &end, 1);
  if (!root) {
    const char *at = end ? end : cJSON_GetErrorPtr();
    int line = 0, col = 0;
    if (at) line_col(text, at, &line, &col);
    return hexi_fail(err, HEXI_EINPUT, "%s:%d:%d: malformed JSON near here; fix the syntax (numbers must be finite, "
                     "no trailing commas)", source, line, col);
  }
  hexi_status st = HEXI_OK;
  if (cJSON_IsObject(root)) {
    long *off = NULL;
    key_walk w = {text, source, NULL, 0, 0};
    w.noff = key_offsets(text, &off);
    w.off = w.noff >= 0 ? off : NULL;
    st = check_keys(&w, root, "the problem", ROOT_KEYS, err);
    free(off);
  }
  if (!st) st = parse_doc(root, source, prob, err);
  cJSON_Delete(root);
  return st;
}

hexi_status solver_problem_read_json(const char *path, solver_problem **prob, hexi_error *err) {
  *prob = NULL;
  FILE *fp = fopen(path, "rb");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open (%s)", path, strerror(errno));
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + len, 1, cap - len - 1, fp);
    len += got;
    if (len + 1 < cap) break;
    char *nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int rerr = ferror(fp);
  fclose(fp);
  if (!buf) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory reading the file", path);
  if (rerr) {
    free(buf);
    return hexi_fail(err, HEXI_EINPUT, "%s: read error", path);
  }
  buf[len] = '\0';
  if (strlen(buf) != len) {
    free(buf);
    return hexi_fail(err, HEXI_EINPUT, "%s: contains a NUL byte; it is not a JSON text file", path);
  }
  hexi_status st = solver_problem_parse_json(buf, path, prob, err);
  free(buf);
  return st;
}

/* A number that strtod gives back bit for bit, or null when not finite. */
static void put_num(FILE *fp, double x) {
  char b[32];
  if (isfinite(x)) fputs(hexi_fmt_double(b, x), fp);
  else fputs("null", fp);
}

static void put_array(FILE *fp, const double *x, int n) {
  fputc('[', fp);
  for (int i = 0; i < n; i++) {
    if (i) fputc(',', fp);
    put_num(fp, x[i]);
  }
  fputc(']', fp);
}

static void put_string(FILE *fp, const char *s) {
  fputc('"', fp);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(fp, "\\%c", c);
    else if (c < 0x20) fprintf(fp, "\\u%04x", c);
    else fputc(c, fp);
  }
  fputc('"', fp);
}

hexi_status solver_problem_print_json(const solver_problem *p, FILE *fp, hexi_error *err) {
  fprintf(fp, "{\"m\": %d, \"n\": %d,\n \"d\": ", p->m, p->n);
  put_array(fp, p->d, p->m);
  fputs(",\n \"columns\": [\n", fp);
  for (int i = 0; i < p->n; i++) {
    fputs("  {", fp);
    if (p->name && p->name[i]) {
      fputs("\"name\": ", fp);
      put_string(fp, p->name[i]);
      fputs(", ", fp);
    }
    if (p->kind[i] == SOLVER_FREE) {
      fputs("\"kind\": \"free\"", fp);
    } else {
      fputs("\"kind\": \"unilateral\", \"strength\": ", fp);
      put_num(fp, p->strength[i]);
      if (isfinite(p->upper[i])) {
        fputs(", \"upper\": ", fp);
        put_num(fp, p->upper[i]);
      }
    }
    fputs(", \"rows\": [", fp);
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) fprintf(fp, "%s%d", k > p->col_start[i] ? "," : "", p->row[k]);
    fputs("], \"vals\": ", fp);
    put_array(fp, p->val + p->col_start[i], p->col_start[i + 1] - p->col_start[i]);
    fprintf(fp, "}%s\n", i + 1 < p->n ? "," : "");
  }
  fputs(" ],\n \"criterion\": ", fp);
  if (p->criterion.type == SOLVER_MINMAX) {
    fputs("{\"type\": \"minmax\"}", fp);
  } else {
    fputs("{\"type\": \"polynomial\", \"power\": ", fp);
    put_num(fp, p->criterion.power);
    fputc('}', fp);
  }
  fputs("}\n", fp);
  if (ferror(fp)) return hexi_fail(err, HEXI_ECOMPUTE, "writing the problem JSON failed");
  return HEXI_OK;
}

hexi_status solver_problem_write_json(const solver_problem *p, const char *path, hexi_error *err) {
  hexi_outfile out;
  hexi_status st = hexi_outfile_open(&out, path, err);
  if (st) return st;
  st = solver_problem_print_json(p, out.fp, err);
  if (st) {
    hexi_outfile_abort(&out);
    return hexi_fail(err, st, "%s: writing the problem JSON failed", path);
  }
  return hexi_outfile_commit(&out, err);
}

hexi_status solver_result_write_json(const solver_result *r, FILE *fp, hexi_error *err) {
  fprintf(fp, "{\"status\": \"%s\",\n \"objective\": ", solver_status_name(r->status));
  put_num(fp, r->objective);
  fputs(",\n \"f\": ", fp);
  put_array(fp, r->f, r->n);
  fputs(",\n \"activation\": ", fp);
  put_array(fp, r->activation, r->n);
  fputs(",\n \"multipliers\": ", fp);
  put_array(fp, r->multiplier, r->m);
  fputs(",\n \"kkt\": {\"primal\": ", fp);
  put_num(fp, r->kkt_primal);
  fputs(", \"stationarity\": ", fp);
  put_num(fp, r->kkt_stationarity);
  fputs(", \"complementarity\": ", fp);
  put_num(fp, r->kkt_complementarity);
  fprintf(fp, "},\n \"iterations\": %d,\n \"solver\": \"%s\",\n \"time_ms\": ", r->iterations,
          solver_method_name(r->method));
  put_num(fp, r->solve_ms);
  fputs(",\n \"reaction_residual\": ", fp);
  put_num(fp, r->reaction_residual);
  if (r->status == SOLVER_INFEASIBLE) {
    fputs(",\n \"infeasible_rows\": [", fp);
    for (int k = 0; k < r->ninfeasible_row; k++) fprintf(fp, "%s%d", k ? "," : "", r->infeasible_row[k]);
    fputc(']', fp);
  }
  fputs("}\n", fp);
  if (ferror(fp)) return hexi_fail(err, HEXI_ECOMPUTE, "writing the solution JSON failed");
  return HEXI_OK;
}
