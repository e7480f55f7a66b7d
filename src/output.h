/* Output channels and the recorder: named channels resolved once to (kind, index), sampled at a
   rate in time or every Δs along the track, written as CSV through a large buffer. */
#ifndef FERRO_OUTPUT_H
#define FERRO_OUTPUT_H

#include <stdio.h>

#include "error.h"
#include "model.h"

typedef enum {
  FE_CH_TIME, FE_CH_DIST, FE_CH_QPOS, FE_CH_QVEL, FE_CH_QACC, FE_CH_CONNF, FE_CH_CONND,
  FE_CH_WHEEL, FE_CH_FELT, FE_CH_TORQUE, FE_CH_SPEED, FE_CH_ACCEL
} feChannelKind;

typedef struct {
  int kind;               // feChannelKind
  int index;              // into the array of that kind
} feChannel;

typedef struct {
  FILE *file;             // the open file (NULL: closed), written through its descriptor
  char *path;             // its name, for messages
  char *buffer;           // rows not yet written (FE_RECBUF bytes)
  size_t used;            // bytes in buffer
  feChannel *channel;
  int nchannel;
  int by_distance;        // 1: every `interval` metres; 0: every `interval` seconds
  double interval;
  double origin;          // time or distance of the first sample
  long long next;         // index of the next sample
  long long rows;         // samples taken (in the file or in the buffer)
  long long rows_written; // complete rows in the file
  long long bytes_written;// size of the file up to the end of its last complete row [bytes]
  int header_done;        // the header is in the file
  int failed;             // a write failed: message says where; later rows are dropped
  char message[FE_ERRLEN];
} feRecorder;

#define FE_RECBUF (1 << 20)   // recorder buffer [bytes]
#define FE_REC_CHANNELS_MAX 1000000   // channels of a recorder (twelve for each of 80 000 bodies)
#define FE_REC_INTERVAL_MIN 1e-6      // shortest sampling interval [s or m]
#define FE_REC_INTERVAL_MAX 1e9       // longest sampling interval [s or m]

// parse "time", "s", "<body>.<dof>", "<body>.d<dof>", "<body>.dd<dof>", "<conn>.<Fx|Fy|Fz|Mx|My|Mz>",
// "<conn>.<dx|...>" (conn displacement), "<body>.<ax|ay|az>" (acceleration felt in the track frame:
// relative acceleration + frame acceleration - gravity), "<wheelset>.<L|R>.<N|Q|Y|YQ|...>" (contact.h, with a
// wheel-rail contact in d->run), "<wheelset>.torque" (the drive or brake torque on its axle, an input
// that sim:set and commands set), "speed" (the running speed) and "accel" (its rate dV/dt); unit
// receives the SI unit. FE_ERROR if unknown.
int fe_channelParse(const feModel *m, const feData *d, const char *name, feChannel *ch, const char **unit);
double fe_channelValue(const feModel *m, const feData *d, feChannel ch);

// the sampling interval that falls on the step grid: the nearest whole number of steps (at least
// one) of `step` (dt for a rate in time, |V| dt for a spacing along the track at constant speed),
// written to *nsteps; step <= 0 (speed not constant): the interval as asked, *nsteps = 0
double fe_recorderGrid(double interval, double step, long long *nsteps);

// opens the file and writes the header to it (an error if it cannot); names[i] labels channel i
int fe_recorderOpen(feRecorder *r, const char *path, const feChannel *ch, const char *const *names,
                    const char *const *units, int n, int by_distance, double interval,
                    char *err, size_t errlen);
// Writes: FE_OK, or FE_ERROR once a write failed (r->message names the file and the rows in it; the
// file is cut after its last complete row; later rows are dropped and fail too)
int fe_recorderDue(const feRecorder *r, const feData *d);                  // a sample is due
int fe_recorderSample(feRecorder *r, const feModel *m, const feData *d);   // due samples only
int fe_recorderWrite(feRecorder *r, const feModel *m, const feData *d);    // one row now
int fe_recorderFlush(feRecorder *r);                                       // buffer to the file
// flushes and closes: FE_ERROR (message in err) when a write or the close failed
int fe_recorderFinish(feRecorder *r, char *err, size_t errlen);
void fe_recorderClose(feRecorder *r);   // fe_recorderFinish, errors dropped (cleanup paths)
// v as "%.10g" formats it (the recorder's cells), byte for byte; buf >= 32 bytes; returns the length
int fe_formatG10(double v, char *buf);

#endif
