/* Commands during a paced run: text lines from a UDP port or stdin, read without blocking once a
   frame, applied at a frame boundary through the same setter as sim:set; every command accepted or
   rejected is logged with its frame. Plain C, no Lua. */
#ifndef FERRO_COMMAND_H
#define FERRO_COMMAND_H

#include "model.h"
#include "output.h"

#define FE_CMD_TEXT 120      // characters of a command kept in the log
#define FE_CMD_PENDING 64    // commands waiting for their frame
#define FE_CMD_LOG 256       // log entries kept (later ones still go to stderr)

typedef struct {
  long long frame;        // frame it was applied (or rejected) at
  int accepted;
  char text[FE_CMD_TEXT]; // the command as received
  char why[FE_CMD_TEXT];  // what it did, or why it was rejected
} feCommandEntry;

typedef struct {
  long long frame;        // apply at this frame (-1: the next one)
  int speed;              // 1: a running speed [m/s]; 0: a channel
  feChannel ch;
  double value;
  char text[FE_CMD_TEXT];
} feCommandPending;

typedef struct {
  int fd;                 // UDP socket or stdin (0); -1: none
  int udp;
  char line[1024];        // a partial stdin line
  int nline;
  feCommandPending pending[FE_CMD_PENDING];
  int npending;
  feCommandEntry log[FE_CMD_LOG];
  int nlog;
  long long total;        // commands logged (may exceed FE_CMD_LOG)
  int stop;               // a "stop" command was applied
  int quiet;              // 1: no log lines on stderr
} feCommands;

// source "stdin" or "udp:PORT" (binds 127.0.0.1) or "udp:HOST:PORT"
int fe_commandsOpen(feCommands *c, const char *source, char *err, size_t errlen);
void fe_commandsClose(feCommands *c);
// reads what arrived (never blocks), parses it and applies the commands due at `frame`
void fe_commandsPoll(feCommands *c, const feModel *m, feData *d, long long frame);
// parses and queues one line "[@FRAME] name=value [name=value ...]" or "stop"; logs rejections
void fe_commandsLine(feCommands *c, const feModel *m, const feData *d, const char *line, long long frame);

// the setter behind sim:set and commands: a position, velocity or axle-torque channel; FE_ERROR for any
// other kind
int fe_channelSet(feData *d, feChannel ch, double value);

#endif
