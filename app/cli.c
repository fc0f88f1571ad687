/* Option parsing and --help for every hexi command. */
#include "app/cli.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

static void print_help(const char *command, const char *synopsis, const char *description, const cli_opt *opts) {
  printf("usage: hexi %s %s\n\n%s\n\noptions:\n", command, synopsis, description);
  for (const cli_opt *o = opts; o && o->name; o++) {
    char lhs[96], shortform[16] = "";
    if (o->alias) snprintf(shortform, sizeof shortform, "-%s, ", o->alias);
    if (o->type == CLI_FLAG)
      snprintf(lhs, sizeof lhs, "%s--%s", shortform, o->name);
    else
      snprintf(lhs, sizeof lhs, "%s--%s %s", shortform, o->name, o->meta ? o->meta : "VALUE");
    printf("  %-28s %s", lhs, o->help);
    if (o->unit) printf(" [%s]", o->unit);
    if (o->defval) printf(" (default: %s)", o->defval);
    printf("\n");
  }
  printf("  %-28s %s\n", "--quiet", "no progress or notes on stderr (warnings and errors still shown)");
  printf("  %-28s %s\n", "--help", "show this help");
}

static int parse_double(const char *s, double *x) {
  char *end;
  errno = 0;
  *x = strtod(s, &end);
  return !(end == s || *end != '\0' || errno == ERANGE || !isfinite(*x));
}

/* The option an argument names: "--name", "--name=value" (*eq then points at
 * the '=') or "-alias"; NULL when it names none. */
static const cli_opt *find_opt(const cli_opt *opts, const char *a, const char **eq) {
  *eq = NULL;
  if (a[0] != '-' || a[1] == '\0') return NULL;
  if (a[1] != '-') {
    for (const cli_opt *o = opts; o && o->name; o++)
      if (o->alias && strcmp(o->alias, a + 1) == 0) return o;
    return NULL;
  }
  const char *name = a + 2;
  *eq = strchr(name, '=');
  size_t len = *eq ? (size_t)(*eq - name) : strlen(name);
  for (const cli_opt *o = opts; o && o->name; o++)
    if (strlen(o->name) == len && strncmp(o->name, name, len) == 0) return o;
  return NULL;
}

int cli_parse(const char *command, const char *synopsis, const char *description, const cli_opt *opts,
              int argc, char **argv, const char **pos, int min_pos, int max_pos, int *npos) {
  *npos = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      print_help(command, synopsis, description, opts);
      return -1;
    }
    if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
      hexi_log_set_quiet(1);
      continue;
    }
    const char *eq = NULL;
    const cli_opt *o = find_opt(opts, a, &eq);
    if (!o && (strncmp(a, "--", 2) != 0 || a[2] == '\0')) {
      if (*npos >= max_pos) {
        fprintf(stderr, "hexi %s: unexpected argument '%s'; see 'hexi %s --help'\n", command, a, command);
        return 2;
      }
      pos[(*npos)++] = a;
      continue;
    }
    if (!o) {
      fprintf(stderr, "hexi %s: unknown option '%s'; see 'hexi %s --help'\n", command, a, command);
      return 2;
    }
    if (o->seen) *o->seen = 1;
    if (o->type == CLI_FLAG) {
      if (eq) {
        fprintf(stderr, "hexi %s: option --%s takes no value\n", command, o->name);
        return 2;
      }
      *(int *)o->dest = 1;
      continue;
    }
    const char *val = eq ? eq + 1 : (i + 1 < argc ? argv[++i] : NULL);
    if (!val) {
      fprintf(stderr, "hexi %s: option --%s needs a value (%s)\n", command, o->name, o->meta ? o->meta : "VALUE");
      return 2;
    }
    switch (o->type) {
    case CLI_STRING: *(const char **)o->dest = val; break;
    case CLI_DOUBLE:
      if (!parse_double(val, (double *)o->dest)) {
        fprintf(stderr, "hexi %s: --%s '%s' is not a finite number%s%s\n", command, o->name, val,
                o->unit ? " in " : "", o->unit ? o->unit : "");
        return 2;
      }
      break;
    case CLI_INT: {
      char *end;
      errno = 0;
      long v = strtol(val, &end, 10);
      if (end == val || *end || errno || v < -2147483647L || v > 2147483647L) {
        fprintf(stderr, "hexi %s: --%s '%s' is not an integer\n", command, o->name, val);
        return 2;
      }
      *(int *)o->dest = (int)v;
      break;
    }
    case CLI_DOUBLES: {
      double *dst = (double *)o->dest;
      char buf[512];
      snprintf(buf, sizeof buf, "%s", val);
      int k = 0;
      char *save = NULL;
      for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (k >= o->count || !parse_double(tok, &dst[k])) { k = -1; break; }
        k++;
      }
      if (k != o->count) {
        fprintf(stderr, "hexi %s: --%s '%s' must be %d comma-separated numbers (%s)\n", command, o->name, val,
                o->count, o->meta ? o->meta : "");
        return 2;
      }
      break;
    }
    case CLI_FLAG: break;
    }
  }
  if (*npos < min_pos) {
    fprintf(stderr, "hexi %s: missing argument; usage: hexi %s %s\n", command, command, synopsis);
    return 2;
  }
  return 0;
}

int cli_report(const char *command, const hexi_error *err) {
  fprintf(stderr, "hexi %s: error: %s\n", command, err->msg[0] ? err->msg : "failed");
  return err->status == HEXI_OK ? HEXI_ECOMPUTE : (int)err->status;
}

#ifndef HEXI_DATA_DIR
#define HEXI_DATA_DIR "data"
#endif
#define CLI_DEFAULT_MODEL "models/gait2392_thelen2003muscle.osim"

const char *cli_data_dir(void) {
  const char *data = getenv("HEXI_DATA");
  return data && *data ? data : HEXI_DATA_DIR;
}

const char *cli_default_model(char *buf, size_t size) {
  snprintf(buf, size, "%s/%s", cli_data_dir(), CLI_DEFAULT_MODEL);
  return buf;
}
