/* export_util.h — private to reports/: small pieces the CAD writers share. */
#ifndef HEXI_REPORTS_EXPORT_UTIL_H
#define HEXI_REPORTS_EXPORT_UTIL_H

#include "reports/reports.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Millimetres per metre: STEP, IGES and PLY are written in mm. */
#define EXPORT_MM_PER_M 1000.0

/* Glyph length (m) and other defaults resolved from possibly-NULL options. */
typedef struct export_settings {
  double glyph;      /* m */
  int with_nodes;    /* 1: write the human-side nodes */
  const char *title; /* root name */
} export_settings;

static inline export_settings export_settings_of(const hexi_frameset *set, const report_export_options *opt) {
  export_settings s;
  s.glyph = (opt && opt->glyph > 0) ? opt->glyph : REPORT_GLYPH_DEFAULT;
  s.with_nodes = set->has_nodes && !(opt && opt->frames_only);
  s.title = (opt && opt->title && opt->title[0]) ? opt->title : "hexi_frames";
  return s;
}

/* Time of writing as broken-down UTC: SOURCE_DATE_EPOCH when set (reproducible
 * files), else now. */
static inline struct tm export_time(void) {
  time_t t = time(NULL);
  const char *sde = getenv("SOURCE_DATE_EPOCH");
  if (sde && *sde) t = (time_t)strtoll(sde, NULL, 10);
  struct tm tm;
  gmtime_r(&t, &tm);
  return tm;
}

/* A real number as STEP and IGES want it: digits with a decimal point and an
 * upper-case exponent, the shortest form that reads back to the same double
 * ("0.", "120.", "1.5E-05"). buf needs 64 bytes. Returns buf. */
static inline const char *export_real(char *buf, double x) {
  char tmp[32], mant[40], expo[16] = "";
  hexi_fmt_double(tmp, x == 0 ? 0.0 : x); /* no "-0." */
  char *e = strpbrk(tmp, "eE");
  if (e) {
    snprintf(expo, sizeof expo, "E%s", e + 1);
    *e = '\0';
  }
  snprintf(mant, sizeof mant, "%s%s", tmp, strchr(tmp, '.') ? "" : ".");
  snprintf(buf, 64, "%s%s", mant, expo);
  return buf;
}

/* Last component of a path. */
static inline const char *export_basename(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

#endif
