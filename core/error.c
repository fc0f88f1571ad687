/* Error records and logging on stderr. */
#include "core/core.h"

#include <stdarg.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void hexi_error_clear(hexi_error *err) {
  if (!err) return;
  err->status = HEXI_OK;
  err->msg[0] = '\0';
}

hexi_status hexi_fail(hexi_error *err, hexi_status status, const char *fmt, ...) {
  if (err && err->status == HEXI_OK) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = status;
  }
  return status;
}

static int log_quiet = 0;
static int log_warnings = 0;

void hexi_log_set_quiet(int quiet) { log_quiet = quiet; }
int hexi_log_quiet(void) { return log_quiet; }
int hexi_warn_count(void) { return log_warnings; }

static hexi_log_sink log_sink = NULL;
static void *log_sink_ctx = NULL;

void hexi_log_set_sink(hexi_log_sink sink, void *ctx) {
  log_sink = sink;
  log_sink_ctx = ctx;
}

static void log_vprint(int warning, const char *fmt, va_list ap) {
  if (log_sink) {
    char msg[4 * HEXI_ERR_MSG];
    vsnprintf(msg, sizeof msg, fmt, ap);
    log_sink(warning, msg, log_sink_ctx);
    return;
  }
  fputs(warning ? "hexi: warning: " : "hexi: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
}

void hexi_note(const char *fmt, ...) {
  if (log_quiet) return;
  va_list ap;
  va_start(ap, fmt);
  log_vprint(0, fmt, ap);
  va_end(ap);
}

void hexi_warn(const char *fmt, ...) {
  va_list ap;
  log_warnings++;
  va_start(ap, fmt);
  log_vprint(1, fmt, ap);
  va_end(ap);
}

double hexi_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Progress: on a terminal a bar redrawn at most 10 times a second; otherwise a
 * line at every 25 %. */
void hexi_progress_begin(hexi_progress *p, const char *label, double total) {
  p->label = label;
  p->total = total > 0 ? total : 1;
  p->t_start = p->t_last = hexi_now();
  p->tty = isatty(STDERR_FILENO);
  p->last_pct = -1;
}

void hexi_progress_update(hexi_progress *p, double done) {
  if (log_quiet) return;
  double now = hexi_now();
  int pct = (int)(100.0 * done / p->total);
  if (pct > 100) pct = 100;
  if (p->tty) {
    if (now - p->t_last < 0.1 && pct != 100) return;
    double elapsed = now - p->t_start;
    double eta = done > 0 ? elapsed * (p->total - done) / done : 0;
    int width = 30, fill = pct * width / 100;
    fprintf(stderr, "\r%s [", p->label);
    for (int i = 0; i < width; i++) fputc(i < fill ? '#' : '.', stderr);
    fprintf(stderr, "] %3d %%  ETA %.0f s ", pct, eta);
    p->t_last = now;
  } else {
    int step = pct / 25 * 25;
    if (step > p->last_pct) {
      fprintf(stderr, "hexi: %s: %d %%\n", p->label, step);
      p->last_pct = step;
    }
  }
}

void hexi_progress_end(hexi_progress *p) {
  if (log_quiet) return;
  if (p->tty) {
    hexi_progress_update(p, p->total);
    fprintf(stderr, " %.1f s\n", hexi_now() - p->t_start);
  } else if (p->last_pct < 100) {
    fprintf(stderr, "hexi: %s: 100 %% (%.1f s)\n", p->label, hexi_now() - p->t_start);
  }
}
