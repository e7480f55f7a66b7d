/* The time loop: steps a simulation to a time or a distance, samples the recorder, polls the
   interrupt flag, shows progress on a terminal and keeps run statistics. */
#ifndef FERRO_RUN_H
#define FERRO_RUN_H

#include "model.h"
#include "output.h"

typedef struct {
  long long steps;        // steps taken by this run
  double wall;            // wall-clock time [s]
  double simulated;       // simulated time [s]
  double realtime_ratio;  // simulated / wall
} feRunStats;

typedef struct {
  double time_end;        // stop when d->time reaches this (or +inf)
  double dist_end;        // stop when |d->dist| reaches this (or +inf)
  int progress;           // 1: print a progress line on stderr
  struct feEnvelope *env; // sampled after every step (envelope.h), NULL: none
} feRunOption;

double fe_wallclock(void);

// FE_OK at the end, FE_DIVERGED, FE_OFF_TRACK or FE_DERAILED (d->message; d->run.derail's criteria
// checked after every step, derail.h), or FE_INTERRUPTED; the recorder is flushed. With d->run.track_ends, a vehicle running forward stops when its leading body passes
// d->run.track_s1, one running backward when its trailing body passes d->run.track_s0.
int fe_run(const feModel *m, feData *d, feRecorder *rec, const feRunOption *o, feRunStats *st);

// pieces of the loop shared with the paced loop (pace.c): the leading and trailing bodies; FE_OFF_TRACK
// past an end of a bounded track (d->message); the run's end reached (within half a step)
void fe_runEnds(const feModel *m, int *lead, int *trail);
int fe_runOnTrack(const feModel *m, feData *d, int lead, int trail);
int fe_runDone(const feData *d, const feRunOption *o);
// one step of a run, plain or paced: fe_step, then the vehicle still on its track (and contact
// table), then the derailment criteria when they are set
int fe_runStep(const feModel *m, feData *d, int lead, int trail);

#endif
