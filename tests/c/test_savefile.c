/* Tests of savefile.c: a save the disk refuses (a file size limit, as a full disk or a quota) raises
   an error naming the file, leaves the earlier file byte for byte and no temporary file; a device
   or a folder is never replaced; the file's permissions are those of a file written in place; the
   same without the fsync (FE_SAVE_NOSYNC). */
#include <dirent.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "error.h"
#include "savefile.h"
#include "t.h"

static char err[FE_ERRLEN];
static char dir[64], path[96];

static size_t file_size(const char *p) {
  struct stat st;
  return stat(p, &st) == 0 ? (size_t)st.st_size : (size_t)-1;
}

static int leftovers(void) {
  DIR *d = opendir(dir);
  int n = 0;
  for (struct dirent *e; d && (e = readdir(d));) n += strstr(e->d_name, ".tmp-") != NULL;
  if (d) closedir(d);
  return n;
}

/* a child saves data to path under a 4 KiB file size limit, so the write fails part way: 1 when it
   reports that, naming the file */
static int save_cut_short(const char *data, size_t len, int flags) {
  pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    struct rlimit r = { 4096, 4096 };
    setrlimit(RLIMIT_FSIZE, &r);
    int st = fe_saveFileFlags(path, data, len, flags, err, sizeof(err));
    _exit(st == FE_ERROR && strstr(err, path) && strstr(err, "not saved") ? 0 : 1);
  }
  int status = 1;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

static void test_whole_or_nothing(void) {
  static char big[100000];
  memset(big, 'x', sizeof(big));
  CHECK(fe_saveFile(path, "old model\n", 10, err, sizeof(err)) == FE_OK);
  CHECK(file_size(path) == 10);
  CHECK(save_cut_short(big, sizeof(big), 0));
  CHECK(file_size(path) == 10);
  CHECK(leftovers() == 0);
  CHECK(fe_saveFile(path, big, sizeof(big), err, sizeof(err)) == FE_OK && file_size(path) == sizeof(big));
}

/* without the fsync (FE_SAVE_NOSYNC, a campaign's case results): still the whole file or none */
static void test_nosync_whole_or_nothing(void) {
  static char big[100000];
  memset(big, 'y', sizeof(big));
  CHECK(fe_saveFileFlags(path, "old result\n", 11, FE_SAVE_NOSYNC, err, sizeof(err)) == FE_OK && file_size(path) == 11);
  CHECK(save_cut_short(big, sizeof(big), FE_SAVE_NOSYNC));
  CHECK(file_size(path) == 11);
  CHECK(leftovers() == 0);
  CHECK(fe_saveFileFlags(path, big, sizeof(big), FE_SAVE_NOSYNC, err, sizeof(err)) == FE_OK && file_size(path) == sizeof(big));
  CHECK(fe_saveFileFlags(dir, "x", 1, FE_SAVE_NOSYNC, err, sizeof(err)) == FE_ERROR && strstr(err, "directory"));
}

static void test_targets_refused(void) {
  CHECK(fe_saveFile(dir, "x", 1, err, sizeof(err)) == FE_ERROR && strstr(err, "directory"));
  CHECK(fe_saveFile("/dev/full", "x", 1, err, sizeof(err)) == FE_ERROR && strstr(err, "/dev/full") &&
        strstr(err, "not a regular file"));
  CHECK(fe_saveFile("/nonexistent-folder/m.model", "x", 1, err, sizeof(err)) == FE_ERROR &&
        strstr(err, "/nonexistent-folder/m.model"));
  struct stat st;
  CHECK(stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode));
}

/* a new file gets the permissions open(2) would give it (0666 less the umask), as fopen's files do,
   not mkstemp's 0600; a file replaced keeps its own */
static void test_permissions(void) {
  mode_t mask = umask(022);
  unlink(path);
  CHECK(fe_saveFile(path, "m\n", 2, err, sizeof(err)) == FE_OK);
  struct stat st;
  CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644);
  CHECK(chmod(path, 0640) == 0);
  CHECK(fe_saveFile(path, "n\n", 2, err, sizeof(err)) == FE_OK);
  CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640);
  umask(mask);
}

int main(void) {
  snprintf(dir, sizeof(dir), "/tmp/ferro_savefile_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  snprintf(path, sizeof(path), "%s/m.model", dir);
  T_RUN(test_whole_or_nothing);
  T_RUN(test_nosync_whole_or_nothing);
  T_RUN(test_targets_refused);
  T_RUN(test_permissions);
  unlink(path);
  rmdir(dir);
  return t_done();
}
