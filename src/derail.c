/* The derailment stop (see derail.h): the wheel clearance from the contact model's own geometry
   (the cone's string, or the zone tables of the multi-Hertzian model), Y/Q from the contact outputs. */
#include <math.h>
#include <stdio.h>

#include "contact.h"
#include "contact_table.h"
#include "derail.h"
#include "error.h"

const char *const fe_derail_names[4] = { "none", "wheel lift", "Nadal limit", "flange climb" };

double fe_nadalLimit(double delta, double mu) {
  double t = tan(delta);
  return (t - mu) / (1 + mu * t);
}

/* the geometry in place at abscissa s (past the rail profile changes behind it) */
static const feWheelRail *geometry_at(const feContact *c, int w, double s) {
  const feWheelRail *g = c->geo[w];
  for (int i = 0; i < c->nchange && s >= c->change_s1[i]; i++) g = c->change_geo[i * c->nwheelset + w];
  return g;
}

void fe_wheelClearance(const feModel *m, const feData *d, int w, int side, double *lift, double *shift) {
  const feContact *c = d->run.contact;
  int b = m->wheelset_body[w];
  const double *q = d->qpos + m->body_dofadr[b], *rail = d->ws_rail + 8 * w + 2 * side;
  double sg = side ? -1 : 1, ry = rail[0], rz = rail[1], rroll = 0;
  if (c->rail.on) {
    const double *rs = d->rail_state + 6 * (2 * w + side);
    ry += rs[0] - c->rail.h * rs[2];
    rz += rs[1];
    rroll = rs[2];
  }
  if (c->kind == FE_CONTACT_CONE) {
    const feCone *cn = &c->cone[w];
    double y = q[1] - ry + m->body_r0[b] * q[3];
    *lift = (q[2] - rz + sg * cn->b0 * q[3]) - sg * cn->conicity * y;
    *shift = sg * y;
    return;
  }
  if (c->kind == FE_CONTACT_TABLE) {   // the vertical clearance at the tabulated contact point
    feZone z;
    double yc, y = q[1] - 0.5 * (d->ws_rail[8 * w] + d->ws_rail[8 * w + 2]);
    fe_contactTableZone(c->table[w], side, y, q[2] - rz, q[3] - rroll, &yc, &z);
    *lift = -z.pen;
    *shift = sg * y;    // the wheelset's shift towards this wheel's flange
    return;
  }
  const feWheelRail *g = geometry_at(c, w, d->run.s_start + d->dist + m->body_pos[3 * b]);
  double dy, dz, dphi;
  fe_wheelrailPose(g, side, q[1] - ry, q[2] - rz, q[3], &dy, &dz, &dphi);
  feZone zone[FE_MAXBLEND];
  int n = fe_wheelrailZonesAll(g, side, dy, dphi - rroll, zone);
  *lift = n ? HUGE_VAL : 0;
  for (int i = 0; i < n; i++) *lift = fmin(*lift, zone[i].gap + dz);
  *shift = sg * dy;
}

static int derailed(const feModel *m, feData *d, int wi, int kind, double value, double limit, const char *what) {
  d->derail_wheel = wi;
  d->derail_kind = kind;
  d->derail_value = value;
  d->derail_limit = limit;
  return fe_fail(FE_DERAILED, d->message, sizeof(d->message),
                 "derailed: %s wheel of wheelset %s at t = %.6g s, s = %.6g m: %s %.4g %s the limit %.4g%s",
                 wi % 2 ? "right" : "left", fe_bodyName(m, m->wheelset_body[wi / 2]), d->time,
                 d->run.s_start + d->dist, fe_derail_names[kind], value, kind == FE_DERAIL_NADAL ? "(Y/Q) above" : "m beyond",
                 limit, what);
}

int fe_derailCheck(const feModel *m, feData *d, double ds) {
  const feDerail *dr = d->run.derail;
  if (!dr || !d->run.contact) return FE_OK;
  for (int wi = 0; wi < m->nwheel; wi++) {
    const double *o = d->wheel_out + FE_NWOUT * wi;
    if (dr->nadal > 0) {
      double *run = d->wheel_nadal + wi;
      *run = o[FE_W_YQ] > dr->nadal ? *run + fabs(ds) : 0;
      if (*run >= dr->nadal_length - 1e-9 * fabs(ds)) {
        char what[64];
        snprintf(what, sizeof(what), " over %.3g m run", *run);
        return derailed(m, d, wi, FE_DERAIL_NADAL, o[FE_W_YQ], dr->nadal, what);
      }
    }
    if (dr->lift <= 0 && dr->climb <= 0) continue;
    if (dr->climb <= 0 && o[FE_W_N] > 0) continue;    // a loaded wheel has not lifted
    double lift, shift;
    fe_wheelClearance(m, d, wi / 2, wi % 2, &lift, &shift);
    if (dr->lift > 0 && o[FE_W_N] <= 0 && lift > dr->lift)
      return derailed(m, d, wi, FE_DERAIL_LIFT, lift, dr->lift, " (no normal force)");
    if (dr->climb > 0 && shift > dr->climb)
      return derailed(m, d, wi, FE_DERAIL_CLIMB, shift, dr->climb, " of lateral shift towards the flange");
  }
  return FE_OK;
}
