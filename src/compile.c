/* fe_compile (see compile.h): checks every input, then fills the flat arrays of the model and the
   arrays derived from them. Nothing here runs in the time loop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "error.h"

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

void fe_defaultOption(feOption *opt) {
  opt->dt = 2.5e-4;
  opt->gravity = 9.81;
  opt->max_disp = 1.0;
  opt->max_angle = 0.35;
}

/* the parent a body of its level may have: a carbody none, a bogie a carbody, a wheelset none,
   a carbody or a bogie; always an earlier body (so the hierarchy has no cycle) */
static int check_parent(const feBodySpec *body, int i, char *err, size_t errlen) {
  const feBodySpec *b = &body[i];
  int p = b->parent, plevel = p >= 0 ? body[p].level : -1;
  int ok = b->level == FE_CARBODY ? p == -1
         : b->level == FE_BOGIE ? plevel == FE_CARBODY
         : p == -1 || plevel == FE_CARBODY || plevel == FE_BOGIE;
  if (p >= i) ok = 0;
  if (!ok)
    return fail(err, errlen, "body %s: parent %d (%s) cannot carry a body of level %d", b->name ? b->name : "?",
                p, p < 0 ? "none" : p == 0 ? "the track" : body[p].name ? body[p].name : "?", b->level);
  return FE_OK;
}

static int check_body(const feBodySpec *body, int i, int nbody, char *err, size_t errlen) {
  const feBodySpec *b = &body[i];
  const char *name = b->name ? b->name : "?";
  if (i == 0) return b->level == FE_TRACK ? FE_OK : fail(err, errlen, "body 0 must be the track");
  if (b->level < FE_CARBODY || b->level > FE_WHEELSET)
    return fail(err, errlen, "body %s: level %d is not carbody, bogie or wheelset", name, b->level);
  if (!(b->mass > 0) || !isfinite(b->mass))
    return fail(err, errlen, "body %s: field 'mass' must be a finite number > 0, got %g", name, b->mass);
  for (int k = 0; k < 3; k++) {
    if (!(b->inertia[k] > 0) || !isfinite(b->inertia[k]))
      return fail(err, errlen, "body %s: field 'inertia[%d]' must be a finite number > 0, got %g",
                  name, k + 1, b->inertia[k]);
    if (!isfinite(b->pos[k]))
      return fail(err, errlen, "body %s: position component %d is not finite", name, k + 1);
  }
  if (b->parent < -1 || b->parent >= nbody || b->parent == i)
    return fail(err, errlen, "body %s: parent %d does not exist", name, b->parent);
  if (b->level == FE_WHEELSET && (!(b->r0 > 0) || !isfinite(b->r0)))
    return fail(err, errlen, "body %s: field 'r0' must be a finite number > 0, got %g", name, b->r0);
  return check_parent(body, i, err, errlen);
}

/* a parameter that holds a count or an index: a whole number in [lo, hi] */
static int check_index(const feConnSpec *c, int k, const char *what, int lo, int hi, char *err, size_t errlen) {
  double v = c->par[k];
  if (!(v >= lo && v <= hi) || v != floor(v))
    return fail(err, errlen, "connection %s: %s (parameter %d) must be a whole number from %d to %d, got %g",
                c->name ? c->name : "?", what, k + 1, lo, hi, v);
  return FE_OK;
}

/* the counts and indices among a connection's parameters, and the loads they need */
static int check_conn_par(const feConnSpec *c, char *err, size_t errlen) {
  int loadc = -1, gain = -1;
  switch (c->type) {
    case FE_CONN_BUMPSTOP:
      if (check_index(c, FE_BUMP_NTAB, "the number of table points", 2, FE_TAB_MAX, err, errlen)) return FE_ERROR;
      return check_index(c, FE_BUMP_SIDES, "sides", -1, 1, err, errlen);
    case FE_CONN_TABLE_SPRING:
    case FE_CONN_TABLE_DAMPER:
      if (check_index(c, FE_TAB_NTAB, "the number of table points", 2, FE_TAB_MAX, err, errlen)) return FE_ERROR;
      return check_index(c, FE_TAB_SYM, "symmetric", 0, 1, err, errlen);
    case FE_CONN_FRICTION:
    case FE_CONN_FRICTION_ROT: loadc = FE_FRIC_LOADC; gain = FE_FRIC_GAIN; break;
    case FE_CONN_FRICTION_PLANE: loadc = FE_FPL_LOADC; gain = FE_FPL_GAIN; break;
    default: return FE_OK;
  }
  if (check_index(c, loadc, "the load component", 0, 7, err, errlen)) return FE_ERROR;
  if (c->par[gain] != 0 && c->load < 0)
    return fail(err, errlen, "connection %s: a load gain of %g needs a loading connection (load_from)",
                c->name ? c->name : "?", c->par[gain]);
  return FE_OK;
}

