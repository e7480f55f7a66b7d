/* The paced time loop: frames of 1/rate s of simulated time, each started at an absolute deadline
   on the monotonic clock (simulated time / factor), sleeping in between; streams a datagram and
   polls commands once a frame; measures deadline misses, the jitter of frame starts and the load. */
#ifndef FERRO_PACE_H
#define FERRO_PACE_H

#include "command.h"
#include "run.h"
#include "stream.h"

#define FE_PACE_RING 65536     // frame starts kept for the median and the 99th percentile

typedef struct {
  double factor;          // wall-clock speed: 1 real time, 0.5 slow motion, 2 twice as fast
  double rate;            // frames a second of simulated time [Hz]
  feStream *stream;       // a datagram a frame, or NULL
  feCommands *commands;   // polled once a frame, or NULL
} fePaceOption;

typedef struct {
  long long frames;       // frames started (the first sends the initial state)
  long long misses;       // frames whose work ended after the next frame's deadline
  double jitter_min;      // lateness of frame starts against their deadlines [s]
  double jitter_median;   //   (median and 99th percentile over the last FE_PACE_RING frames)
  double jitter_p99;
  double jitter_max;
  double load_mean;       // computing time / frame time, over the run
  double load_max;        //   and the largest of one frame
  double frame_wall;      // wall time of a frame [s]
} fePaceStats;

// like fe_run (same statuses, same steps, so the same final state), paced; stops at a "stop"
// command as at the end. FE_ERROR (d->message) for a bad factor or rate or no memory
int fe_runPaced(const feModel *m, feData *d, feRecorder *rec, const feRunOption *o, const fePaceOption *p,
                feRunStats *st, fePaceStats *ps);

#endif
