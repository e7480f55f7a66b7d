/* The track frame in the time step (transformed space, doc/track.md §6): each body's frame at its own
   abscissa (curvature, cant, vertical curvature and their derivatives), the geometric terms of the
   connections from local integrals of curvature, the frame's inertial and gravity loads, and the
   rails' positions at each wheelset (design, gauge, irregularities). */
#ifndef FERRO_TRACK_FRAME_H
#define FERRO_TRACK_FRAME_H

#include "model.h"

// per-body frame values (d->body_frame, FE_NFRAME per body)
enum { FE_F_KAPPA, FE_F_DKAPPA, FE_F_PHI, FE_F_DPHI, FE_F_D2PHI, FE_F_KAPPAV, FE_F_DKAPPAV, FE_F_GRADE,
       FE_F_GAUGE };
// per-connection geometric terms (d->conn_geo, FE_NGEO per connection; feTrackRel order)
enum { FE_G_Y, FE_G_Z, FE_G_PSI, FE_G_GRADE, FE_G_PHI, FE_G_DY, FE_G_DZ, FE_G_DPSI, FE_G_DGRADE, FE_G_DPHI };

// the frames and geometric terms at the current distance: exact every refresh_ds metres, first-
// and second-order Taylor steps from there in between (all quantities stay continuous)
void fe_trackFrames(const feModel *m, feData *d);

// the frame's loads on every body: gravity in the track frame, minus mass times the frame's
// acceleration (centripetal, longitudinal) and inertia times its angular acceleration
void fe_trackBodyLoads(const feModel *m, feData *d, double g);

// geometric terms of connection c added to its relative displacement and velocity (b - a), at the
// connection point rho = (lateral, height above rail) (conn_rho); inline: called per connection
// (always: gcc at -O2 otherwise calls it, and the loop of fe_connForces keeps less in registers)
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void fe_trackConnection(const feModel *m, const feData *d, int c, double disp[6],
                                      double vel[6]) {
  if (!m->conn_body[2 * c]) return;     // to the track: the frame at the other body, no terms
  const double *g = d->conn_geo + FE_NGEO * m->conn_geosrc[c];
  double V = d->speed, rho_y = m->conn_rho[2 * c], rho_z = m->conn_rho[2 * c + 1];
  disp[0] += -g[FE_G_PSI] * rho_y - g[FE_G_GRADE] * rho_z;
  disp[1] += g[FE_G_Y] - g[FE_G_PHI] * rho_z;
  disp[2] += g[FE_G_Z] + g[FE_G_PHI] * rho_y;
  disp[3] += g[FE_G_PHI];
  disp[4] -= g[FE_G_GRADE];
  disp[5] += g[FE_G_PSI];
  vel[0] += V * (-g[FE_G_DPSI] * rho_y - g[FE_G_DGRADE] * rho_z);
  vel[1] += V * (g[FE_G_DY] - g[FE_G_DPHI] * rho_z);
  vel[2] += V * (g[FE_G_DZ] + g[FE_G_DPHI] * rho_y);
  vel[3] += V * g[FE_G_DPHI];
  vel[4] -= V * g[FE_G_DGRADE];
  vel[5] += V * g[FE_G_DPSI];
}

// rail positions at wheelset w (lateral, vertical per side, and their rates d/dt) from the gauge
// and the irregularities, relative to the nominal rails of the track frame. The irregularities are
// multiplied by smoothstep5(|d->dist| / d->run.irr_fade_in): they rise from 0 over the first metres run,
// so a vehicle equilibrated on smooth rails starts at its static loads wherever it starts. Writes
// d->irr_hint[w] (the lookup hint of the irregularities), nothing else of d
void fe_trackRails(const feModel *m, feData *d, int w, double rail[2][2], double rate[2][2]);

#endif
