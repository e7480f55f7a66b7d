/* Worker processes of a campaign (see campaign_pool.h): fork/exec or fork into their own process group,
   waitpid with the interrupt flags of interrupt.h so Ctrl-C or SIGTERM wakes the pool. */
#define _GNU_SOURCE   // sched_getaffinity, CPU_COUNT
#include <errno.h>
#include <sched.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "campaign_pool.h"
#include "interrupt.h"

/* the workers started and not yet reaped, so that an interrupted pool can stop every one of them
   (even one whose pid the caller never received) */
#define MAX_WORKERS 1024
static pid_t workers[MAX_WORKERS];
static int nworkers;

static void forget(pid_t pid) {
  for (int i = 0; i < nworkers; i++)
    if (workers[i] == pid) { workers[i] = workers[--nworkers]; return; }
}

/* in a child: stdin from /dev/null, stdout and stderr to log (async-signal-safe calls only);
   -1 when either cannot be opened */
static int redirect_io(const char *log) {
  int in = open("/dev/null", O_RDONLY);
  int out = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in > 0) { dup2(in, 0); close(in); }   // (0 already: stdin was closed and it took its place)
  if (out >= 0) {
    if (out != 1) dup2(out, 1);
    if (out != 2) dup2(out, 2);
    if (out > 2) close(out);
  }
  return in >= 0 && out >= 0 ? 0 : -1;
}

/* in the child, between fork and exec: only async-signal-safe calls */
static void start_child(char *const argv[], const char *log) {
  setpgid(0, 0);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  signal(SIGHUP, SIG_DFL);
  redirect_io(log);
  execv(argv[0], argv);
  const char *msg = "ferro campaign: cannot start the worker program\n";
  if (write(2, msg, strlen(msg)) < 0) _exit(127);
  _exit(127);
}

/* the checks before a fork: the log can be written, a worker slot is free */
static int can_start(const char *log, char *err, size_t errlen) {
  int probe = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (probe < 0) {
    snprintf(err, errlen, "cannot open the log file '%s': %s", log, strerror(errno));
    return 0;
  }
  close(probe);
  if (nworkers == MAX_WORKERS) {
    snprintf(err, errlen, "cannot start a worker: %d are running already", MAX_WORKERS);
    return 0;
  }
  return 1;
}

/* a fork of the pool, the worker in its own process group and counted in the pool; the pid, 0 in
   the child, -1 with a message in err */
static pid_t fork_worker(char *err, size_t errlen) {
  fflush(NULL);   // nothing buffered in the pool is written twice
  pid_t pid = fork();
  if (pid < 0) {
    snprintf(err, errlen, "cannot start a worker: fork: %s", strerror(errno));
    return -1;
  }
  if (pid > 0) {
    setpgid(pid, pid);   // also here, so a kill right after the fork reaches the group
    workers[nworkers++] = pid;
  }
  return pid;
}

pid_t fe_poolSpawn(char *const argv[], const char *log, char *err, size_t errlen) {
  if (!can_start(log, err, errlen)) return -1;
  if (access(argv[0], X_OK) != 0) {
    snprintf(err, errlen, "cannot run '%s': %s", argv[0], strerror(errno));
    return -1;
  }
  pid_t pid = fork_worker(err, errlen);
  if (pid == 0) start_child(argv, log);
  return pid;
}

/* in a forked worker: its own group, its input and output, the signal state of a fresh start */
static int become_worker(const char *log) {
  setpgid(0, 0);
  nworkers = 0;   // the pool's workers are not this one's
  fe_interrupt = fe_running = fe_terminate = 0;
  signal(SIGINT, SIG_DFL);
  fe_interruptInstall();
  return redirect_io(log);
}

pid_t fe_poolFork(const char *log, char *err, size_t errlen) {
  if (!can_start(log, err, errlen)) return -1;
  pid_t pid = fork_worker(err, errlen);
  if (pid == 0 && become_worker(log) != 0) {
    const char *msg = "ferro campaign: cannot set up the worker's input and log\n";
    if (write(2, msg, strlen(msg)) < 0) _exit(127);
    _exit(127);
  }
  return pid;
}

int fe_poolWait(pid_t *pid, int *code, int *sig) {
  int status;
  if (fe_interrupt) return FE_POOL_INTERRUPTED;
  fe_running = 1;   // the signal handlers only set the flags while the pool waits
  pid_t p = waitpid(-1, &status, 0);
  int e = errno;
  fe_running = 0;
  if (p < 0) {
    if (e == ECHILD) return FE_POOL_NONE;
    if (e == EINTR && fe_interrupt) return FE_POOL_INTERRUPTED;
    if (e == EINTR) return fe_poolWait(pid, code, sig);
    return FE_POOL_ERROR;
  }
  forget(p);
  *pid = p;
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  *sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return FE_POOL_EXITED;
}

int fe_poolKill(pid_t pid, int sig) {
  if (pid <= 0) return -1;
  return kill(-pid, sig);
}

int fe_poolKillAll(int sig) {
  for (int i = 0; i < nworkers; i++) kill(-workers[i], sig);
  return nworkers;
}

int fe_poolExe(char *buf, size_t len) {
  ssize_t n = readlink("/proc/self/exe", buf, len - 1);
  if (n <= 0 || (size_t)n >= len - 1) return -1;
  buf[n] = '\0';
  return 0;
}

/* the processors of this process's affinity mask, as nproc counts them (inside a Slurm allocation
   or a taskset: those given), else those online */
int fe_poolCores(void) {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? (int)n : 1;
}