static int check_conn(const feConnSpec *c, int i, int nbody, int nconn, char *err, size_t errlen) {
  const char *name = c->name ? c->name : "?";
  if (c->type < 0 || c->type >= FE_CONN_NTYPE)
    return fail(err, errlen, "connection %s: unknown type %d", name, c->type);
  if (c->a < 0 || c->a >= nbody || c->b < 0 || c->b >= nbody)
    return fail(err, errlen, "connection %s: body %d does not exist", name,
                (c->a < 0 || c->a >= nbody) ? c->a : c->b);
  if (c->a == c->b) return fail(err, errlen, "connection %s joins body %d to itself", name, c->a);
  if (c->b == 0) return fail(err, errlen, "connection %s: the track must be its first body", name);
  if (c->load < -1 || c->load >= nconn || c->load == i)
    return fail(err, errlen, "connection %s: load_from %d is not another connection", name, c->load);
  for (int k = 0; k < 3; k++)
    if (!isfinite(c->at[k]))
      return fail(err, errlen, "connection %s: field 'at[%d]' is not finite", name, k + 1);
  for (int k = 0; k < FE_NPAR; k++)
    if (!isfinite(c->par[k]))
      return fail(err, errlen, "connection %s: parameter %d is not finite", name, k + 1);
  return check_conn_par(c, err, errlen);
}

/* the run options: finite and in their ranges */
static int check_option(const feOption *o, char *err, size_t errlen) {
  if (!(o->dt > 0) || !(o->dt <= FE_DT_MAX))
    return fail(err, errlen, "option 'dt' must be a number > 0 and at most %g s, got %g", FE_DT_MAX, o->dt);
  if (!(o->gravity >= 0) || !(o->gravity <= 1e3))
    return fail(err, errlen, "option 'gravity' must be a number from 0 to 1000 m/s2, got %g", o->gravity);
  if (!(o->max_disp > 0) || !isfinite(o->max_disp))
    return fail(err, errlen, "option 'max_disp' must be a finite number > 0 (m), got %g", o->max_disp);
  if (!(o->max_angle > 0) || !isfinite(o->max_angle))
    return fail(err, errlen, "option 'max_angle' must be a finite number > 0 (rad), got %g", o->max_angle);
  return FE_OK;
}

static int names_size(const feBodySpec *body, int nbody, const feConnSpec *conn, int nconn) {
  size_t n = 0;
  for (int i = 0; i < nbody; i++) n += strlen(body[i].name ? body[i].name : "") + 1;
  for (int i = 0; i < nconn; i++) n += strlen(conn[i].name ? conn[i].name : "") + 1;
  return (int)n;
}

static int add_name(feModel *m, int *used, const char *name) {
  int at = *used;
  size_t len = strlen(name ? name : "");
  memcpy(m->names + at, name ? name : "", len + 1);
  *used += (int)len + 1;
  return at;
}

