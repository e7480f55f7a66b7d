/* Tests of campaign_pool.c: a worker's exit status and the signal that killed it, its output in
   its log, a program that cannot start named in the error, every worker stopped by one call, an
   interrupt flag waking the wait, and a worker forked without exec. */
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "campaign_pool.h"
#include "interrupt.h"
#include "t.h"

static char dir[64], log_path[96];
static char err[512];

static pid_t spawn_sh(const char *script) {
  char *argv[] = { "/bin/sh", "-c", (char *)script, NULL };
  return fe_poolSpawn(argv, log_path, err, sizeof(err));
}

static void read_log(char *buf, size_t len) {
  buf[0] = '\0';
  FILE *f = fopen(log_path, "r");
  if (!f) return;
  size_t n = fread(buf, 1, len - 1, f);
  buf[n] = '\0';
  fclose(f);
}

static void test_exit_status_and_log(void) {
  pid_t p = spawn_sh("echo to-the-log; echo err-too >&2; exit 3");
  CHECK(p > 0);
  pid_t got = 0;
  int code = -2, sig = -2;
  CHECK(fe_poolWait(&got, &code, &sig) == FE_POOL_EXITED);
  CHECK(got == p);
  CHECK(code == 3);
  CHECK(sig == 0);
  char buf[256];
  read_log(buf, sizeof(buf));
  CHECK(strcmp(buf, "to-the-log\nerr-too\n") == 0);
  CHECK(fe_poolWait(&got, &code, &sig) == FE_POOL_NONE);
}

static void test_killed_worker(void) {
  pid_t p = spawn_sh("kill -KILL $$");
  pid_t got = 0;
  int code = 0, sig = 0;
  CHECK(p > 0 && fe_poolWait(&got, &code, &sig) == FE_POOL_EXITED);
  CHECK(got == p && code == -1 && sig == SIGKILL);
}

static void test_kill_all(void) {
  pid_t a = spawn_sh("sleep 30"), b = spawn_sh("sleep 30");
  CHECK(a > 0 && b > 0);
  CHECK(fe_poolKillAll(SIGTERM) == 2);
  int ended = 0;
  pid_t got;
  int code, sig;
  while (fe_poolWait(&got, &code, &sig) == FE_POOL_EXITED) ended += sig == SIGTERM;
  CHECK(ended == 2);
  CHECK(fe_poolKillAll(SIGTERM) == 0);
}

static void test_cannot_start(void) {
  char *argv[] = { "/no/such/program", NULL };
  CHECK(fe_poolSpawn(argv, log_path, err, sizeof(err)) == -1);
  CHECK(strstr(err, "/no/such/program") != NULL);
  char *argv2[] = { "/bin/true", NULL };
  CHECK(fe_poolSpawn(argv2, "/no/such/folder/x.log", err, sizeof(err)) == -1);
  CHECK(strstr(err, "/no/such/folder/x.log") != NULL);
}

static void test_interrupt_wakes_the_wait(void) {
  pid_t p = spawn_sh("sleep 30");
  fe_interrupt = 1;
  pid_t got;
  int code, sig;
  CHECK(fe_poolWait(&got, &code, &sig) == FE_POOL_INTERRUPTED);
  fe_interrupt = 0;
  fe_poolKill(p, SIGKILL);
  CHECK(fe_poolWait(&got, &code, &sig) == FE_POOL_EXITED && got == p && sig == SIGKILL);
}

/* a forked worker: in a group of its own, its output in its log, stdin from /dev/null, the interrupt
   flags cleared and SIGTERM handled as at a start; its exit status reaches the pool */
static void test_forked_worker(void) {
  fe_interrupt = 1;   // left set in the pool: a worker starts without it
  pid_t p = fe_poolFork(log_path, err, sizeof(err));
  if (p == 0) {
    char c;
    struct sigaction act;
    sigaction(SIGTERM, NULL, &act);
    printf("group %d, flag %d, stdin %s, term %s\n", getpgrp() == getpid(), (int)fe_interrupt,
           read(0, &c, 1) == 0 ? "empty" : "not empty", act.sa_handler == SIG_DFL ? "default" : "handled");
    fflush(stdout);
    _exit(7);
  }
  fe_interrupt = 0;
  CHECK(p > 0);
  pid_t got = 0;
  int code = -2, sig = -2;
  CHECK(fe_poolWait(&got, &code, &sig) == FE_POOL_EXITED);
  CHECK(got == p && code == 7 && sig == 0);
  char buf[256];
  read_log(buf, sizeof(buf));
  CHECK(strcmp(buf, "group 1, flag 0, stdin empty, term handled\n") == 0);
  CHECK(fe_poolFork("/no/such/folder/x.log", err, sizeof(err)) == -1);
  CHECK(strstr(err, "/no/such/folder/x.log") != NULL);
}

static void test_exe_and_cores(void) {
  char buf[4096];
  CHECK(fe_poolExe(buf, sizeof(buf)) == 0);
  CHECK(strstr(buf, "test_campaign_pool") != NULL);
  CHECK(fe_poolCores() >= 1);
}

int main(void) {
  snprintf(dir, sizeof(dir), "/tmp/ferro_pool_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  snprintf(log_path, sizeof(log_path), "%s/w.log", dir);
  T_RUN(test_exit_status_and_log);
  T_RUN(test_killed_worker);
  T_RUN(test_kill_all);
  T_RUN(test_cannot_start);
  T_RUN(test_interrupt_wakes_the_wait);
  T_RUN(test_forked_worker);
  T_RUN(test_exe_and_cores);
  unlink(log_path);
  rmdir(dir);
  return t_done();
}
