/* Helpers of the YAML readers (libfyaml), shared by exo_yaml.c and study.c: see yaml_private.h. */
#include "cad_in/yaml_private.h"
#include "cad_in/exo_private.h"
#include "cad_in/text_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (HEXI_PI / 180.0)

/* 1-based line of a node (a mapping or sequence: of its first scalar; an empty one: of the key it
 * is the value of, else of its parent). */
int cadin_yaml_line(struct fy_node *n) {
  for (struct fy_node *x = n; x;) {
    if (fy_node_is_scalar(x)) {
      struct fy_token *t = fy_node_get_scalar_token(x);
      const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
      return m ? m->line + 1 : 0;
    }
    void *it = NULL;
    if (fy_node_is_mapping(x)) {
      struct fy_node_pair *p = fy_node_mapping_iterate(x, &it);
      x = p ? fy_node_pair_key(p) : NULL;
    } else {
      x = fy_node_sequence_iterate(x, &it);
    }
  }
  struct fy_node *parent = n ? fy_node_get_parent(n) : NULL;
  if (!parent) return 0;
  if (fy_node_is_mapping(parent)) {
    void *it = NULL;
    struct fy_node_pair *p;
    while ((p = fy_node_mapping_iterate(parent, &it)))
      if (fy_node_pair_value(p) == n) return cadin_yaml_line(fy_node_pair_key(p));
  }
  return cadin_yaml_line(parent);
}

hexi_status cadin_yaml_bad(cadin_yaml *c, struct fy_node *n, const char *fmt, const char *a, const char *b) {
  char msg[600];
  snprintf(msg, sizeof msg, fmt, a, b);
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: %s", c->path, cadin_yaml_line(n), msg);
}

hexi_status cadin_yaml_number(cadin_yaml *c, struct fy_node *n, const char *key, double *x) {
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  if (!s || !cadin_parse_double(s, x)) return cadin_yaml_bad(c, n, "'%s' needs a finite number, not '%s'", key, s ? s : "a list or map");
  return HEXI_OK;
}

hexi_status cadin_yaml_vec3(cadin_yaml *c, struct fy_node *n, const char *key, double scale, double x[3]) {
  if (!n || !fy_node_is_sequence(n) || fy_node_sequence_item_count(n) != 3)
    return cadin_yaml_bad(c, n, "'%s' needs three numbers [x, y, z]%s", key, "");
  for (int k = 0; k < 3; k++) {
    hexi_status st = cadin_yaml_number(c, fy_node_sequence_get_by_index(n, k), key, &x[k]);
    if (st) return st;
    x[k] *= scale;
  }
  return HEXI_OK;
}

hexi_status cadin_yaml_string(cadin_yaml *c, struct fy_node *n, const char *key, char *buf, size_t size) {
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  if (!s || !*s || strlen(s) >= size) {
    char most[32];
    snprintf(most, sizeof most, "%zu", size - 1);
    return cadin_yaml_bad(c, n, "'%s' needs a name or file name (at most %s characters)", key, most);
  }
  snprintf(buf, size, "%s", s);
  return HEXI_OK;
}

hexi_status cadin_yaml_boolean(cadin_yaml *c, struct fy_node *n, const char *key, int *b) {
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : "";
  if (!strcmp(s, "true") || !strcmp(s, "yes")) *b = 1;
  else if (!strcmp(s, "false") || !strcmp(s, "no")) *b = 0;
  else return cadin_yaml_bad(c, n, "'%s' needs true or false, not '%s'", key, s);
  return HEXI_OK;
}

