/* Atomic output files (symbolic links followed, modes kept, temporaries removed on
 * signals and at the next run, batches renamed together), paths, and round-trip
 * number formatting. */
#define _DEFAULT_SOURCE /* realpath, PATH_MAX, SA_RESETHAND */
#include "core/core.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

void hexi_tmp_path_for(const char *path, char *tmp, size_t tmp_size) {
  const char *slash = strrchr(path, '/');
  if (slash)
    snprintf(tmp, tmp_size, "%.*s/.%s.tmp-%ld", (int)(slash - path), path, slash + 1, (long)getpid());
  else
    snprintf(tmp, tmp_size, ".%s.tmp-%ld", path, (long)getpid());
}

/* ---------------------------------------------------------------- the temporaries of this process */

/* The open (and, in a batch, finished) temporaries, for the signal handler and
 * hexi_outfile_batch_end. A slot's strings are set before `used` and freed after
 * it is cleared, so the handler only reads complete names. */
enum { TMP_SLOTS = 1024 };
typedef struct tmp_slot {
  volatile sig_atomic_t used;
  int queued;  /* finished; renamed by the outermost hexi_outfile_batch_end */
  char *tmp;   /* temporary */
  char *target; /* renamed onto */
  char *shown; /* the output as given, for messages */
} tmp_slot;
static tmp_slot slots[TMP_SLOTS];
static int batch_depth, batch_failed;

static int slot_take(const char *tmp, const char *target, const char *shown) {
  for (int k = 0; k < TMP_SLOTS; k++) {
    if (slots[k].used) continue;
    slots[k].tmp = strdup(tmp);
    slots[k].target = strdup(target);
    slots[k].shown = strdup(shown);
    slots[k].queued = 0;
    if (!slots[k].tmp || !slots[k].target || !slots[k].shown) {
      free(slots[k].tmp), free(slots[k].target), free(slots[k].shown);
      slots[k].tmp = slots[k].target = slots[k].shown = NULL;
      return -1;
    }
    slots[k].used = 1;
    return k;
  }
  return -1;
}

static void slot_release(int k) {
  if (k < 0 || k >= TMP_SLOTS || !slots[k].used) return;
  slots[k].used = 0;
  free(slots[k].tmp), free(slots[k].target), free(slots[k].shown);
  slots[k].tmp = slots[k].target = slots[k].shown = NULL;
  slots[k].queued = 0;
}

static void on_signal(int sig) {
  int saved = errno;
  for (int k = 0; k < TMP_SLOTS; k++)
    if (slots[k].used && slots[k].tmp) unlink(slots[k].tmp);
  errno = saved;
  raise(sig); /* the handler was reset (SA_RESETHAND): delivered with the default action on return */
}

void hexi_outfile_cleanup_on_signals(void) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
    struct sigaction old;
    /* a signal ignored by the parent (nohup, background jobs) stays ignored */
    if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sigs[i], &sa, NULL);
  }
}

/* dir of path (with its trailing '/', "" when none) and its base name. */
static const char *split_path(const char *path, char *dir, size_t dir_size) {
  const char *slash = strrchr(path, '/');
  snprintf(dir, dir_size, "%.*s", slash ? (int)(slash - path + 1) : 0, path);
  return slash ? slash + 1 : path;
}

static void remove_tree1(const char *path) {
  DIR *d = opendir(path);
  if (d) {
    char sub[8192 + 256];
    for (struct dirent *e = readdir(d); e; e = readdir(d)) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
      unlink(sub);
    }
    closedir(d);
  }
  rmdir(path);
}

int hexi_outfile_remove_stale(const char *path) {
  char dir[4096], prefix[4200], name[8192];
  const char *base = split_path(path, dir, sizeof dir);
  if (!*base) return 0;
  snprintf(prefix, sizeof prefix, ".%s.tmp-", base);
  size_t np = strlen(prefix);
  DIR *d = opendir(*dir ? dir : ".");
  if (!d) return 0;
  int removed = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    if (strncmp(e->d_name, prefix, np)) continue;
    char *end;
    errno = 0;
    long pid = strtol(e->d_name + np, &end, 10);
    if (end == e->d_name + np || *end || errno || pid <= 0 || pid == (long)getpid()) continue;
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* alive (or not ours to ask about) */
    struct stat sb;
    snprintf(name, sizeof name, "%s%s", dir, e->d_name);
    if (lstat(name, &sb) != 0) continue;
    if (S_ISREG(sb.st_mode)) removed += unlink(name) == 0;
    else if (S_ISDIR(sb.st_mode)) remove_tree1(name), removed++;
  }
  closedir(d);
  return removed;
}

/* ---------------------------------------------------------------- output paths */

/* path with its symbolic links followed (up to 40), the last one's target even
 * when it does not exist yet. */
