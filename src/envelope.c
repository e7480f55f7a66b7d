/* The envelope of a run (see envelope.h): running min, max, sums per channel, closed into a row when
   the window's time is up (within half a step, so windows fall on the step grid). */
#include <math.h>

#include "envelope.h"
#include "speed.h"

int fe_envelopeWindows(double duration, double window) {
  if (!(window > 0) || !(duration > 0)) return 0;
  return (int)floor(duration / window + 1e-9);
}

static void open_window(feEnvelope *e, double t) {
  for (int j = 0; j < e->n; j++) e->lo[j] = HUGE_VAL, e->hi[j] = -HUGE_VAL, e->sum[j] = e->sum2[j] = 0;
  e->t0 = t;
  e->vsum = 0;
  e->count = 0;
}

void fe_envelopeStart(feEnvelope *e, const feData *d) {
  e->nwin = 0;
  open_window(e, d->time);
}

static void close_window(feEnvelope *e, double t) {
  int w = e->nwin++;
  double c = (double)e->count;
  e->speed[w] = e->vsum / c;
  e->time[w] = t;
  for (int j = 0; j < e->n; j++) {
    double mean = e->sum[j] / c, var = e->sum2[j] / c - mean * mean;
    e->amp[w * e->n + j] = 0.5 * (e->hi[j] - e->lo[j]);
    e->mean[w * e->n + j] = mean;
    e->rms[w * e->n + j] = sqrt(fmax(var, 0));
  }
}

void fe_envelopeSample(feEnvelope *e, const feModel *m, const feData *d) {
  if (e->nwin >= e->maxwin) return;
  double accel;
  e->vsum += d->run.speed ? fe_speedAt(d->run.speed, d->time, d->dist, &accel) : d->speed;
  for (int j = 0; j < e->n; j++) {
    double v = fe_channelValue(m, d, e->ch[j]);
    e->lo[j] = fmin(e->lo[j], v);
    e->hi[j] = fmax(e->hi[j], v);
    e->sum[j] += v;
    e->sum2[j] += v * v;
  }
  e->count++;
  if (d->time >= e->t0 + e->window - 0.5 * d->run.dt) {
    close_window(e, d->time);
    open_window(e, d->time);
  }
}

double fe_envelopeCollapse(const double *speed, const double *amp, int n, int stride, double threshold) {
  int last = -1;               // the last row at or above the threshold
  for (int i = 0; i < n; i++)
    if (amp[i * stride] >= threshold) last = i;
  if (last < 0 || last == n - 1) return NAN;
  double a0 = amp[last * stride], a1 = amp[(last + 1) * stride];
  double f = (a0 - threshold) / (a0 - a1);
  return speed[last] + f * (speed[last + 1] - speed[last]);
}
