/* `ferro listen PORT`: receives a ferro state stream (stream.h) and prints it as CSV on stdout or
   records it to a file, then reports frames received, lost and out of order. Plain C, no Lua. */
#ifndef FERRO_LISTEN_H
#define FERRO_LISTEN_H

// argv[0] is "listen"; returns the process exit status
int fe_listenMain(int argc, char **argv);

#endif
