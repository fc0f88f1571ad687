/* Mesh reading in a child process: assimp parses the file in a fork with a time and a
 * memory limit and hands the mesh back over a pipe, so that a crash, an abort or a
 * runaway inside the library becomes bad input (exit 2) naming the file, and hexi
 * never runs on after a library has corrupted its heap (docs/meshes.md, "Malformed
 * files and limits"). The result is the one the in-process reader gives, bit for bit:
 * the child runs cadin_mesh_load_in_process and sends the mesh, the report, the error
 * and the notes and warnings it would have printed, which the parent prints in order. */
#include "cad_in/cad_in.h"
#include "cad_in/mesh_private.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* Defaults of HEXI_MESH_TIMEOUT_S and HEXI_MESH_MEMORY_MB: 20 s is thousands of times
 * what a bundled mesh takes (about 1 ms); 4 GiB is far more than an interface needs. */
#define CHILD_TIMEOUT_S 20.0
#define CHILD_MEMORY_MB 4096.0

#define CHILD_MAGIC 0x68657869u /* "hexi" */

/* What the child sends first; then log_bytes of messages (a byte 'n' or 'w', the text,
 * a NUL, each), the vertices (nvert x 3 doubles), the triangles (ntri x 3 ints), the
 * part of each triangle (ntri ints) and name_bytes of part names (NUL-terminated).
 * Parent and child are one program image, so the structs travel as they are. */
typedef struct child_head {
  uint32_t magic;
  int32_t status;      /* hexi_status of the load */
  char msg[HEXI_ERR_MSG];
  cadin_mesh_report rep;
  uint64_t log_bytes;
  int32_t nvert, ntri, npart; /* 0 when the load failed */
  uint64_t name_bytes;
  char source[4096];
  char unit[16];
  double unit_scale;
} child_head;

/* ---------------------------------------------------------------- limits */

/* A number from the environment variable name (unit for messages), else def; HEXI_EINPUT
 * naming the file to be read when set but not a number above min (at least min when
 * or_equal). */
static hexi_status env_number(const char *path, const char *name, const char *unit, double def, double min,
                              int or_equal, double *out, hexi_error *err) {
  const char *s = getenv(name);
  *out = def;
  if (!s || !s[0]) return HEXI_OK;
  char *end;
  double v = strtod(s, &end);
  if (*end || !isfinite(v) || v < min || (!or_equal && v == min))
    return hexi_fail(err, HEXI_EINPUT,
                     "%s: the environment variable %s='%s' is not a number %s %g (%s); unset it for the default %g",
                     path, name, s, or_equal ? "of at least" : "above", min, unit, def);
  *out = v;
  return HEXI_OK;
}

/* Virtual memory the process has mapped now, bytes (0 when unknown). */
static double vm_size_now(void) {
  FILE *fp = fopen("/proc/self/statm", "r");
  if (!fp) return 0;
  unsigned long pages = 0;
  int n = fscanf(fp, "%lu", &pages);
  fclose(fp);
  return n == 1 ? (double)pages * (double)sysconf(_SC_PAGESIZE) : 0;
}

/* ---------------------------------------------------------------- the child */

typedef struct child_log {
  char *buf;
  size_t len, cap;
} child_log;

static void child_sink(int warning, const char *msg, void *ctx) {
  child_log *lg = ctx;
  size_t n = strlen(msg) + 2;
  if (lg->len + n > lg->cap) {
    size_t cap = lg->cap ? 2 * lg->cap : 4096;
    while (cap < lg->len + n) cap *= 2;
    char *p = realloc(lg->buf, cap);
    if (!p) return;
    lg->buf = p;
    lg->cap = cap;
  }
  lg->buf[lg->len] = warning ? 'w' : 'n';
  memcpy(lg->buf + lg->len + 1, msg, n - 1);
  lg->len += n;
}

static void write_all(int fd, const void *data, size_t len) {
  const char *p = data;
  while (len) {
    ssize_t n = write(fd, p, len > (1u << 20) ? (1u << 20) : len);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3); /* the parent is gone or stopped listening */
    p += n;
    len -= (size_t)n;
  }
}

