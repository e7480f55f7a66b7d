/* The interrupt flags shared by the host's signal handlers and the C time loop, which polls them
   and stops cleanly with its output flushed: Ctrl-C (SIGINT, the host's handler) returns to the
   caller; SIGTERM and SIGHUP end the process once the output is written. Plain C, no Lua. */
#ifndef FERRO_INTERRUPT_H
#define FERRO_INTERRUPT_H

#include <signal.h>

extern volatile sig_atomic_t fe_interrupt;  // set to 1 to ask the running time loop to stop
extern volatile sig_atomic_t fe_running;    // nonzero while a time loop (run, equilibrate) runs
extern volatile sig_atomic_t fe_terminate;  // the signal (SIGTERM, SIGHUP) that asked to end, 0 none

// handlers for SIGTERM and SIGHUP: during a time loop they ask it to stop (fe_interrupt) and to end
// the process afterwards (fe_terminate); outside one the process ends at once (nothing is buffered)
void fe_interruptInstall(void);
// after a time loop has stopped and written its output: when fe_terminate is set, the process ends
// by that signal (default action), as it would have without the handler
void fe_interruptTerminate(void);

#endif