static void fill_bodies(feModel *m, const feBodySpec *body, int *used) {
  for (int i = 0; i < m->nbody; i++) {
    const feBodySpec *b = &body[i];
    m->body_level[i] = b->level;
    m->body_parent[i] = b->parent;
    m->body_dofadr[i] = i ? FE_NDOF * (i - 1) : -1;
    m->body_name[i] = add_name(m, used, i ? b->name : "track");
    m->body_mass[i] = i ? b->mass : 0;
    m->body_r0[i] = b->r0;
    for (int k = 0; k < 3; k++) {
      m->body_ijk[3 * i + k] = b->ijk[k];
      m->body_inertia[3 * i + k] = i ? b->inertia[k] : 0;
      m->body_pos[3 * i + k] = i ? b->pos[k] : 0;
    }
    if (!i) continue;
    double *dm = m->dof_mass + m->body_dofadr[i];
    dm[0] = dm[1] = dm[2] = b->mass;
    dm[3] = b->inertia[0];
    dm[4] = b->inertia[1];
    dm[5] = b->inertia[2];
    for (int k = 0; k < FE_NDOF; k++) m->dof_invmass[m->body_dofadr[i] + k] = 1 / dm[k];
  }
}

/* diagonal stiffness that a connection of element stiffness k (6) at arm r adds to a body whose
   pitch DOF enters the connection with weight pitch (0: a wheelset's spin, see conn_pitch) */
static void add_kdiag(feModel *m, int body, const double r[3], const double k[6], double pitch) {
  if (!body) return;
  double *kd = m->dof_kdiag + m->body_dofadr[body];
  kd[0] += k[0];
  kd[1] += k[1];
  kd[2] += k[2];
  kd[3] += k[1] * r[2] * r[2] + k[2] * r[1] * r[1] + k[3];
  kd[4] += pitch * (k[0] * r[2] * r[2] + k[2] * r[0] * r[0] + k[4]);
  kd[5] += k[0] * r[1] * r[1] + k[1] * r[0] * r[0] + k[5];
}

/* a connection end on a wheelset is an axlebox: it follows the wheelset's x, y, z, roll and yaw,
   not its rotation about the axle (the pitch DOF of a wheelset is its spin) */
static double end_pitch(const feModel *m, int body) {
  return body && m->body_level[body] == FE_WHEELSET ? 0.0 : 1.0;
}

/* the key by which connections share their track geometric terms: the two bodies and the
   abscissae of both ends, and the connection's index */
typedef struct { int a, b; double ra, rb; int c; } GeoKey;

static int geo_key_cmp(const GeoKey *p, const GeoKey *q) {
  if (p->a != q->a) return p->a < q->a ? -1 : 1;
  if (p->b != q->b) return p->b < q->b ? -1 : 1;
  if (p->ra != q->ra) return p->ra < q->ra ? -1 : 1;
  if (p->rb != q->rb) return p->rb < q->rb ? -1 : 1;
  return 0;
}

static int geo_less(const void *pp, const void *pq) {
  const GeoKey *p = pp, *q = pq;
  int k = geo_key_cmp(p, q);
  return k ? k : (p->c > q->c) - (p->c < q->c);
}

/* connections between the same two bodies at the same abscissa share their track geometric terms:
   each takes the first connection of its group as its source. A sort, not a pairwise search, so
   that compiling costs n log n in the connections */
static int share_geometry(feModel *m) {
  int n = m->nconn;
  if (n == 0) return FE_OK;
  GeoKey *key = malloc(sizeof(*key) * (size_t)n);
  if (!key) return FE_ERROR;
  for (int c = 0; c < n; c++)
    key[c] = (GeoKey){ m->conn_body[2 * c], m->conn_body[2 * c + 1], m->conn_ra[3 * c], m->conn_rb[3 * c], c };
  qsort(key, (size_t)n, sizeof(*key), geo_less);
  for (int i = 0, first = key[0].c; i < n; i++) {
    if (i > 0 && geo_key_cmp(&key[i - 1], &key[i])) first = key[i].c;
    m->conn_geosrc[key[i].c] = first;
  }
  free(key);
  return FE_OK;
}

