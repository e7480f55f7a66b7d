/* Channel names and the CSV recorder (see output.h). Rows are formatted from the time loop into a
   1 MiB buffer written with write(2), so every failure is seen and the rows that reached the file
   are known; nothing is allocated after fe_recorderOpen. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "contact.h"
#include "error.h"
#include "output.h"
#include "speed.h"
#include "step.h"
#include "track_frame.h"

static const char *const dof_units[6] = { "m", "m", "m", "rad", "rad", "rad" };
static const char *const force_names[6] = { "Fx", "Fy", "Fz", "Mx", "My", "Mz" };
static const char *const force_units[6] = { "N", "N", "N", "N m", "N m", "N m" };
static const char *const disp_names[6] = { "dx", "dy", "dz", "dphi", "dchi", "dpsi" };
static const char *const vel_units[6] = { "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s" };
static const char *const acc_units[6] = { "m/s2", "m/s2", "m/s2", "rad/s2", "rad/s2", "rad/s2" };

static int find_dof(const char *s) {
  for (int j = 0; j < FE_NDOF; j++) if (!strcmp(s, fe_dof_names[j])) return j;
  return -1;
}

static int find_in(const char *const *list, const char *s) {
  for (int j = 0; j < 6; j++) if (!strcmp(s, list[j])) return j;
  return -1;
}

/* splits "prefix.last" at its last dot; returns 0 when there is none or it is too long */
static int split_last(const char *name, char *prefix, size_t cap, const char **last) {
  const char *dot = strrchr(name, '.');
  if (!dot || (size_t)(dot - name) >= cap) return 0;
  memcpy(prefix, name, (size_t)(dot - name));
  prefix[dot - name] = 0;
  *last = dot + 1;
  return 1;
}

/* the wheelset index of body b, or -1 when b is not a wheelset */
static int wheelset_of(const feModel *m, int b) {
  for (int w = 0; w < m->nwheelset; w++) if (m->wheelset_body[w] == b) return w;
  return -1;
}

static int parse_body_channel(const feModel *m, int body, const char *q, feChannel *ch,
                              const char **unit) {
  int j;
  if (body <= 0) return FE_ERROR;
  int adr = m->body_dofadr[body];
  if ((j = find_dof(q)) >= 0) { *ch = (feChannel){ FE_CH_QPOS, adr + j }; *unit = dof_units[j]; }
  else if (q[0] == 'd' && q[1] == 'd' && (j = find_dof(q + 2)) >= 0) {
    *ch = (feChannel){ FE_CH_QACC, adr + j }; *unit = acc_units[j];
  } else if (q[0] == 'd' && (j = find_dof(q + 1)) >= 0) {
    *ch = (feChannel){ FE_CH_QVEL, adr + j }; *unit = vel_units[j];
  } else if (q[0] == 'a' && q[1] >= 'x' && q[1] <= 'z' && !q[2]) {
    *ch = (feChannel){ FE_CH_FELT, 3 * body + (q[1] - 'x') }; *unit = "m/s2";
  } else if (!strcmp(q, "torque") && wheelset_of(m, body) >= 0) {
    *ch = (feChannel){ FE_CH_TORQUE, wheelset_of(m, body) }; *unit = "N m";
  } else return FE_ERROR;
  return FE_OK;
}

/* "<wheelset>.<L|R>" and an output name of contact.h */
static int parse_wheel_channel(const feModel *m, const feData *d, const char *prefix, const char *q,
                               feChannel *ch, const char **unit) {
  char body[128];
  const char *side;
  if (!d->run.contact || !split_last(prefix, body, sizeof(body), &side)) return FE_ERROR;
  if (strcmp(side, "L") && strcmp(side, "R")) return FE_ERROR;
  int w = wheelset_of(m, fe_name2body(m, body));
  if (w < 0) return FE_ERROR;
  for (int k = 0; k < FE_WOUT; k++) {
    if (strcmp(q, fe_wheel_out_names[k])) continue;
    *ch = (feChannel){ FE_CH_WHEEL, FE_NWOUT * (2 * w + (side[0] == 'R')) + k };
    *unit = fe_wheel_out_units[k];
    return FE_OK;
  }
  return FE_ERROR;
}

