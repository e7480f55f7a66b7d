/* fe_run (see run.h). The loop calls only the engine; every 1024 steps it reads the wall clock to
   draw the progress line (at most four times a second) and write the recorded rows out (at least
   once a second, so a killed run keeps nearly all it computed). */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "contact.h"
#include "error.h"
#include "derail.h"
#include "envelope.h"
#include "interrupt.h"
#include "run.h"
#include "step.h"

double fe_wallclock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double run_fraction(const feData *d, const feRunOption *o, double t0, double s0) {
  double f = 0;
  if (isfinite(o->time_end) && o->time_end > t0) f = (d->time - t0) / (o->time_end - t0);
  if (isfinite(o->dist_end) && o->dist_end > fabs(s0))
    f = fmax(f, (fabs(d->dist) - fabs(s0)) / (o->dist_end - fabs(s0)));
  return fmin(fmax(f, 0), 1);
}

static void show_progress(const feData *d, double frac, double sim, double wall) {
  double ratio = wall > 0 ? sim / wall : 0;
  double left = frac > 0 ? wall * (1 - frac) / frac : 0;
  fprintf(stderr, "\r%5.1f%%  t = %.3f s  s = %.1f m  %.0fx real time  %.0f s left   ",
          100 * frac, d->time, d->run.s_start + d->dist, ratio, left);
  fflush(stderr);
}

/* the leading and trailing bodies: largest and smallest x in the vehicle */
void fe_runEnds(const feModel *m, int *lead, int *trail) {
  *lead = *trail = 1;
  for (int i = 2; i < m->nbody; i++) {
    if (m->body_pos[3 * i] > m->body_pos[3 * *lead]) *lead = i;
    if (m->body_pos[3 * i] < m->body_pos[3 * *trail]) *trail = i;
  }
}

/* FE_OFF_TRACK when the vehicle runs forward with its leading body past the end of the described
   track, or backward with its trailing body before its start; the message says where */
int fe_runOnTrack(const feModel *m, feData *d, int lead, int trail) {
  if (d->run.contact && d->run.contact->kind == FE_CONTACT_TABLE) {   // nor beyond a contact table
    int status = fe_contactTableRange(m, d);
    if (status != FE_OK) return status;
  }
  if (!d->run.track_ends || m->nbody < 2) return FE_OK;
  double s = d->run.s_start + d->dist, s_lead = s + m->body_pos[3 * lead], s_trail = s + m->body_pos[3 * trail];
  int past_end = d->speed > 0 && s_lead > d->run.track_s1, past_start = d->speed < 0 && s_trail < d->run.track_s0;
  if (!past_end && !past_start) return FE_OK;
  return fe_fail(FE_OFF_TRACK, d->message, sizeof(d->message),
                 "ran past the %s of the track (s = %.6g to %.6g m, %.6g m long) "
                 "at t = %.6g s: leading body %s at s = %.6g m, trailing body %s at s = %.6g m",
                 past_end ? "end" : "start", d->run.track_s0, d->run.track_s1, d->run.track_s1 - d->run.track_s0, d->time,
                 fe_bodyName(m, lead), s_lead, fe_bodyName(m, trail), s_trail);
}

/* end reached, within half a step (so 40 s at dt = 2.5e-4 s is exactly 160000 steps) */
int fe_runStep(const feModel *m, feData *d, int lead, int trail) {
  double dist0 = d->dist;
  int status = fe_step(m, d);
  if (status == FE_OK) status = fe_runOnTrack(m, d, lead, trail);   // no row off the track
  if (status == FE_OK && d->run.derail) status = fe_derailCheck(m, d, d->dist - dist0);
  return status;
}

int fe_runDone(const feData *d, const feRunOption *o) {
  double half = 0.5 * d->run.dt;
  return d->time >= o->time_end - half || fabs(d->dist) >= o->dist_end - half * fabs(d->speed);
}

/* a recorder's write error as the run's status, its message in d->message */
static int recorded(feData *d, const feRecorder *rec, int status) {
  if (status == FE_OK) return FE_OK;
  snprintf(d->message, sizeof(d->message), "%s", rec->message);
  return FE_WRITE_ERROR;
}

int fe_run(const feModel *m, feData *d, feRecorder *rec, const feRunOption *o, feRunStats *st) {
  double wall0 = fe_wallclock(), t0 = d->time, s0 = d->dist, last_draw = wall0, last_flush = wall0;
  long long n0 = d->nstep;
  int lead, trail, drawn = 0;
  fe_runEnds(m, &lead, &trail);
  int status = fe_runOnTrack(m, d, lead, trail);
  d->derail_kind = 0;                     // a derailment reported by the last run is over
  fe_interrupt = 0;
  fe_running = 1;
  if (rec && rec->file && rec->rows == 0) {
    if (d->nstep == 0) fe_forward(m, d);   // forces and contact outputs of the first row
    rec->origin = rec->by_distance ? d->dist : d->time;
    if (status == FE_OK) status = recorded(d, rec, fe_recorderSample(rec, m, d));
  }
  while (status == FE_OK && !fe_runDone(d, o)) {
    if ((status = fe_runStep(m, d, lead, trail)) != FE_OK) break;
    if (o->env) fe_envelopeSample(o->env, m, d);
    if (rec && fe_recorderDue(rec, d)) {
      if ((status = fe_checkState(m, d)) != FE_OK) break;   // never write a diverged row
      if ((status = recorded(d, rec, fe_recorderSample(rec, m, d))) != FE_OK) break;
    }
    if (fe_interrupt) { status = FE_INTERRUPTED; break; }
    if ((d->nstep & 1023) == 0 && (rec || o->progress)) {
      double now = fe_wallclock();
      if (rec && now - last_flush >= 1.0) {
        if ((status = recorded(d, rec, fe_recorderFlush(rec))) != FE_OK) break;
        last_flush = now;
      }
      if (o->progress && now - last_draw > 0.25) {
        show_progress(d, run_fraction(d, o, t0, s0), d->time - t0, now - wall0);
        last_draw = now;
        drawn = 1;
      }
    }
  }
  if (status == FE_OK) status = fe_checkState(m, d);
  if (rec && status != FE_WRITE_ERROR) {   // before fe_running drops: SIGTERM waits for it
    int flushed = recorded(d, rec, fe_recorderFlush(rec));
    if (flushed != FE_OK) status = flushed;
  }
  fe_running = 0;
  fe_interrupt = 0;
  if (fe_terminate) {
    fprintf(stderr, "\nferro: terminated by signal %d at t = %.10g s, s = %.10g m%s%s%s\n", (int)fe_terminate,
            d->time, d->run.s_start + d->dist, rec && rec->file ? "; recorded rows written to '" : "",
            rec && rec->file ? rec->path : "", rec && rec->file ? "'" : "");
    fe_interruptTerminate();
  }
  if (drawn) fprintf(stderr, "\r%*s\r", 78, "");
  st->steps = d->nstep - n0;
  st->wall = fe_wallclock() - wall0;
  st->simulated = d->time - t0;
  st->realtime_ratio = st->wall > 0 ? st->simulated / st->wall : HUGE_VAL;
  return status;
}
