/* fe_runPaced (see pace.h). Deadlines are whole nanoseconds from the start, so they never drift;
   a late frame starts at once (no frame is skipped: every simulated frame is computed and sent).
   The ring of frame starts is allocated before the loop; statistics are taken after it. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "error.h"
#include "interrupt.h"
#include "pace.h"
#include "step.h"

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* sleeps until the absolute time t (ns), unless interrupted by Ctrl-C */
static void sleep_until(int64_t t) {
  struct timespec ts = { (time_t)(t / 1000000000), (long)(t % 1000000000) };
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !fe_interrupt) {}
}

/* steps to the frame boundary at simulated time t_end (within half a step) or the run's end */
static int advance(const feModel *m, feData *d, feRecorder *rec, const feRunOption *o, double t_end,
                   int lead, int trail) {
  int status = FE_OK;
  while (d->time < t_end - 0.5 * d->run.dt && !fe_runDone(d, o)) {
    if ((status = fe_runStep(m, d, lead, trail)) != FE_OK) return status;
    if (rec && fe_recorderDue(rec, d)) {
      if ((status = fe_checkState(m, d)) != FE_OK) return status;
      fe_recorderSample(rec, m, d);
    }
    if (fe_interrupt) return FE_INTERRUPTED;
  }
  return status;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* min / median / 99th percentile / max of the n lateness values kept (sorted in place) */
static void jitter_stats(double *late, long long n, fePaceStats *ps) {
  if (n <= 0) return;
  qsort(late, (size_t)n, sizeof(double), cmp_double);
  ps->jitter_median = late[(n - 1) / 2];
  ps->jitter_p99 = late[(long long)ceil(0.99 * (double)n) - 1];
}

int fe_runPaced(const feModel *m, feData *d, feRecorder *rec, const feRunOption *o, const fePaceOption *p,
                feRunStats *st, fePaceStats *ps) {
  memset(ps, 0, sizeof(*ps));
  if (!(p->factor > 0) || !isfinite(p->factor))
    return fe_fail(FE_ERROR, d->message, sizeof(d->message), "realtime: the factor must be > 0, got %g", p->factor);
  if (!(p->rate > 0) || !isfinite(p->rate))
    return fe_fail(FE_ERROR, d->message, sizeof(d->message), "rate: frames a second must be > 0 [Hz], got %g", p->rate);
  double frame_sim = 1 / p->rate;
  int64_t frame_ns = (int64_t)llround(1e9 * frame_sim / p->factor);
  if (frame_ns < 1000)
    return fe_fail(FE_ERROR, d->message, sizeof(d->message), "rate: a frame of %g s of wall time is too short", frame_sim / p->factor);
  double *late = malloc(sizeof(double) * FE_PACE_RING);
  if (!late) return fe_fail(FE_ERROR, d->message, sizeof(d->message), "realtime: out of memory");
  double t0 = d->time;
  long long n0 = d->nstep;
  int lead, trail;
  fe_runEnds(m, &lead, &trail);
  int status = fe_runOnTrack(m, d, lead, trail);
  fe_interrupt = 0;
  fe_running = 1;
  if (d->nstep == 0) fe_forward(m, d);   // forces and contact outputs of the first frame and row
  if (rec && rec->file && rec->rows == 0) {
    rec->origin = rec->by_distance ? d->dist : d->time;
    fe_recorderSample(rec, m, d);
  }
  int64_t start = now_ns(), busy = 0;
  ps->jitter_min = HUGE_VAL;
  ps->jitter_max = 0;
  for (long long k = 0; status == FE_OK; k++) {
    int64_t deadline = start + k * frame_ns;
    if (now_ns() < deadline) sleep_until(deadline);
    if (fe_interrupt) { status = FE_INTERRUPTED; break; }
    int64_t t_start = now_ns();
    double lateness = 1e-9 * (double)(t_start - deadline);
    late[k % FE_PACE_RING] = lateness;
    ps->jitter_min = fmin(ps->jitter_min, lateness);
    ps->jitter_max = fmax(ps->jitter_max, lateness);
    ps->frames = k + 1;
    if (p->stream) fe_streamFrame(p->stream, m, d, k);
    if (fe_runDone(d, o)) break;
    if (p->commands) {
      fe_commandsPoll(p->commands, m, d, k);
      if (p->commands->stop) break;
    }
    status = advance(m, d, rec, o, t0 + (double)(k + 1) * frame_sim, lead, trail);
    int64_t t_end = now_ns(), work = t_end - t_start;
    busy += work;
    ps->load_max = fmax(ps->load_max, (double)work / (double)frame_ns);
    if (t_end > deadline + frame_ns) ps->misses++;
  }
  if (status == FE_OK) status = fe_checkState(m, d);
  fe_running = 0;
  fe_interrupt = 0;
  if (rec) fe_recorderFlush(rec);
  jitter_stats(late, ps->frames < FE_PACE_RING ? ps->frames : FE_PACE_RING, ps);
  if (ps->frames == 0) ps->jitter_min = 0;
  free(late);
  ps->frame_wall = 1e-9 * (double)frame_ns;
  long long worked = ps->frames > 1 ? ps->frames - 1 : 1;
  ps->load_mean = (double)busy / ((double)frame_ns * (double)worked);
  st->steps = d->nstep - n0;
  st->wall = 1e-9 * (double)(now_ns() - start);
  st->simulated = d->time - t0;
  st->realtime_ratio = st->wall > 0 ? st->simulated / st->wall : HUGE_VAL;
  return status;
}
