/* The track frame stage of the step (see track_frame.h and doc/track.md §6). Frames and geometric
   terms are evaluated exactly (fe_trackAt, fe_trackGeometric) every track_refresh metres and
   advanced by Taylor steps with their exact derivatives in between, so they cost a fraction of a
   step and stay continuous through segment joints. */
#include <math.h>
#include <string.h>

#include "irregularity.h"
#include "track.h"
#include "track_frame.h"

/* abscissa of body i's CoG on the track */
static double body_s(const feModel *m, const feData *d, int i) {
  return d->run.s_start + d->dist + m->body_pos[3 * i];
}

static void exact_frames(const feModel *m, feData *d) {
  for (int i = 1; i < m->nbody; i++) {
    feTrackPoint p;
    fe_trackAt(d->run.track, body_s(m, d, i), (feTrackCursor *)(void *)(d->body_cursor + 4 * i), &p);
    double *f = d->body_frame0 + FE_NFRAME * i;
    f[FE_F_KAPPA] = p.kappa;
    f[FE_F_DKAPPA] = p.dkappa;
    f[FE_F_PHI] = p.phi;
    f[FE_F_DPHI] = p.dphi;
    f[FE_F_D2PHI] = p.d2phi;
    f[FE_F_KAPPAV] = p.kappav;
    f[FE_F_DKAPPAV] = p.dkappav;
    f[FE_F_GRADE] = p.grade;
    f[FE_F_GAUGE] = p.gauge;
  }
  for (int c = 0; c < m->nconn; c++) {
    if (m->conn_geosrc[c] != c || m->conn_body[2 * c] == 0) continue;   // shared, or to the track
    int a = m->conn_body[2 * c];
    double s_c = d->run.s_start + d->dist + m->body_pos[3 * a] + m->conn_ra[3 * c];
    feTrackRel r;
    fe_trackGeometric(d->run.track, s_c, m->conn_ra[3 * c], m->conn_rb[3 * c],
                       (feTrackCursor *)(void *)(d->conn_cursor + 4 * c), &r);
    double *g = d->conn_geo0 + FE_NGEO * c;
    g[FE_G_Y] = r.y; g[FE_G_Z] = r.z; g[FE_G_PSI] = r.psi; g[FE_G_GRADE] = r.grade; g[FE_G_PHI] = r.phi;
    g[FE_G_DY] = r.dy; g[FE_G_DZ] = r.dz; g[FE_G_DPSI] = r.dpsi; g[FE_G_DGRADE] = r.dgrade;
    g[FE_G_DPHI] = r.dphi;
  }
  d->frame_s = d->dist;
  d->frame_valid = 1;
}

/* frames and geometric terms at ds from the last exact evaluation */
static void taylor_step(const feModel *m, feData *d, double ds) {
  for (int i = 1; i < m->nbody; i++) {
    const double *f0 = d->body_frame0 + FE_NFRAME * i;
    double *f = d->body_frame + FE_NFRAME * i;
    f[FE_F_KAPPA] = f0[FE_F_KAPPA] + f0[FE_F_DKAPPA] * ds;
    f[FE_F_DKAPPA] = f0[FE_F_DKAPPA];
    f[FE_F_PHI] = f0[FE_F_PHI] + (f0[FE_F_DPHI] + 0.5 * f0[FE_F_D2PHI] * ds) * ds;
    f[FE_F_DPHI] = f0[FE_F_DPHI] + f0[FE_F_D2PHI] * ds;
    f[FE_F_D2PHI] = f0[FE_F_D2PHI];
    f[FE_F_KAPPAV] = f0[FE_F_KAPPAV] + f0[FE_F_DKAPPAV] * ds;
    f[FE_F_DKAPPAV] = f0[FE_F_DKAPPAV];
    f[FE_F_GRADE] = f0[FE_F_GRADE] + (f0[FE_F_KAPPAV] + 0.5 * f0[FE_F_DKAPPAV] * ds) * ds;
    f[FE_F_GAUGE] = f0[FE_F_GAUGE];
  }
  for (int c = 0; c < m->nconn; c++) {
    if (m->conn_geosrc[c] != c || m->conn_body[2 * c] == 0) continue;
    const double *g0 = d->conn_geo0 + FE_NGEO * c;
    double *g = d->conn_geo + FE_NGEO * c;
    for (int k = 0; k < 5; k++) {
      g[k] = g0[k] + g0[5 + k] * ds;
      g[5 + k] = g0[5 + k];
    }
  }
}