int fe_channelParse(const feModel *m, const feData *d, const char *name, feChannel *ch, const char **unit) {
  char prefix[128];
  const char *q;
  int j;
  if (!strcmp(name, "time") || !strcmp(name, "t")) { *ch = (feChannel){ FE_CH_TIME, 0 }; *unit = "s"; return FE_OK; }
  if (!strcmp(name, "s")) { *ch = (feChannel){ FE_CH_DIST, 0 }; *unit = "m"; return FE_OK; }
  if (!strcmp(name, "speed")) { *ch = (feChannel){ FE_CH_SPEED, 0 }; *unit = "m/s"; return FE_OK; }
  if (!strcmp(name, "accel")) { *ch = (feChannel){ FE_CH_ACCEL, 0 }; *unit = "m/s2"; return FE_OK; }
  if (!split_last(name, prefix, sizeof(prefix), &q)) return FE_ERROR;
  if (parse_body_channel(m, fe_name2body(m, prefix), q, ch, unit) == FE_OK) return FE_OK;
  if (parse_wheel_channel(m, d, prefix, q, ch, unit) == FE_OK) return FE_OK;
  int c = fe_name2conn(m, prefix);
  if (c < 0) return FE_ERROR;
  if ((j = find_in(force_names, q)) >= 0) {
    *ch = (feChannel){ FE_CH_CONNF, 6 * c + j }; *unit = force_units[j]; return FE_OK;
  }
  if ((j = find_in(disp_names, q)) >= 0) {
    *ch = (feChannel){ FE_CH_CONND, 6 * c + j }; *unit = dof_units[j]; return FE_OK;
  }
  return FE_ERROR;
}

/* acceleration felt by body i along track-frame axis k: relative + frame acceleration - gravity */
static double felt_acceleration(const feModel *m, const feData *d, int i, int k) {
  double rel = d->qacc[m->body_dofadr[i] + k], g = m->opt.gravity;
  if (!d->run.track) return rel + (k == 2 ? g : 0) + (k == 0 ? d->accel : 0);
  const double *f = d->body_frame + FE_NFRAME * i;
  double V2 = d->speed * d->speed, sp = sin(f[FE_F_PHI]), cp = cos(f[FE_F_PHI]);
  if (k == 0) return rel + d->accel + g * f[FE_F_GRADE];
  if (k == 1) return rel + V2 * f[FE_F_KAPPA] * cp + g * sp;
  return rel - V2 * f[FE_F_KAPPA] * sp + V2 * f[FE_F_KAPPAV] + g * cp;
}

/* the running speed at the state's time and distance (a profile's value there, not the last step's) */
static double running_speed(const feData *d, double *accel) {
  double a = d->accel, v = d->run.speed ? fe_speedAt(d->run.speed, d->time, d->dist, &a) : d->speed;
  if (accel) *accel = a;
  return v;
}

double fe_channelValue(const feModel *m, const feData *d, feChannel ch) {
  switch (ch.kind) {
    case FE_CH_TIME: return d->time;
    case FE_CH_DIST: return d->run.s_start + d->dist;   // position on the track
    case FE_CH_QPOS: return d->qpos[ch.index];
    case FE_CH_QVEL: return d->qvel[ch.index];
    case FE_CH_QACC: return d->qacc[ch.index];
    case FE_CH_CONNF: return d->conn_f[ch.index];
    case FE_CH_CONND: return d->conn_d[ch.index];
    case FE_CH_WHEEL: return d->wheel_out[ch.index];
    case FE_CH_FELT: return felt_acceleration(m, d, ch.index / 3, ch.index % 3);
    case FE_CH_TORQUE: return d->ws_torque[ch.index];
    case FE_CH_SPEED: return running_speed(d, NULL);
    case FE_CH_ACCEL: { double a; running_speed(d, &a); return a; }
    default: return NAN;
  }
}

double fe_recorderGrid(double interval, double step, long long *nsteps) {
  *nsteps = 0;
  if (!(step > 0) || !isfinite(step) || !(interval > 0) || !isfinite(interval)) return interval;
  double n = fmax(1, floor(interval / step + 0.5));
  if (!(n <= 1e15)) return interval;   // beyond any run: no grid (and no undefined conversion)
  *nsteps = (long long)n;
  return n * step;
}

/* a failed write: the message, the file cut after its last complete row, later rows dropped */
static int write_failed(feRecorder *r, int errnum) {
  if (!r->failed) {
    r->failed = 1;
    if (ftruncate(fileno(r->file), (off_t)r->bytes_written) != 0) { /* a device: nothing to cut */ }
    fe_fail(FE_ERROR, r->message, sizeof(r->message),
            "record: writing '%s' failed: %s (the file holds the header and %lld complete rows)",
            r->path, strerror(errnum), r->rows_written);
  }
  r->used = 0;
  return FE_ERROR;
}

/* the rows that reached the file: line ends in buffer[from, to); the first line is the header */
static void count_lines(feRecorder *r, size_t from, size_t to, size_t *line_start) {
  for (size_t i = from; i < to; i++) {
    if (r->buffer[i] != '\n') continue;
    r->bytes_written += (long long)(i + 1 - *line_start);
    *line_start = i + 1;
    if (r->header_done) r->rows_written++;
    r->header_done = 1;
  }
}

