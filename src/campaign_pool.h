/* The process pool of campaigns: worker processes started with fork/exec (or fork alone) in a process
   group of their own (so a Ctrl-C at the terminal reaches the pool, which then stops them), their output sent to a
   log file, reaped with waitpid. Plain POSIX, no Lua; the binding is lua_campaign.c. */
#ifndef FERRO_CAMPAIGN_POOL_H
#define FERRO_CAMPAIGN_POOL_H

#include <stddef.h>
#include <sys/types.h>

// at most 1024 workers at a time
enum { FE_POOL_EXITED = 0, FE_POOL_NONE = 1, FE_POOL_INTERRUPTED = 2, FE_POOL_ERROR = 3 };

// starts argv[0] (a path) with argv, stdin from /dev/null, stdout and stderr to log (truncated);
// returns its pid, or -1 with a message naming the program or the log in err
pid_t fe_poolSpawn(char *const argv[], const char *log, char *err, size_t errlen);
// forks a worker that goes on running this program where it is (no exec: the library and what the
// pool has loaded are there already): in a process group of its own, stdin from /dev/null, stdout and
// stderr to log (truncated), SIGTERM and SIGHUP handled as at a start (interrupt.h). Returns its pid
// in the pool, 0 in the worker, or -1 with a message naming the log in err
pid_t fe_poolFork(const char *log, char *err, size_t errlen);
// waits for any worker: FE_POOL_EXITED with *pid, *code (exit status, -1 when killed) and *sig
// (the signal that ended it, 0 none); FE_POOL_NONE when none is left; FE_POOL_INTERRUPTED when a
// signal set fe_interrupt (Ctrl-C, SIGTERM) while waiting
int fe_poolWait(pid_t *pid, int *code, int *sig);
// sends sig to the worker's process group (the worker and whatever it started)
int fe_poolKill(pid_t pid, int sig);
// sends sig to every worker started and not yet reaped; returns how many
int fe_poolKillAll(int sig);
// the absolute path of the running program (/proc/self/exe) into buf; 0 on success
int fe_poolExe(char *buf, size_t len);
// processors this process may run on (its affinity mask, as nproc; at least 1)
int fe_poolCores(void);

#endif