/* Every key of map must be in allowed (NULL-terminated), and map a mapping. */
hexi_status cadin_yaml_keys(cadin_yaml *c, struct fy_node *map, const char *what, const char *const *allowed) {
  if (!map || !fy_node_is_mapping(map)) return cadin_yaml_bad(c, map, "%s must be a map of keys%s", what, "");
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    const char *k = fy_node_get_scalar0(fy_node_pair_key(p));
    int ok = 0;
    for (int i = 0; allowed[i] && !ok; i++) ok = k && !strcmp(k, allowed[i]);
    if (!ok) {
      char list[400] = "";
      for (int i = 0; allowed[i]; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", allowed[i]);
      char what_key[300];
      snprintf(what_key, sizeof what_key, "%.100s: unknown key '%.100s'", what, k ? k : "?");
      return cadin_yaml_bad(c, fy_node_pair_key(p), "%s; known keys: %s", what_key, list);
    }
  }
  return HEXI_OK;
}

struct fy_node *cadin_yaml_get(struct fy_node *map, const char *key) {
  return map && fy_node_is_mapping(map) ? fy_node_mapping_lookup_by_string(map, key, FY_NT) : NULL;
}

/* {xyz: [..], rpy: [..]} (both optional) into pose; lengths in length_unit, rpy in degrees. */
hexi_status cadin_yaml_pose(cadin_yaml *c, struct fy_node *n, const char *key, cadin_pose *out) {
  static const char *const k[] = {"xyz", "rpy", NULL};
  cadin_pose_identity(out);
  if (!n) return HEXI_OK;
  hexi_status st = cadin_yaml_keys(c, n, key, k);
  double rpy[3] = {0, 0, 0};
  if (!st && cadin_yaml_get(n, "xyz")) st = cadin_yaml_vec3(c, cadin_yaml_get(n, "xyz"), "xyz", c->length, out->p);
  if (!st && cadin_yaml_get(n, "rpy")) st = cadin_yaml_vec3(c, cadin_yaml_get(n, "rpy"), "rpy", DEG, rpy);
  if (!st) hexi_m3_from_rpy(rpy, out->R);
  return st;
}

/* Items of a sequence under key (absent: none). */
hexi_status cadin_yaml_items(cadin_yaml *c, struct fy_node *root, const char *key, struct fy_node **seq, int *n) {
  *seq = cadin_yaml_get(root, key);
  *n = 0;
  if (!*seq) return HEXI_OK;
  if (!fy_node_is_sequence(*seq)) return cadin_yaml_bad(c, *seq, "'%s' must be a list (items starting with '-')%s", key, "");
  *n = fy_node_sequence_item_count(*seq);
  return HEXI_OK;
}

/* Length of the well-formed UTF-8 sequence at s[0..n) (1 to 4), or 0 when it is not one
 * (stray continuation byte, overlong form, surrogate, beyond U+10FFFF, cut short). */
static size_t utf8_seq(const unsigned char *s, size_t n) {
  unsigned char c = s[0];
  if (c < 0x80) return 1;
  size_t len;
  unsigned lo = 0x80, hi = 0xBF; /* range of the second byte */
  if (c >= 0xC2 && c <= 0xDF) len = 2;
  else if (c >= 0xE0 && c <= 0xEF) {
    len = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    len = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else return 0;
  if (n < len || s[1] < lo || s[1] > hi) return 0;
  for (size_t i = 2; i < len; i++)
    if ((s[i] & 0xC0) != 0x80) return 0;
  return len;
}

/* HEXI_OK when the file is UTF-8 throughout (or cannot be read: libfyaml says so then), else
 * an error naming the line and column of the first byte that is not. YAML files are UTF-8,
 * and libfyaml 0.7.12 never returns on some that are not (a directive line, '%', ending the
 * file in an invalid byte: found by fuzz/fuzz_exo_yaml.c, docs/reliability.md). */
static hexi_status check_utf8(const char *path, hexi_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return HEXI_OK;
  unsigned char buf[65536 + 4];
  size_t have = 0, n;
  int line = 1, col = 1;
  hexi_status st = HEXI_OK;
  while (st == HEXI_OK && (n = fread(buf + have, 1, sizeof buf - 4 - have, fp)) + have > 0) {
    size_t len = have + n, i = 0;
    int eof = n == 0 || feof(fp);
    while (i < len) {
      size_t k = utf8_seq(buf + i, len - i);
      if (!k && !eof && len - i < 4) break; /* a sequence cut by the buffer: read on */
      if (!k) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%d: not valid YAML: byte 0x%02X at column %d is not UTF-8; save the file as UTF-8",
                       path, line, buf[i], col);
        break;
      }
      if (buf[i] == '\n') line++, col = 1;
      else col++;
      i += k;
    }
    have = len - i;
    memmove(buf, buf + i, have);
    if (eof) break;
  }
  fclose(fp);
  return st;
}

