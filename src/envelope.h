/* The envelope of a run for bifurcation diagrams: channels sampled after every step, and per window
   of simulated time their half peak-to-peak amplitude (the limit-cycle amplitude), RMS about the
   window mean and mean, with the mean running speed of the window. The arrays are the caller's,
   sized before the run (fe_envelopeWindows); sampling allocates nothing. Also the collapse of a limit
   cycle on such a diagram: the speed where the amplitude falls through a threshold. */
#ifndef FERRO_ENVELOPE_H
#define FERRO_ENVELOPE_H

#include "model.h"
#include "output.h"

typedef struct feEnvelope {
  int n;                  // channels
  const feChannel *ch;    // their resolved channels (n)
  double window;          // window length [s]
  int maxwin;             // rows the arrays hold
  int nwin;               // windows completed
  double *speed;          // mean running speed of each window [m/s] (maxwin)
  double *time;           // end time of each window [s] (maxwin)
  double *amp;            // half peak-to-peak per window and channel (maxwin x n, row-major)
  double *rms;            // RMS about the window mean (maxwin x n)
  double *mean;           // mean (maxwin x n)
  double *lo, *hi, *sum, *sum2;   // the open window's accumulators (n each)
  double t0, vsum;        // start of the open window [s], sum of its speeds
  long long count;        // samples in it
} feEnvelope;

// windows of a run of `duration` seconds (the last partial one dropped)
int fe_envelopeWindows(double duration, double window);
// opens the first window at the state's time (arrays set by the caller)
void fe_envelopeStart(feEnvelope *e, const feData *d);
// one sample after a step; closes the window when its time is up
void fe_envelopeSample(feEnvelope *e, const feModel *m, const feData *d);

// the speed where the amplitudes amp (n rows, speeds decreasing or increasing along the rows) fall
// from at least `threshold` to below it for good: linear interpolation between the last row at or
// above it and the next; NAN when the amplitude never falls below it after having been above
double fe_envelopeCollapse(const double *speed, const double *amp, int n, int stride, double threshold);

#endif
