/* Storage of the interrupt flags and the SIGTERM/SIGHUP handlers (see interrupt.h). */
#include <string.h>

#include "interrupt.h"

volatile sig_atomic_t fe_interrupt = 0;
volatile sig_atomic_t fe_running = 0;
volatile sig_atomic_t fe_terminate = 0;

static void on_terminate(int sig) {
  if (!fe_running || fe_terminate) {   // nothing to flush, or asked twice: the default action now
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  fe_terminate = sig;
  fe_interrupt = 1;
}

void fe_interruptInstall(void) {
  struct sigaction act;
  memset(&act, 0, sizeof(act));
  act.sa_handler = on_terminate;
  sigemptyset(&act.sa_mask);
  sigaction(SIGTERM, &act, NULL);
  sigaction(SIGHUP, &act, NULL);
}

void fe_interruptTerminate(void) {
  int sig = fe_terminate;
  if (!sig) return;
  signal(sig, SIG_DFL);
  raise(sig);
}