/* The documents of the file, counted from the parser's events: -1 when they stop at a syntax
 * error (the document load reports it), else the count (up to 2), with *line2 the 1-based
 * line where the second starts. */
static int count_documents(const char *path, struct fy_diag *diag, int *line2) {
  struct fy_parse_cfg cfg = {NULL, FYPCF_QUIET, NULL, diag};
  struct fy_parser *fyp = fy_parser_create(&cfg);
  if (!fyp) return -1;
  int ndoc = -1;
  if (!fy_parser_set_input_file(fyp, path)) {
    int n = 0;
    struct fy_event *e;
    while (!*line2 && (e = fy_parser_parse(fyp))) {
      enum fy_event_type t = e->type;
      if (t == FYET_DOCUMENT_START) n++;
      /* an implicit start (after '...') has no mark of its own: the line of its first node */
      const struct fy_mark *m = n == 2 ? fy_event_start_mark(e) : NULL;
      if (m) *line2 = m->line + 1;
      fy_parser_event_free(fyp, e);
      if (t == FYET_STREAM_END) break;
    }
    if (!fy_parser_get_stream_error(fyp)) ndoc = n;
  }
  fy_parser_destroy(fyp);
  return ndoc;
}

/* Parse the file; on a syntax error, the first message libfyaml collected. A file with no
 * document (empty, or comments only) and one with a second document are errors too. */
struct fy_document *cadin_yaml_parse(const char *path, hexi_error *err) {
  if (check_utf8(path, err)) return NULL;
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  struct fy_diag *diag = fy_diag_create(&dcfg);
  if (diag) fy_diag_set_collect_errors(diag, true);
  int line2 = 0, ndoc = count_documents(path, diag, &line2);
  if (ndoc == 0 || ndoc == 2) {
    if (ndoc == 0)
      hexi_fail(err, HEXI_EINPUT, "%s: empty: no YAML keys in the file (only blank lines or comments); write its "
                "keys (see the docs and data/examples)", path);
    else
      hexi_fail(err, HEXI_EINPUT, "%s:%d: a second YAML document starts here; the file holds one document: remove "
                "the '---' (or '...') line and merge or delete what follows", path, line2);
    if (diag) fy_diag_destroy(diag);
    return NULL;
  }
  if (diag) {
    fy_diag_destroy(diag);
    diag = fy_diag_create(&dcfg);
    if (diag) fy_diag_set_collect_errors(diag, true);
  }
  struct fy_parse_cfg cfg = {NULL, FYPCF_QUIET, NULL, diag};
  struct fy_document *doc = fy_document_build_from_file(&cfg, path);
  if (!doc) {
    void *it = NULL;
    struct fy_diag_error *e = diag ? fy_diag_errors_iterate(diag, &it) : NULL;
    if (e) hexi_fail(err, HEXI_EINPUT, "%s:%d: not valid YAML: %s", path, e->line + 1, e->msg);
    else hexi_fail(err, HEXI_EINPUT, "%s: not valid YAML", path);
  }
  if (diag) fy_diag_destroy(diag);
  return doc;
}

hexi_status cadin_yaml_length_unit(cadin_yaml *c, struct fy_node *root, const char *key) {
  struct fy_node *n = cadin_yaml_get(root, key);
  if (!n) return HEXI_OK;
  char u[16];
  hexi_status st = cadin_yaml_string(c, n, key, u, sizeof u);
  if (st) return st;
  if (!(c->length = cadin_unit_scale(u))) return cadin_yaml_bad(c, n, "length_unit '%s' is not one of mm, cm, m, in%s", u, "");
  return HEXI_OK;
}