void fe_trackFrames(const feModel *m, feData *d) {
  if (!d->run.track) return;
  if (!d->frame_valid || fabs(d->dist - d->frame_s) >= d->run.track_refresh) exact_frames(m, d);
  taylor_step(m, d, d->dist - d->frame_s);
}

/* sine and cosine of a cant angle (|phi| < 0.2 rad: Taylor to phi^7 and phi^8, error below 1e-10);
   times the reciprocals of the constants rather than over them (the same to round-off, no division) */
static void small_sincos(double phi, double *sp, double *cp) {
  double p2 = phi * phi;
  *sp = phi * (1 - p2 * (1.0 / 6) * (1 - p2 * (1.0 / 20) * (1 - p2 * (1.0 / 42))));
  *cp = 1 - p2 * 0.5 * (1 - p2 * (1.0 / 12) * (1 - p2 * (1.0 / 30) * (1 - p2 * (1.0 / 56))));
}

void fe_trackBodyLoads(const feModel *m, feData *d, double g) {
  double V = d->speed, V2 = V * V, A = d->accel;
  for (int i = 1; i < m->nbody; i++) {
    const double *f = d->body_frame + FE_NFRAME * i;
    double *q = d->qfrc + m->body_dofadr[i];
    double mass = m->body_mass[i], sp, cp;
    small_sincos(f[FE_F_PHI], &sp, &cp);
    double kappa = f[FE_F_KAPPA], kv = f[FE_F_KAPPAV];
    const double *I = m->body_inertia + 3 * i;
    // gravity in the track frame minus the frame's acceleration (the level part of gravity, -m g z,
    // is added by fe_bodyForces: here the difference to it)
    q[0] += mass * (-g * f[FE_F_GRADE] - A);
    q[1] += mass * (-g * sp - V2 * kappa * cp);
    q[2] += mass * (-g * (cp - 1) + V2 * kappa * sp - V2 * kv);
    // inertia times the frame's angular acceleration (roll, pitch, yaw)
    q[3] -= I[0] * (V2 * f[FE_F_D2PHI] + A * f[FE_F_DPHI]);
    q[4] += I[1] * (V2 * f[FE_F_DKAPPAV] + A * kv);
    q[5] -= I[2] * (V2 * f[FE_F_DKAPPA] + A * kappa);
  }
}

/* fade-in factor of the irregularities after |dist| metres run, f = smoothstep5(|dist| / L), and its
   derivative along the direction of running (so that the rate is V (f r' + df r)) */
static void fade_in(const feData *d, double *f, double *df) {
  double L = d->run.irr_fade_in, u = L > 0 ? fabs(d->dist) / L : 1;
  *f = 1;
  *df = 0;
  if (u >= 1) return;
  *f = fe_smoothstep5(u);
  *df = 30 * u * u * (u - 1) * (u - 1) / L * (d->dist < 0 ? -1 : 1);
}

void fe_trackRails(const feModel *m, feData *d, int w, double rail[2][2], double rate[2][2]) {
  int b = m->wheelset_body[w];
  memset(rail, 0, 4 * sizeof(double));
  memset(rate, 0, 4 * sizeof(double));
  if (d->run.track) {                       // gauge wider than the contact geometry's: rails move out
    const double *f = d->body_frame + FE_NFRAME * b;
    double half = 0.5 * (f[FE_F_GAUGE] - d->run.track_gauge);
    rail[0][0] += half;
    rail[1][0] -= half;
  }
  if (d->run.irr) {
    feIrrPoint p;
    fe_irrAt(d->run.irr, body_s(m, d, b), &d->irr_hint[w], &p);
    double V = d->speed, f, df;
    fade_in(d, &f, &df);
    rail[0][0] += f * p.yl; rail[0][1] += f * p.zl;
    rail[1][0] += f * p.yr; rail[1][1] += f * p.zr;
    rate[0][0] = V * (f * p.dyl + df * p.yl); rate[0][1] = V * (f * p.dzl + df * p.zl);
    rate[1][0] = V * (f * p.dyr + df * p.yr); rate[1][1] = V * (f * p.dzr + df * p.zr);
  }
}
