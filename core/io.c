/* Atomic output files, paths, and round-trip number formatting. */
#include "core/core.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void hexi_tmp_path_for(const char *path, char *tmp, size_t tmp_size) {
  const char *slash = strrchr(path, '/');
  if (slash)
    snprintf(tmp, tmp_size, "%.*s/.%s.tmp-%ld", (int)(slash - path), path, slash + 1, (long)getpid());
  else
    snprintf(tmp, tmp_size, ".%s.tmp-%ld", path, (long)getpid());
}

hexi_status hexi_output_path_check(const char *path, hexi_error *err) {
  size_t len = strlen(path);
  struct stat sb;
  if (len == 0) return hexi_fail(err, HEXI_EINPUT, "the output file name is empty; give a file name");
  if (path[len - 1] == '/' || (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)))
    return hexi_fail(err, HEXI_EINPUT, "%s: is a directory, not an output file; give a file name (e.g. %s%sframes.csv)",
                     path, path, path[len - 1] == '/' ? "" : "/");
  return HEXI_OK;
}

hexi_status hexi_outfile_open(hexi_outfile *out, const char *path, hexi_error *err) {
  memset(out, 0, sizeof *out);
  if (hexi_output_path_check(path, err)) return err->status;
  if (strlen(path) + 32 >= sizeof out->path)
    return hexi_fail(err, HEXI_EINPUT, "%s: output path too long", path);
  snprintf(out->path, sizeof out->path, "%s", path);
  hexi_tmp_path_for(path, out->tmp_path, sizeof out->tmp_path);
  out->fp = fopen(out->tmp_path, "wb");
  if (!out->fp)
    return hexi_fail(err, HEXI_EINPUT, "%s: cannot create output file (%s); check that the directory exists and is writable",
                     path, strerror(errno));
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

hexi_status hexi_outfile_commit(hexi_outfile *out, hexi_error *err) {
  if (!out->fp) return hexi_fail(err, HEXI_ECOMPUTE, "%s: output file is not open", out->path);
  int bad = ferror(out->fp);
  if (fclose(out->fp) != 0) bad = 1;
  out->fp = NULL;
  if (bad) {
    remove(out->tmp_path);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: writing failed (disk full?); nothing was written", out->path);
  }
  return hexi_rename(out->tmp_path, out->path, err);
}

void hexi_outfile_abort(hexi_outfile *out) {
  if (out->fp) fclose(out->fp);
  out->fp = NULL;
  if (out->tmp_path[0]) remove(out->tmp_path);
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