int fe_recorderFlush(feRecorder *r) {
  if (!r || !r->file) return FE_OK;
  if (r->failed) return FE_ERROR;
  int fd = fileno(r->file);
  size_t done = 0, line_start = 0;
  while (done < r->used) {
    ssize_t k = write(fd, r->buffer + done, r->used - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return write_failed(r, k < 0 ? errno : ENOSPC);   // 0 bytes written: no room
    count_lines(r, done, done + (size_t)k, &line_start);
    done += (size_t)k;
  }
  r->used = 0;
  return FE_OK;
}

/* appends n bytes; writes the buffer out first when they do not fit */
static int put(feRecorder *r, const char *s, size_t n) {
  if (r->failed) return FE_ERROR;
  if (r->used + n > FE_RECBUF && fe_recorderFlush(r) != FE_OK) return FE_ERROR;
  memcpy(r->buffer + r->used, s, n);
  r->used += n;
  return FE_OK;
}

int fe_recorderOpen(feRecorder *r, const char *path, const feChannel *ch, const char *const *names,
                    const char *const *units, int n, int by_distance, double interval,
                    char *err, size_t errlen) {
  memset(r, 0, sizeof(*r));
  if (!(interval > 0) || !isfinite(interval)) {
    return fe_fail(FE_ERROR, err, errlen, "record: the sampling interval must be > 0, got %g", interval);
  }
  if (interval < FE_REC_INTERVAL_MIN)   // the row counter floor(x / interval) must stay an integer
    return fe_fail(FE_ERROR, err, errlen, "record: the sampling interval must be at least %g (s or m), got %g",
                   FE_REC_INTERVAL_MIN, interval);
  if (interval > FE_REC_INTERVAL_MAX)
    return fe_fail(FE_ERROR, err, errlen, "record: the sampling interval must be at most %g (s or m), got %g",
                   FE_REC_INTERVAL_MAX, interval);
  if (n < 0 || n > FE_REC_CHANNELS_MAX)
    return fe_fail(FE_ERROR, err, errlen, "record: %d channels, at most %d", n, FE_REC_CHANNELS_MAX);
  r->file = fopen(path, "w");
  if (!r->file) {
    return fe_fail(FE_ERROR, err, errlen, "record: cannot open '%s' for writing: %s", path, strerror(errno));
  }
  r->buffer = malloc(FE_RECBUF);
  r->channel = malloc(sizeof(feChannel) * (size_t)(n ? n : 1));
  r->path = strdup(path);
  if (!r->buffer || !r->channel || !r->path) {
    fe_recorderClose(r);
    return fe_fail(FE_ERROR, err, errlen, "record: out of memory");
  }
  memcpy(r->channel, ch, sizeof(feChannel) * (size_t)n);
  r->nchannel = n;
  r->by_distance = by_distance;
  r->interval = interval;
  int status = FE_OK;
  for (int i = 0; i < n && status == FE_OK; i++) {
    char cell[FE_ERRLEN + 64];
    int k = snprintf(cell, sizeof(cell), "%s%s [%s]", i ? "," : "", names[i], units[i]);
    status = put(r, cell, (size_t)k < sizeof(cell) ? (size_t)k : sizeof(cell) - 1);
  }
  if (status == FE_OK) status = put(r, "\n", 1);
  if (status == FE_OK) status = fe_recorderFlush(r);   // an unwritable file shows at once
  if (status != FE_OK) return fe_recorderFinish(r, err, errlen);
  return FE_OK;
}

/* the ten significant digits of v > 0 (finite, normal) correctly rounded, as an integer in
   [1e9, 1e10), and its decimal exponent; 0 when the scaled value lies too near a rounding tie for
   the double arithmetic to decide it (about 1e-5 of the cases) or v is out of the scaled range */
static int digits10(double v, uint64_t *digits, int *exp10) {
  static const double p10[23] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12,
                                  1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };
  int e2;
  frexp(v, &e2);                                   // v in [2^(e2-1), 2^e2)
  int e10 = (int)floor((e2 - 1) * 0.30102999566398120);   // floor(log10 v), or one less
  for (int pass = 0; pass < 3; pass++) {
    int k = 9 - e10;                               // m = v 10^k, in [1e9, 1e10) when e10 is right
    double m;                                      // within 2 roundings: |error| < 5e-16 m < 5e-6
    if (k >= 0 && k <= 22) m = v * p10[k];
    else if (k > 22 && k <= 44) m = v * p10[22] * p10[k - 22];
    else if (k < 0 && k >= -22) m = v / p10[-k];
    else if (k < -22 && k >= -44) m = v / p10[22] / p10[-k - 22];
    else return 0;
    if (!(m < 1.1e10)) { e10++; continue; }
    double fl = floor(m), frac = m - fl;           // exact: m < 2^34
    if (fabs(frac - 0.5) < 1e-5) return 0;         // too near a tie: let the C library round it
    uint64_t n = (uint64_t)fl + (frac > 0.5);
    if (n < 1000000000ULL) { e10--; continue; }
    if (n >= 10000000000ULL) { e10++; continue; }
    *digits = n;
    *exp10 = e10;
    return 1;
  }
  return 0;
}

