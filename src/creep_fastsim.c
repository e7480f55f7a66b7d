/* creep_fastsim.c - Kalker's FASTSIM (Kalker 1982, VSD 11:1-13) on the Hertz ellipse: elliptic strips
   marched from the leading edge, traction bound mu p with Hertz (elliptic, default) or parabolic
   pressure, three, one or blended flexibilities. Fixed-size stack arrays: no allocation. */
#include "creep_law.h"

#include <math.h>


/* flexibilities L1, L2, L3 [m/Pa] reproducing Kalker's linear theory, then the chosen weighting */
static void flexibilities(const feCreepInput *in, const feKalkerCoef *k, double L[3]) {
  double a = in->a, b = in->b, G = in->G, c = sqrt(a * b);
  double xi = in->xi, eta = in->eta, phi = in->phi;
  L[0] = 8.0 * a / (3.0 * k->C11 * G);
  L[1] = 8.0 * a / (3.0 * k->C22 * G);
  L[2] = M_PI * a * sqrt(a / b) / (4.0 * k->C23 * G);
  if (in->flex == FE_FASTSIM_FLEX1) {
    double n = sqrt(xi * xi + eta * eta + c * c * phi * phi);
    double l1 = (fabs(xi) * L[0] + fabs(eta) * L[1] + c * fabs(phi) * L[2]) / n;
    L[0] = L[1] = L[2] = l1;
  } else if (in->flex == FE_FASTSIM_BLEND) {
    /* CONTACT simpflex: weight f/3 towards L_crss, f = creepage over its saturation value */
    double muN = in->mu * in->N, cx = muN / (c * c * G * k->C11), cy = muN / (c * c * G * k->C22);
    double cp = muN / (c * c * G * k->C23);   /* c * (saturating spin) */
    double f = sqrt((xi * xi + eta * eta + c * c * phi * phi) / (cx * cx + cy * cy + cp * cp));
    double w = f < 3.0 ? f / 3.0 : 1.0, ps = phi * 3.0 * M_PI * a / 32.0;
    double lc = (xi * xi + eta * eta + ps * ps) / (xi * xi / L[0] + eta * eta / L[1] + ps * ps / L[2]);
    for (int i = 0; i < 3; i++) L[i] = (1.0 - w) * L[i] + w * lc;
  }
}

/* pressure shape factors of a grid: along a strip sx_i = sqrt(1-t_i^2) (Hertz) or 1-t_i^2
   (parabolic) at the cell centres t_i = 1 - (2i+1)/nx; across strips r_j = sqrt(1 - y_j^2/b^2) */
void fe_fastsimGrid(int nx, int ny, int bound, feFastsimGrid *g) {
  int ell = bound != FE_FASTSIM_PARABOLIC;
  g->nx = nx;
  g->ny = ny;
  g->bound = bound;
  g->S = g->R = 0.0;
  for (int i = 0; i < nx; i++) {
    double t = 1.0 - (2.0 * i + 1.0) / nx, q = 1.0 - t * t;
    g->sx[i] = ell ? sqrt(q) : q;
    g->S += g->sx[i];
  }
  for (int j = 0; j < ny; j++) {
    double e = (j + 0.5) / ny * 2.0 - 1.0, r = sqrt(1.0 - e * e);
    g->rj[j] = r;
    g->R += ell ? r * r : r * r * r;
  }
}