/* Testing hook (docs/meshes.md): HEXI_MESH_TEST_CHILD=segv|abort|hang|oom makes the
 * child crash, abort, run past the time limit or exhaust its memory limit (address
 * space only: nothing is written), deterministically. Returns 1 when memory ran out. */
static int test_hook(double limit_bytes) {
  const char *t = getenv("HEXI_MESH_TEST_CHILD");
  if (!t || !t[0]) return 0;
  if (!strcmp(t, "segv")) raise(SIGSEGV);
  if (!strcmp(t, "abort")) abort();
  if (!strcmp(t, "hang"))
    for (;;) pause();
  if (!strcmp(t, "oom") && limit_bytes > 0)
    for (;;)
      if (!malloc((size_t)64 << 20)) return 1;
  return 0;
}

_Noreturn static void child_main(int fd, const char *path, const cadin_mesh_options *opt, double limit_bytes) {
  /* Signals end the child as the default does, not through handlers the parent (or a
   * test framework) installed: a crash must reach the parent as a crash. */
  static const int sigs[] = {SIGINT, SIGTERM, SIGPIPE, SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGALRM};
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) signal(sigs[i], SIG_DFL);
  if (limit_bytes > 0) {
    double have = vm_size_now();
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = (rlim_t)fmin(have + limit_bytes, (double)RLIM_INFINITY / 2);
    setrlimit(RLIMIT_AS, &rl);
  }
  child_log lg = {0};
  hexi_log_set_sink(child_sink, &lg);
  static child_head h; /* static: 5 KB off the stack */
  memset(&h, 0, sizeof h);
  h.magic = CHILD_MAGIC;
  hexi_error e;
  hexi_error_clear(&e);
  hexi_mesh *m = NULL;
  if (test_hook(limit_bytes))
    h.status = hexi_fail(&e, HEXI_ECOMPUTE, "%s: out of memory", path);
  else
    h.status = cadin_mesh_load_in_process(path, opt, &m, &h.rep, &e);
  hexi_log_set_sink(NULL, NULL);
  snprintf(h.msg, sizeof h.msg, "%s", e.msg);
  h.log_bytes = lg.len;
  if (m) {
    h.nvert = m->nvert;
    h.ntri = m->ntri;
    h.npart = m->npart;
    for (int i = 0; i < m->npart; i++) h.name_bytes += strlen(m->part_name[i]) + 1;
    snprintf(h.source, sizeof h.source, "%s", m->source);
    snprintf(h.unit, sizeof h.unit, "%s", m->unit);
    h.unit_scale = m->unit_scale;
  }
  write_all(fd, &h, sizeof h);
  if (lg.len) write_all(fd, lg.buf, lg.len);
  if (m) {
    write_all(fd, m->vert, sizeof(double) * 3 * (size_t)m->nvert);
    write_all(fd, m->tri, sizeof(int) * 3 * (size_t)m->ntri);
    write_all(fd, m->tri_part, sizeof(int) * (size_t)m->ntri);
    for (int i = 0; i < m->npart; i++) write_all(fd, m->part_name[i], strlen(m->part_name[i]) + 1);
  }
  close(fd);
  _exit(0); /* no atexit handlers, no stdio buffers of the parent flushed twice */
}

/* ---------------------------------------------------------------- the parent */