hexi_status hexi_output_target(const char *path, char *target, size_t size, hexi_error *err) {
  char cur[4096], link[4096], dir[4096];
  if (snprintf(cur, sizeof cur, "%s", path) >= (int)sizeof cur) return hexi_fail(err, HEXI_EINPUT, "%s: output path too long", path);
  for (int hop = 0; hop < 40; hop++) {
    struct stat sb;
    if (lstat(cur, &sb) != 0 || !S_ISLNK(sb.st_mode)) {
      if (snprintf(target, size, "%s", cur) >= (int)size) return hexi_fail(err, HEXI_EINPUT, "%s: output path too long", path);
      return HEXI_OK;
    }
    ssize_t n = readlink(cur, link, sizeof link - 1);
    if (n < 0) return hexi_fail(err, HEXI_EINPUT, "%s: cannot read the symbolic link (%s)", path, strerror(errno));
    link[n] = '\0';
    split_path(cur, dir, sizeof dir);
    if (link[0] == '/' || !*dir) snprintf(cur, sizeof cur, "%s", link);
    else if (snprintf(cur, sizeof cur, "%s%s", dir, link) >= (int)sizeof cur)
      return hexi_fail(err, HEXI_EINPUT, "%s: output path too long", path);
  }
  return hexi_fail(err, HEXI_EINPUT, "%s: too many levels of symbolic links", path);
}