/* v as printf's "%.10g" writes it, to the byte (test_output.c checks it against snprintf), about
   twenty times cheaper; buf holds at least 32 bytes; returns the length */
int fe_formatG10(double v, char *buf) {
  uint64_t n;
  int x;
  if (v == 0) {
    int neg = signbit(v) != 0;
    memcpy(buf, "-0", 3);
    if (!neg) buf[0] = '0', buf[1] = 0;
    return 1 + neg;
  }
  if (!isnormal(v) || !digits10(fabs(v), &n, &x)) return snprintf(buf, 32, "%.10g", v);
  char d[10], *o = buf;
  for (int i = 9; i >= 0; i--) { d[i] = (char)('0' + n % 10); n /= 10; }
  int nd = 10;                                     // significant digits left after the trailing zeros
  while (nd > 1 && d[nd - 1] == '0') nd--;
  if (v < 0) *o++ = '-';
  if (x >= -4 && x < 10) {                         // %f style
    if (x < 0) {
      *o++ = '0', *o++ = '.';
      for (int i = 0; i < -x - 1; i++) *o++ = '0';
      for (int i = 0; i < nd; i++) *o++ = d[i];
    } else {
      for (int i = 0; i <= x; i++) *o++ = d[i];
      if (nd > x + 1) {
        *o++ = '.';
        for (int i = x + 1; i < nd; i++) *o++ = d[i];
      }
    }
  } else {                                         // %e style, at least two exponent digits
    *o++ = d[0];
    if (nd > 1) {
      *o++ = '.';
      for (int i = 1; i < nd; i++) *o++ = d[i];
    }
    *o++ = 'e', *o++ = x < 0 ? '-' : '+';
    int ax = x < 0 ? -x : x;
    if (ax >= 100) *o++ = (char)('0' + ax / 100);
    *o++ = (char)('0' + ax / 10 % 10), *o++ = (char)('0' + ax % 10);
  }
  *o = 0;
  return (int)(o - buf);
}

int fe_recorderWrite(feRecorder *r, const feModel *m, const feData *d) {
  char cell[40];
  for (int i = 0; i < r->nchannel; i++) {
    cell[0] = ',';                         // the separator, then the value (no %s to format)
    int k = fe_formatG10(fe_channelValue(m, d, r->channel[i]), cell + 1);
    if (put(r, i ? cell : cell + 1, (size_t)k + (i ? 1 : 0)) != FE_OK) return FE_ERROR;
  }
  if (put(r, "\n", 1) != FE_OK) return FE_ERROR;
  r->rows++;
  return FE_OK;
}

/* how far short of a grid point the sampled quantity may fall and still be on it: half a step (the
   time accumulated step by step drifts from k dt by rounding, 1e-11 s after 50 000 steps), at least
   1e-9 of the interval */
static double grid_tolerance(const feRecorder *r, const feData *d) {
  double step = r->by_distance ? fabs(d->speed) * d->run.dt : d->run.dt;
  double tol = 1e-9 * r->interval;
  if (isfinite(step) && 0.5 * step > tol && 0.5 * step < 0.5 * r->interval) tol = 0.5 * step;
  return tol;
}

int fe_recorderDue(const feRecorder *r, const feData *d) {
  if (!r || !r->file) return 0;
  double x = r->by_distance ? fabs(d->dist - r->origin) : d->time - r->origin;
  return x + grid_tolerance(r, d) >= r->next * r->interval;
}

int fe_recorderSample(feRecorder *r, const feModel *m, const feData *d) {
  if (!fe_recorderDue(r, d)) return FE_OK;
  double x = r->by_distance ? fabs(d->dist - r->origin) : d->time - r->origin;
  r->next = (long long)floor((x + grid_tolerance(r, d)) / r->interval) + 1;
  return fe_recorderWrite(r, m, d);
}

int fe_recorderFinish(feRecorder *r, char *err, size_t errlen) {
  int status = FE_OK;
  if (r->file) {
    status = fe_recorderFlush(r);
    if (status != FE_OK) fe_fail(FE_ERROR, err, errlen, "%s", r->message);
    if (fclose(r->file) != 0 && status == FE_OK)
      status = fe_fail(FE_ERROR, err, errlen, "record: closing '%s' failed: %s", r->path, strerror(errno));
  }
  free(r->buffer);
  free(r->channel);
  free(r->path);
  memset(r, 0, sizeof(*r));
  return status;
}

void fe_recorderClose(feRecorder *r) {
  fe_recorderFinish(r, NULL, 0);
}
