/* fe_saveFile (see savefile.h): temporary file beside the target with the target's permissions, checked
   writes, fsync (unless FE_SAVE_NOSYNC), rename. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "savefile.h"

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

// the target may be replaced: absent, or a regular file
static int check_target(const char *path, char *err, size_t errlen) {
  struct stat st;
  if (stat(path, &st) != 0) return errno == ENOENT ? FE_OK : fail(err, errlen, "%s: %s", path, strerror(errno));
  if (S_ISDIR(st.st_mode)) return fail(err, errlen, "%s: is a directory", path);
  if (!S_ISREG(st.st_mode)) return fail(err, errlen, "%s: not a regular file (a device or a pipe)", path);
  return FE_OK;
}

// the permissions the saved file gets: those of the file it replaces, else what open(2) gives a new
// file (0666 less the umask; mkstemp's own are 0600)
static mode_t target_mode(const char *path) {
  struct stat st;
  if (stat(path, &st) == 0) return st.st_mode & 07777;
  mode_t mask = umask(0);
  umask(mask);
  return 0666 & ~mask;
}

// writes all of data to fd, then syncs it (unless sync is 0)
static int write_all(int fd, const char *data, size_t len, int sync) {
  while (len > 0) {
    ssize_t n = write(fd, data, len);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    data += n;
    len -= (size_t)n;
  }
  if (!sync) return 0;
  return fsync(fd) != 0 && errno != EINVAL ? errno : 0;
}

int fe_saveFile(const char *path, const char *data, size_t len, char *err, size_t errlen) {
  return fe_saveFileFlags(path, data, len, 0, err, errlen);
}

int fe_saveFileFlags(const char *path, const char *data, size_t len, int flags, char *err, size_t errlen) {
  if (check_target(path, err, errlen) != FE_OK) return FE_ERROR;
  size_t n = strlen(path);
  char *tmp = malloc(n + 16);
  if (!tmp) return fail(err, errlen, "%s: out of memory", path);
  memcpy(tmp, path, n);
  memcpy(tmp + n, ".tmp-XXXXXX", 12);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int e = errno;
    free(tmp);
    return fail(err, errlen, "%s: cannot create a file in its folder: %s", path, strerror(e));
  }
  int e = fchmod(fd, target_mode(path)) != 0 ? errno : 0;
  if (!e) e = write_all(fd, data, len, !(flags & FE_SAVE_NOSYNC));
  if (close(fd) != 0 && !e) e = errno;
  if (!e && rename(tmp, path) != 0) e = errno;
  if (e) {
    unlink(tmp);
    free(tmp);
    return fail(err, errlen, "%s: not saved (%s); an earlier file of this name is left as it was", path, strerror(e));
  }
  free(tmp);
  return FE_OK;
}