static const char *file_kind(mode_t m) {
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

hexi_status hexi_output_path_check(const char *path, hexi_error *err) {
  size_t len = strlen(path);
  struct stat sb;
  if (len == 0) return hexi_fail(err, HEXI_EINPUT, "the output file name is empty; give a file name");
  int exists = stat(path, &sb) == 0;
  if (path[len - 1] == '/' || (exists && S_ISDIR(sb.st_mode)))
    return hexi_fail(err, HEXI_EINPUT, "%s: is a directory, not an output file; give the path of a file in it "
                     "(%s%sNAME with the extension the command's help gives)", path, path, path[len - 1] == '/' ? "" : "/");
  if (exists && !S_ISREG(sb.st_mode))
    return hexi_fail(err, HEXI_EINPUT, "%s: is %s, not a regular file; hexi writes outputs to a temporary file and "
                     "renames it into place, which would replace it: give a regular file's path",
                     path, file_kind(sb.st_mode));
  return HEXI_OK;
}

/* What a path names: an existing file by device and inode, a new one by the real
 * path of its directory and its name. */
typedef struct file_id {
  int exists;
  dev_t dev;
  ino_t ino;
  char name[8192];
} file_id;

static void file_id_of(const char *path, file_id *id) {
  struct stat sb;
  char target[4096], dir[4096], real[PATH_MAX];
  memset(id, 0, sizeof *id);
  if ((id->exists = stat(path, &sb) == 0)) {
    id->dev = sb.st_dev;
    id->ino = sb.st_ino;
  }
  hexi_error ignored;
  hexi_error_clear(&ignored);
  if (hexi_output_target(path, target, sizeof target, &ignored)) snprintf(target, sizeof target, "%s", path);
  const char *base = split_path(target, dir, sizeof dir);
  if (realpath(*dir ? dir : ".", real)) snprintf(id->name, sizeof id->name, "%s/%s", real, base);
  else snprintf(id->name, sizeof id->name, "%s", target);
}

static int same_file(const file_id *a, const file_id *b) {
  if (a->exists && b->exists) return a->dev == b->dev && a->ino == b->ino;
  return !a->exists && !b->exists && !strcmp(a->name, b->name);
}

hexi_status hexi_output_paths_check(const char *const *outputs, int n, const char *const *inputs, int m,
                                    hexi_error *err) {
  for (int i = 0; i < n; i++)
    if (outputs[i] && hexi_output_path_check(outputs[i], err)) return err->status;
  file_id *id = malloc(sizeof *id * (size_t)(n + 1));
  if (!id) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  hexi_status st = HEXI_OK;
  for (int i = 0; i < n && !st; i++) {
    if (!outputs[i]) continue;
    file_id_of(outputs[i], &id[i]);
    for (int j = 0; j < i && !st; j++)
      if (outputs[j] && same_file(&id[i], &id[j]))
        st = hexi_fail(err, HEXI_EINPUT, "the outputs %s and %s name the same file; give each output its own file",
                       outputs[j], outputs[i]);
    for (int j = 0; j < m && !st; j++) {
      if (!inputs[j]) continue;
      file_id_of(inputs[j], &id[n]);
      if (id[n].exists && same_file(&id[i], &id[n]))
        st = hexi_fail(err, HEXI_EINPUT, "the output %s is the input %s; writing it would replace the input: give "
                       "another output file", outputs[i], inputs[j]);
    }
  }
  free(id);
  return st;
}

/* ---------------------------------------------------------------- output files */

hexi_status hexi_outfile_open(hexi_outfile *out, const char *path, hexi_error *err) {
  memset(out, 0, sizeof *out);
  out->slot = -1;
  if (hexi_output_path_check(path, err)) return err->status;
  if (strlen(path) + 32 >= sizeof out->path)
    return hexi_fail(err, HEXI_EINPUT, "%s: output path too long", path);
  snprintf(out->path, sizeof out->path, "%s", path);
  if (hexi_output_target(path, out->target, sizeof out->target, err)) return err->status;
  if (strlen(out->target) + 32 >= sizeof out->target)
    return hexi_fail(err, HEXI_EINPUT, "%s: output path too long", path);
  hexi_tmp_path_for(out->target, out->tmp_path, sizeof out->tmp_path);
  hexi_outfile_remove_stale(out->target);
  out->slot = slot_take(out->tmp_path, out->target, out->path);
  if (out->slot < 0 && batch_depth > 0)
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: more than %d output files at once", path, TMP_SLOTS);
  out->fp = fopen(out->tmp_path, "wb");
  if (!out->fp) {
    int e = errno;
    slot_release(out->slot);
    out->slot = -1;
    return hexi_fail(err, HEXI_EINPUT, "%s: cannot create output file (%s); check that the directory exists and is writable",
                     path, strerror(e));
  }
  struct stat sb;
  if (stat(out->target, &sb) == 0) fchmod(fileno(out->fp), sb.st_mode & 07777); /* keep the old file's mode */
  return HEXI_OK;
}

hexi_status hexi_rename(const char *tmp, const char *path, hexi_error *err) {
  if (rename(tmp, path) != 0) {
    int e = errno;
    remove(tmp);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: cannot move the finished output into place (%s)", path, strerror(e));
  }
  return HEXI_OK;
}

static hexi_status rename_shown(const char *tmp, const char *target, const char *shown, hexi_error *err) {
  if (rename(tmp, target) != 0) {
    int e = errno;
    remove(tmp);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: cannot move the finished output into place (%s)", shown, strerror(e));
  }
  return HEXI_OK;
}

hexi_status hexi_outfile_commit(hexi_outfile *out, hexi_error *err) {
  if (!out->fp) return hexi_fail(err, HEXI_ECOMPUTE, "%s: output file is not open", out->path);
  int e = 0;
  if (fflush(out->fp) != 0 || ferror(out->fp)) e = errno ? errno : EIO;
  if (fclose(out->fp) != 0 && !e) e = errno ? errno : EIO;
  out->fp = NULL;
  if (e) {
    remove(out->tmp_path);
    slot_release(out->slot);
    out->slot = -1;
    if (batch_depth > 0) batch_failed = 1;
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: writing failed (%s); it was not replaced", out->path, strerror(e));
  }
  if (batch_depth > 0 && out->slot >= 0) {
    slots[out->slot].queued = 1;
    return HEXI_OK;
  }
  hexi_status st = rename_shown(out->tmp_path, out->target, out->path, err);
  slot_release(out->slot);
  out->slot = -1;
  return st;
}

void hexi_outfile_abort(hexi_outfile *out) {
  if (out->fp) fclose(out->fp);
  out->fp = NULL;
  if (out->tmp_path[0]) remove(out->tmp_path);
  slot_release(out->slot);
  out->slot = -1;
}

void hexi_outfile_batch_begin(void) {
  if (batch_depth++ == 0) batch_failed = 0;
}

hexi_status hexi_outfile_batch_end(hexi_status st, hexi_error *err) {
  if (batch_depth > 0) batch_depth--;
  if (st) batch_failed = 1;
  if (batch_depth > 0) return st;
  if (batch_failed && !st)
    st = err && err->status ? err->status : hexi_fail(err, HEXI_ECOMPUTE, "an output failed; none was written");
  int renamed = 0;
  for (int k = 0; k < TMP_SLOTS; k++) {
    if (!slots[k].used || !slots[k].queued) continue;
    if (st) {
      remove(slots[k].tmp);
    } else if ((st = rename_shown(slots[k].tmp, slots[k].target, slots[k].shown, err)) && renamed) {
      hexi_warn("%d of the output files had already been replaced when %s failed; the others are from an earlier run",
                renamed, slots[k].shown);
    } else {
      renamed += !st;
    }
    slot_release(k);
  }
  batch_failed = 0;
  return st;
}

hexi_status hexi_mkdir_p(const char *dir, hexi_error *err) {
  char buf[4096];
  if (strlen(dir) >= sizeof buf) return hexi_fail(err, HEXI_EINPUT, "%s: directory path too long", dir);
  snprintf(buf, sizeof buf, "%s", dir);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
      return hexi_fail(err, HEXI_EINPUT, "%s: cannot create directory (%s)", buf, strerror(errno));
    *p = '/';
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return hexi_fail(err, HEXI_EINPUT, "%s: cannot create directory (%s)", buf, strerror(errno));
  return HEXI_OK;
}

const char *hexi_path_ext(const char *path, char *buf, size_t buf_size) {
  const char *slash = strrchr(path, '/');
  const char *dot = strrchr(path, '.');
  buf[0] = '\0';
  if (!dot || (slash && dot < slash) || buf_size == 0) return buf;
  size_t i = 0;
  for (const char *c = dot + 1; *c && i + 1 < buf_size; c++) buf[i++] = (char)tolower((unsigned char)*c);
  buf[i] = '\0';
  return buf;
}

char *hexi_fmt_double(char *buf, double x) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, 32, "%.*g", prec, x);
    if (prec == 17 || strtod(buf, NULL) == x) break;
  }
  return buf;
}