static void fill_conns(feModel *m, const feConnSpec *conn, int *used) {
  int stateadr = 0, order = 0;
  for (int c = 0; c < m->nconn; c++) {
    const feConnSpec *s = &conn[c];
    const feConnType *t = &fe_conn_types[s->type];
    m->conn_type[c] = s->type;
    m->conn_body[2 * c] = s->a;
    m->conn_body[2 * c + 1] = s->b;
    m->conn_load[c] = s->load;
    m->conn_name[c] = add_name(m, used, s->name);
    m->conn_stateadr[c] = stateadr;
    stateadr += t->nstate;
    memcpy(m->conn_par + FE_NPAR * c, s->par, sizeof(s->par));
    const double *pa = m->body_pos + 3 * s->a, *pb = m->body_pos + 3 * s->b;
    double ref[3] = { pb[0], 0, 0 };          // the track's reference: rail level under b
    if (s->a) memcpy(ref, pa, sizeof(ref));
    for (int k = 0; k < 3; k++) {
      double point = ref[k] + s->at[k];
      m->conn_ra[3 * c + k] = s->at[k];
      m->conn_rb[3 * c + k] = point - pb[k];
    }
    m->conn_pitch[2 * c] = end_pitch(m, s->a);
    m->conn_pitch[2 * c + 1] = end_pitch(m, s->b);
    if (t->in_equilibrium && t->stiffness) {
      double k6[6];
      t->stiffness(s->par, k6);
      add_kdiag(m, s->a, m->conn_ra + 3 * c, k6, m->conn_pitch[2 * c]);
      add_kdiag(m, s->b, m->conn_rb + 3 * c, k6, m->conn_pitch[2 * c + 1]);
    }
  }
  for (int c = 0; c < m->nconn; c++) {
    int a = m->conn_body[2 * c];
    m->conn_rho[2 * c] = m->body_pos[3 * a + 1] + m->conn_ra[3 * c + 1];
    m->conn_rho[2 * c + 1] = m->body_pos[3 * a + 2] + m->conn_ra[3 * c + 2];
  }
  // loading connections first, then the ones they load
  for (int c = 0; c < m->nconn; c++) if (conn[c].load < 0) m->conn_order[order++] = c;
  for (int c = 0; c < m->nconn; c++) if (conn[c].load >= 0) m->conn_order[order++] = c;
}

int fe_compile(feModel *m, const feBodySpec *body, int nbody, const feConnSpec *conn, int nconn,
               const feOption *opt, char *err, size_t errlen) {
  memset(m, 0, sizeof(*m));
  if (nbody < 2) return fail(err, errlen, "a vehicle needs at least one body besides the track");
  if (nbody - 1 > FE_BODY_MAX)
    return fail(err, errlen, "%d bodies, at most %d (besides the track)", nbody - 1, FE_BODY_MAX);
  if (nconn < 0 || nconn > FE_CONN_MAX) return fail(err, errlen, "%d connections, at most %d", nconn, FE_CONN_MAX);
  for (int i = 0; i < nbody; i++)
    if (check_body(body, i, nbody, err, errlen)) return FE_ERROR;
  for (int i = 0; i < nconn; i++)
    if (check_conn(&conn[i], i, nbody, nconn, err, errlen)) return FE_ERROR;
  for (int i = 0; i < nconn; i++)
    if (conn[i].load >= 0 && conn[conn[i].load].load >= 0)
      return fail(err, errlen, "connection %s: load_from names a connection that is itself loaded "
                  "by another one", conn[i].name);
  m->nbody = nbody;
  m->nconn = nconn;
  for (int i = 0; i < nconn; i++) m->nstate += fe_conn_types[conn[i].type].nstate;
  m->nnames = names_size(body, nbody, conn, nconn) + 8;
  for (int i = 0; i < nbody; i++) m->nwheelset += body[i].level == FE_WHEELSET;
  m->nwheel = 2 * m->nwheelset;
  if (opt) m->opt = *opt; else fe_defaultOption(&m->opt);
  if (check_option(&m->opt, err, errlen)) return FE_ERROR;
  if (fe_allocModel(m) != FE_OK) return fail(err, errlen, "out of memory");
  int used = 0, w = 0;
  fill_bodies(m, body, &used);
  for (int i = 0; i < nbody; i++) if (body[i].level == FE_WHEELSET) m->wheelset_body[w++] = i;
  fill_conns(m, conn, &used);
  if (share_geometry(m) != FE_OK) return fail(err, errlen, "out of memory");
  return FE_OK;
}