/* The mesh the child sent (buf, len) into *out, its messages printed. */
static hexi_status take_result(const char *path, const char *buf, size_t len, double memory_mb, hexi_mesh **out,
                               cadin_mesh_report *rep, hexi_error *err) {
  child_head h;
  if (len < sizeof h) return -1;
  memcpy(&h, buf, sizeof h);
  if (h.magic != CHILD_MAGIC || h.nvert < 0 || h.ntri < 0 || h.npart < 0 || (h.ntri > 0) != (h.npart > 0)) return -1;
  size_t need = sizeof h;
  if (h.log_bytes > len - need) return -1;
  need += h.log_bytes;
  size_t mesh_bytes = sizeof(double) * 3 * (size_t)h.nvert + sizeof(int) * 4 * (size_t)h.ntri;
  if (mesh_bytes > len - need || h.name_bytes != len - need - mesh_bytes) return -1;
  const char *log = buf + sizeof h, *data = log + h.log_bytes;
  const char *names = data + mesh_bytes;
  size_t nnul = 0;
  for (size_t i = 0; i < h.name_bytes; i++) nnul += names[i] == '\0';
  if (nnul != (size_t)h.npart || (h.name_bytes && names[h.name_bytes - 1])) return -1;
  if (h.log_bytes && log[h.log_bytes - 1]) return -1;

  for (const char *p = log; p < log + h.log_bytes; p += strlen(p) + 1) {
    if (*p == 'w')
      hexi_warn("%s", p + 1);
    else
      hexi_note("%s", p + 1);
  }
  *rep = h.rep;
  h.msg[sizeof h.msg - 1] = '\0';
  if (h.status != HEXI_OK) {
    if (strstr(h.msg, "out of memory") || strstr(h.msg, "bad_alloc"))
      return hexi_fail(err, HEXI_EINPUT,
                       "%s: reading the mesh ran out of memory (%s%.0f MB%s, HEXI_MESH_MEMORY_MB); the file is "
                       "probably malformed (a huge count in its header) or very large: export the mesh again from CAD "
                       "(binary STL, for example), or raise HEXI_MESH_MEMORY_MB",
                       path, memory_mb > 0 ? "the limit is " : "no limit was set: ", memory_mb,
                       memory_mb > 0 ? "" : " means none");
    return hexi_fail(err, (hexi_status)h.status, "%s", h.msg);
  }
  if (h.ntri == 0) return -1;
  hexi_mesh *m = hexi_mesh_alloc(h.nvert, h.ntri, "mesh");
  char **pn = m ? calloc((size_t)h.npart, sizeof *pn) : NULL;
  if (!pn) {
    hexi_mesh_free(m);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for %d triangles", path, h.ntri);
  }
  memcpy(m->vert, data, sizeof(double) * 3 * (size_t)h.nvert);
  data += sizeof(double) * 3 * (size_t)h.nvert;
  memcpy(m->tri, data, sizeof(int) * 3 * (size_t)h.ntri);
  data += sizeof(int) * 3 * (size_t)h.ntri;
  memcpy(m->tri_part, data, sizeof(int) * (size_t)h.ntri);
  for (int i = 0; i < m->npart; i++) free(m->part_name[i]);
  free(m->part_name);
  m->part_name = pn;
  m->npart = h.npart;
  const char *s = names;
  for (int i = 0; i < h.npart; i++, s += strlen(s) + 1)
    if (!(pn[i] = strdup(s))) {
      hexi_mesh_free(m);
      return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    }
  h.source[sizeof h.source - 1] = h.unit[sizeof h.unit - 1] = '\0';
  snprintf(m->source, sizeof m->source, "%s", h.source);
  snprintf(m->unit, sizeof m->unit, "%s", h.unit);
  m->unit_scale = h.unit_scale;
  *out = m;
  return HEXI_OK;
}

static const char *const reexport = "export the mesh again from CAD (binary STL, for example)";