int fe_creepFastsim(const feCreepInput *in, const feKalkerCoef *k, feCreepResult *out) {
  int nx = in->nx ? in->nx : FE_FASTSIM_NX, ny = in->ny ? in->ny : FE_FASTSIM_NY;
  if (nx < 1 || nx > FE_FASTSIM_NMAX || ny < 1 || ny > FE_FASTSIM_NMAX) return FE_CREEP_EGRID;
  out->Fx = out->Fy = out->Mz = 0.0;
  out->slip = 0.0;
  double a = in->a, b = in->b, xi = in->xi, eta = in->eta, phi = in->phi, L[3];
  if (xi == 0.0 && eta == 0.0 && phi == 0.0) return FE_CREEP_OK;
  flexibilities(in, k, L);
  int ell = in->bound != FE_FASTSIM_PARABOLIC;

  /* tractions live at the cell centres t_i = 1 - (2i+1)/nx of each strip (Kalker's scheme: the
     linear limit is then exact to second order). Pressure shape along a strip sx_i = sqrt(1-t_i^2)
     (Hertz) or 1-t_i^2 (parabolic); across strips r_j = sqrt(1 - y_j^2/b^2), so strip j carries
     p = p0 r_j^(1 or 2) sx_i. p0 makes the midpoint sum of the pressure equal N exactly, so that full
     slip gives exactly mu N. */
  feFastsimGrid own;
  const feFastsimGrid *gr = in->grid;
  if (!gr || gr->nx != nx || gr->ny != ny || gr->bound != in->bound) {
    fe_fastsimGrid(nx, ny, in->bound, &own);
    gr = &own;
  }
  const double *sx = gr->sx, *rj = gr->rj;
  double dy = 2.0 * b / ny;
  double p0 = in->N / (2.0 * a / nx * dy * gr->S * gr->R);

  /* march all strips together, cell by cell (inner loop over strips: independent iterations, so the
     sqrt/div latency of the slip projection overlaps; a strip-by-strip march is a serial chain and
     runs 30 % slower). Per strip: gx = dx (xi/L1 - phi y/L3), g0 = dx eta/L2, g1 = dx a_j phi/L3,
     bound mu p0 r^(1|2) */
  double px[FE_FASTSIM_NMAX], py[FE_FASTSIM_NMAX], gx[FE_FASTSIM_NMAX], g0[FE_FASTSIM_NMAX];
  double g1[FE_FASTSIM_NMAX], bd[FE_FASTSIM_NMAX], sfx[FE_FASTSIM_NMAX], sfy[FE_FASTSIM_NMAX];
  double sxy[FE_FASTSIM_NMAX];
  for (int j = 0; j < ny; j++) {
    double r = rj[j], y = -b + (j + 0.5) * dy, dx = 2.0 * a * r / nx;
    gx[j] = dx * (xi / L[0] - phi * y / L[2]);
    g0[j] = dx * eta / L[1];
    g1[j] = dx * a * r * phi / L[2];
    bd[j] = in->mu * p0 * (ell ? r : r * r);
    px[j] = py[j] = sfx[j] = sfy[j] = sxy[j] = 0.0;
  }
  int nslip = 0;
  for (int i = 0; i < nx; i++) {
    /* adhesion trial: advance from the previous centre (or the leading edge, half a cell) by the
       rigid slip integrated over the segment, exact since the slip is linear in x; cs = x/a_j at the
       segment midpoint, cc = x/a_j at the cell centre */
    double hf = i ? 1.0 : 0.5, cs = 1.0 - (i ? 2.0 * i : 0.5) / nx, cc = 1.0 - (2.0 * i + 1.0) / nx;
    double si = sx[i];
    for (int j = 0; j < ny; j++) {
      double qx = px[j] - hf * gx[j], qy = py[j] - hf * (g0[j] + cs * g1[j]);
      double bb = bd[j] * si, q2 = qx * qx + qy * qy;
      if (q2 > bb * bb) {        /* slip: back onto the traction bound, direction kept */
        double sc = bb / sqrt(q2);
        nslip++;
        qx *= sc;
        qy *= sc;
      }
      sfx[j] += qx;
      sfy[j] += qy;
      sxy[j] += cc * qy;
      px[j] = qx;
      py[j] = qy;
    }
  }
  double Fx = 0.0, Fy = 0.0, Mz = 0.0;
  for (int j = 0; j < ny; j++) {
    double r = rj[j], y = -b + (j + 0.5) * dy, w = 2.0 * a * r / nx * dy;
    Fx += w * sfx[j];
    Fy += w * sfy[j];
    Mz += w * (a * r * sxy[j] - y * sfx[j]);
  }
  out->Fx = Fx;
  out->Fy = Fy;
  out->Mz = Mz;
  out->slip = (double)nslip / (nx * ny);
  return FE_CREEP_OK;
}