static hexi_status load_in_child(const char *path, const cadin_mesh_options *opt, hexi_mesh **out,
                                 cadin_mesh_report *rep, hexi_error *err) {
  double timeout_s, memory_mb;
  hexi_status st;
  if ((st = env_number(path, "HEXI_MESH_TIMEOUT_S", "seconds", CHILD_TIMEOUT_S, 0, 0, &timeout_s, err)) ||
      (st = env_number(path, "HEXI_MESH_MEMORY_MB", "MB, 0 for no limit", CHILD_MEMORY_MB, 0, 1, &memory_mb, err)))
    return st;
  double limit_bytes = memory_mb * 1048576.0;
#if defined(__SANITIZE_ADDRESS__)
  limit_bytes = 0; /* AddressSanitizer reserves terabytes of address space */
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  limit_bytes = 0;
#endif
#endif

  int fd[2];
  if (pipe(fd) != 0)
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: cannot open a pipe to the mesh reader (%s)", path, strerror(errno));
  /* close-on-exec, so that nothing hexi may start later holds the pipe open */
  fcntl(fd[0], F_SETFD, FD_CLOEXEC);
  fcntl(fd[1], F_SETFD, FD_CLOEXEC);
  double t0 = hexi_now();
  pid_t pid = fork();
  if (pid < 0) {
    int e = errno;
    close(fd[0]);
    close(fd[1]);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: cannot start the mesh reader process (%s); HEXI_MESH_IN_PROCESS=1 reads "
                                         "meshes in hexi's own process, for trusted files",
                     path, strerror(e));
  }
  if (pid == 0) {
    close(fd[0]);
    child_main(fd[1], path, opt, limit_bytes);
  }
  close(fd[1]);

  char *buf = NULL;
  size_t len = 0, cap = 0;
  int timed_out = 0, nomem = 0;
  for (;;) {
    double left = timeout_s - (hexi_now() - t0);
    if (left <= 0) {
      timed_out = 1;
      break;
    }
    struct pollfd pfd = {fd[0], POLLIN, 0};
    int r = poll(&pfd, 1, left > 1e6 ? 1000000000 : (int)(left * 1000) + 1);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue; /* the deadline is checked above */
    if (len == cap) {
      size_t nc = cap ? 2 * cap : 65536;
      char *p = realloc(buf, nc);
      if (!p) {
        nomem = 1;
        break;
      }
      buf = p;
      cap = nc;
    }
    ssize_t n = read(fd[0], buf + len, cap - len);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break; /* end of the data (or a read error: judged by what arrived) */
    len += (size_t)n;
  }
  close(fd[0]);
  if (timed_out || nomem) kill(pid, SIGKILL);
  int ws = 0;
  while (waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
  }

  if (nomem) st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for the mesh", path);
  else if (timed_out)
    st = hexi_fail(err, HEXI_EINPUT,
                   "%s: reading the mesh ran past %g s (HEXI_MESH_TIMEOUT_S) and was stopped; the file is probably "
                   "malformed (a huge count in its header) or very large: %s, or raise HEXI_MESH_TIMEOUT_S",
                   path, timeout_s, reexport);
  else if (WIFSIGNALED(ws)) {
    int sig = WTERMSIG(ws);
    if (sig == SIGKILL)
      st = hexi_fail(err, HEXI_EINPUT,
                     "%s: the mesh reader was killed (signal %d), perhaps by the system for want of memory; the file is "
                     "probably malformed or very large: %s",
                     path, sig, reexport);
    else {
      char oom[160] = "";
      if (sig == SIGABRT && limit_bytes > 0)
        snprintf(oom, sizeof oom, " (an abort can also mean that the reader ran out of memory: the limit is %.0f MB, "
                                  "HEXI_MESH_MEMORY_MB)", memory_mb);
      st = hexi_fail(err, HEXI_EINPUT,
                     "%s: the mesh library (assimp) crashed with signal %d (%s) reading the file; the file is probably "
                     "malformed: %s%s",
                     path, sig, strsignal(sig), reexport, oom);
    }
  } else if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0 ||
             (st = take_result(path, buf, len, memory_mb, out, rep, err)) == (hexi_status)-1)
    st = hexi_fail(err, HEXI_EINPUT, "%s: the mesh reader ended without handing back the mesh (exit status %d); %s",
                   path, WIFEXITED(ws) ? WEXITSTATUS(ws) : -1, reexport);
  free(buf);
  return st;
}

/* ---------------------------------------------------------------- entry points */

hexi_status cadin_mesh_load_report(const char *path, const cadin_mesh_options *opt, hexi_mesh **out,
                                   cadin_mesh_report *report, hexi_error *err) {
  *out = NULL;
  cadin_mesh_report rep_local;
  cadin_mesh_report *rep = report ? report : &rep_local;
  memset(rep, 0, sizeof *rep);
  const char *inproc = getenv("HEXI_MESH_IN_PROCESS");
  if (inproc && !strcmp(inproc, "1")) return cadin_mesh_load_in_process(path, opt, out, rep, err);
  /* a missing, empty or unknown file needs no process */
  hexi_status st = cadin_check_mesh_file(path, err);
  if (st) return st;
  return load_in_child(path, opt, out, rep, err);
}

hexi_status cadin_mesh_load(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh, hexi_error *err) {
  return cadin_mesh_load_report(path, opt, mesh, NULL, err);
}
