/* ferro.core: the thin C binding between the Lua DSL and the engine. Model handles
   ("ferro.Model") come from a plain-table spec; simulation handles ("ferro.Sim") own an feData (with
   the run's options, feRun) and a recorder, and use their model as it is. No numerics here. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "compile.h"
#include "conn.h"
#include "contact.h"
#include "equilibrate.h"
#include "lua_ferro.h"
#include "lua_util.h"
#include "model.h"
#include "output.h"
#include "run.h"
#include "speed.h"
#include "step.h"
#include "lua_track.h"

#define MODEL_MT "ferro.Model"
#define SIM_MT "ferro.Sim"

typedef struct {
  feModel m;
  int valid;              // 0 once freed (its arrays go with the last simulation that uses it)
  int nsim;               // open simulations using the model: it is not changed while any is
} ModelHandle;

typedef struct {
  ModelHandle *model;     // the model's handle (kept alive as user value 1)
  const feModel *m;       // its model, shared, never changed
  feData d;               // the state, with the simulation's options in d.run
  feRecorder rec;
  feSpeed speed;          // speed profile (x, v carved after the handle), if any
  feRunStats total;       // all runs since the simulation was made or reset
  int valid;
} SimHandle;

int luaopen_ferro_core(lua_State *L);
void fe_lua_contact_register(lua_State *L);
void fe_lua_track_register(lua_State *L);
const struct feContact *fe_lua_checkcontact(lua_State *L, int i);

/* ---------- reading the spec ---------- */

static double field_number(lua_State *L, int t, const char *key, double def, const char *where) {
  lua_getfield(L, t, key);
  double v = def;
  if (!lua_isnil(L, -1)) {
    if (!lua_isnumber(L, -1))
      luaL_error(L, "%s: field '%s' must be a number, got %s", where, key, luaL_typename(L, -1));
    v = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  return v;
}

static int field_int(lua_State *L, int t, const char *key, int def, const char *where) {
  double v = field_number(L, t, key, def, where);
  if (v != floor(v)) luaL_error(L, "%s: field '%s' must be an integer, got %g", where, key, v);
  return (int)v;
}

/* reads up to n numbers of the array t[key] into out (missing entries stay as they are) */
static void field_vector(lua_State *L, int t, const char *key, double *out, int n, const char *where) {
  lua_getfield(L, t, key);
  if (lua_istable(L, -1)) {
    for (int i = 0; i < n; i++) {
      if (lua_geti(L, -1, i + 1) != LUA_TNIL) {
        if (!lua_isnumber(L, -1))
          luaL_error(L, "%s: field '%s[%d]' must be a number", where, key, i + 1);
        out[i] = lua_tonumber(L, -1);
      }
      lua_pop(L, 1);
    }
  } else if (!lua_isnil(L, -1)) {
    luaL_error(L, "%s: field '%s' must be a table of numbers", where, key);
  }
  lua_pop(L, 1);
}

static const char *field_string(lua_State *L, int t, const char *key, const char *where) {
  lua_getfield(L, t, key);
  const char *s = lua_tostring(L, -1);
  if (!s) luaL_error(L, "%s: field '%s' must be a string", where, key);
  lua_pop(L, 1);     // the spec table keeps the string alive
  return s;
}

static void read_body(lua_State *L, int t, int i, feBodySpec *b) {
  char where[64];
  snprintf(where, sizeof(where), "body %d", i);
  b->name = field_string(L, t, "name", where);
  snprintf(where, sizeof(where), "body %s", b->name);
  b->level = field_int(L, t, "level", 0, where);
  b->parent = field_int(L, t, "parent", -1, where);
  double ijk[3] = { 0, 0, 0 };
  field_vector(L, t, "ijk", ijk, 3, where);
  for (int k = 0; k < 3; k++) b->ijk[k] = (int)ijk[k];
  b->mass = field_number(L, t, "mass", 0, where);
  field_vector(L, t, "inertia", b->inertia, 3, where);
  field_vector(L, t, "pos", b->pos, 3, where);
  b->r0 = field_number(L, t, "r0", 0, where);
}

static void read_conn(lua_State *L, int t, int i, feConnSpec *c) {
  char where[96];
  snprintf(where, sizeof(where), "connection %d", i + 1);
  c->name = field_string(L, t, "name", where);
  snprintf(where, sizeof(where), "connection %s", c->name);
  const char *type = field_string(L, t, "type", where);
  c->type = fe_connKind(type);
  if (c->type < 0) luaL_error(L, "%s: unknown connection type '%s'", where, type);
  c->a = field_int(L, t, "a", -1, where);
  c->b = field_int(L, t, "b", -1, where);
  c->load = field_int(L, t, "load", -1, where);
  field_vector(L, t, "at", c->at, 3, where);
  field_vector(L, t, "par", c->par, FE_NPAR, where);
}

static void read_option(lua_State *L, int t, feOption *o) {
  fe_defaultOption(o);
  lua_getfield(L, t, "option");
  if (lua_istable(L, -1)) {
    int ot = lua_gettop(L);
    o->dt = field_number(L, ot, "dt", o->dt, "option");
    o->gravity = field_number(L, ot, "gravity", o->gravity, "option");
    o->max_disp = field_number(L, ot, "max_disp", o->max_disp, "option");
    o->max_angle = field_number(L, ot, "max_angle", o->max_angle, "option");
  }
  lua_pop(L, 1);
}

/* spec.equilibrium = { qpos0 = {...}, rail0 = {...}, d0 = {...}, f0 = {...} }: the flat arrays of
   FE_MODEL_EQUILIBRIUM by their keys, optional (a missing array stays zero: a model saved before
   it existed); an array of the wrong length is an error */
static void read_equilibrium(lua_State *L, int t, feModel *m) {
  lua_getfield(L, t, "equilibrium");
  if (lua_istable(L, -1)) {
    int et = lua_gettop(L);
    feEquilField eq[FE_NEQUIL];
    fe_equilibriumFields(m, eq);
    for (int i = 0; i < FE_NEQUIL; i++) {
      lua_getfield(L, et, eq[i].key);
      lua_Integer n = lua_istable(L, -1) ? luaL_len(L, -1) : eq[i].count;
      lua_pop(L, 1);
      if (n != eq[i].count)
        luaL_error(L, "equilibrium: field '%s' has %d values, the model expects %d (%s)", eq[i].key,
                   (int)n, eq[i].count, eq[i].name);
      field_vector(L, et, eq[i].key, eq[i].data, eq[i].count, "equilibrium");
    }
  }
  lua_pop(L, 1);
}

static int array_length(lua_State *L, int t, const char *key) {
  lua_getfield(L, t, key);
  if (!lua_istable(L, -1)) luaL_error(L, "model spec: field '%s' must be a table", key);
  int n = (int)luaL_len(L, -1);
  lua_pop(L, 1);
  return n;
}

/* core.compile(spec) -> model handle */
static int l_compile(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  ModelHandle *h = lua_newuserdatauv(L, sizeof(ModelHandle), 1);
  memset(h, 0, sizeof(*h));
  luaL_setmetatable(L, MODEL_MT);
  int nbody = array_length(L, 1, "bodies"), nconn = array_length(L, 1, "conns");
  feBodySpec *body = lua_newuserdatauv(L, sizeof(feBodySpec) * (size_t)(nbody + 1), 0);
  feConnSpec *conn = lua_newuserdatauv(L, sizeof(feConnSpec) * (size_t)(nconn + 1), 0);
  memset(body, 0, sizeof(feBodySpec) * (size_t)(nbody + 1));
  memset(conn, 0, sizeof(feConnSpec) * (size_t)(nconn + 1));
  lua_getfield(L, 1, "bodies");
  for (int i = 0; i < nbody; i++) {
    lua_geti(L, -1, i + 1);
    if (!lua_istable(L, -1)) luaL_error(L, "model spec: body %d is not a table", i);
    read_body(L, lua_gettop(L), i, &body[i]);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  lua_getfield(L, 1, "conns");
  for (int i = 0; i < nconn; i++) {
    lua_geti(L, -1, i + 1);
    if (!lua_istable(L, -1)) luaL_error(L, "model spec: connection %d is not a table", i + 1);
    read_conn(L, lua_gettop(L), i, &conn[i]);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  feOption opt;
  read_option(L, 1, &opt);
  char err[FE_ERRLEN];
  if (fe_compile(&h->m, body, nbody, conn, nconn, &opt, err, sizeof(err)) != FE_OK)
    return luaL_error(L, "%s", err);
  h->valid = 1;
  read_equilibrium(L, 1, &h->m);
  lua_pop(L, 2);
  return 1;
}

static ModelHandle *check_model(lua_State *L, int i) {
  ModelHandle *h = luaL_checkudata(L, i, MODEL_MT);
  if (!h->valid) luaL_error(L, "the model was freed");
  return h;
}

/* model:free(), __gc, __close: the arrays now, or with the last simulation using them */
static int model_free(lua_State *L) {
  ModelHandle *h = luaL_checkudata(L, 1, MODEL_MT);
  h->valid = 0;
  if (h->nsim == 0) fe_freeModel(&h->m);
  return 0;
}

static int model_tostring(lua_State *L) {
  ModelHandle *h = luaL_checkudata(L, 1, MODEL_MT);
  if (!h->valid) lua_pushliteral(L, "ferro.Model (freed)");
  else lua_pushfstring(L, "ferro.Model (%d bodies, %d DOF, %d connections)", h->m.nbody - 1,
                       h->m.ndof, h->m.nconn);
  return 1;
}

static void push_doubles(lua_State *L, const double *v, int n) {
  lua_createtable(L, n, 0);
  for (int i = 0; i < n; i++) {
    lua_pushnumber(L, v[i]);
    lua_rawseti(L, -2, i + 1);
  }
}

static void push_ints(lua_State *L, const int *v, int n) {
  lua_createtable(L, n, 0);
  for (int i = 0; i < n; i++) {
    lua_pushinteger(L, v[i]);
    lua_rawseti(L, -2, i + 1);
  }
}

/* model:array(name) -> a Lua table copy of a model array (X-macro field view) */
static int model_array(lua_State *L) {
  ModelHandle *h = check_model(L, 1);
  const char *name = luaL_checkstring(L, 2);
  feModel *m = &h->m;
  int nbody = m->nbody, nconn = m->nconn, ndof = m->ndof, nnames = m->nnames;
  int nwheelset = m->nwheelset;
  (void)nbody; (void)nconn; (void)ndof; (void)nnames; (void)nwheelset;
#define push_int(ptr, n) push_ints(L, ptr, n)
#define push_double(ptr, n) push_doubles(L, ptr, n)
#define push_char(ptr, n) lua_pushlstring(L, ptr, (size_t)(n))
#define X(type, fname, count, comment) \
  if (!strcmp(name, #fname)) { push_##type(m->fname, count); return 1; }
  FE_MODEL_ARRAYS(X)
#undef X
#undef push_int
#undef push_double
#undef push_char
  return luaL_error(L, "model:array: no array named '%s'", name);
}

/* model:info() -> { nbody, ndof, nconn, nstate, dt, gravity } */
static int model_info(lua_State *L) {
  feModel *m = &check_model(L, 1)->m;
  lua_createtable(L, 0, 6);
  lua_pushinteger(L, m->nbody); lua_setfield(L, -2, "nbody");
  lua_pushinteger(L, m->ndof); lua_setfield(L, -2, "ndof");
  lua_pushinteger(L, m->nconn); lua_setfield(L, -2, "nconn");
  lua_pushinteger(L, m->nstate); lua_setfield(L, -2, "nstate");
  lua_pushnumber(L, m->opt.dt); lua_setfield(L, -2, "dt");
  lua_pushnumber(L, m->opt.gravity); lua_setfield(L, -2, "gravity");
  return 1;
}

/* model:equilibrate{ tau, tmax, dt, tol } -> report; stores the equilibrium in the model */
static int model_equilibrate(lua_State *L) {
  feModel *m = &check_model(L, 1)->m;
  feEquilOption o;
  fe_defaultEquilOption(&o);
  if (lua_istable(L, 2)) {
    o.tau = field_number(L, 2, "tau", o.tau, "equilibrate");
    o.tmax = field_number(L, 2, "tmax", o.tmax, "equilibrate");
    o.dt = field_number(L, 2, "dt", o.dt, "equilibrate");
    o.residual_tol = field_number(L, 2, "tol", o.residual_tol, "equilibrate");
  }
  const struct feContact *contact = lua_isnoneornil(L, 3) ? NULL : fe_lua_checkcontact(L, 3);
  if (contact && contact->nwheelset != m->nwheelset)
    return luaL_error(L, "equilibrate: the contact set-up has %d wheelsets, the model %d",
                      contact->nwheelset, m->nwheelset);
  if (check_model(L, 1)->nsim > 0)
    return luaL_error(L, "equilibrate: %d simulation(s) use this model, which is fixed while they do: "
                      "close them, or compile the model again", check_model(L, 1)->nsim);
  feEquilReport r;
  char err[FE_ERRLEN];
  o.contact = contact;
  int st = fe_equilibrate(m, &o, &r, err, sizeof(err));
  if (st != FE_OK) return luaL_error(L, "%s", err);
  lua_createtable(L, 0, 6);
  lua_pushinteger(L, (lua_Integer)r.steps); lua_setfield(L, -2, "iterations");
  lua_pushnumber(L, r.time); lua_setfield(L, -2, "time");
  lua_pushnumber(L, r.dt); lua_setfield(L, -2, "dt");
  lua_pushnumber(L, r.residual); lua_setfield(L, -2, "residual");
  lua_pushnumber(L, r.kinetic); lua_setfield(L, -2, "kinetic");
  return 1;
}

/* model:equilibrium() -> { qpos0, rail0, d0, f0 }: every array of FE_MODEL_EQUILIBRIUM, flat */
static int model_equilibrium(lua_State *L) {
  feModel *m = &check_model(L, 1)->m;
  feEquilField eq[FE_NEQUIL];
  fe_equilibriumFields(m, eq);
  lua_createtable(L, 0, FE_NEQUIL);
  for (int i = 0; i < FE_NEQUIL; i++) {
    push_doubles(L, eq[i].data, eq[i].count);
    lua_setfield(L, -2, eq[i].key);
  }
  return 1;
}

/* ---------- simulations ---------- */

static SimHandle *check_sim(lua_State *L, int i) {
  SimHandle *h = luaL_checkudata(L, i, SIM_MT);
  if (!h->valid) luaL_error(L, "the simulation was closed");
  return h;
}

/* core.simulation(model, { dt, speed, ... }, contact, track) -> sim handle (keeps the model, the
   contact set-up and the track as its user values; the model is used as it is, never copied). The
   fields are read and checked first: an error leaves an empty handle that owns nothing */
static int l_simulation(lua_State *L) {
  ModelHandle *mh = check_model(L, 1);
  const feModel *src = &mh->m;
  luaL_checktype(L, 2, LUA_TTABLE);
  double dt = field_number(L, 2, "dt", src->opt.dt, "simulation");
  double speed = field_number(L, 2, "speed", 0, "simulation");
  if (!(dt > 0) || !isfinite(dt)) return luaL_error(L, "simulation: field 'dt' must be > 0, got %f", dt);
  if (!isfinite(speed)) return luaL_error(L, "simulation: field 'speed' must be finite");
  const struct feContact *contact = lua_isnoneornil(L, 3) ? NULL : fe_lua_checkcontact(L, 3);
  if (contact && contact->nwheelset != src->nwheelset)
    return luaL_error(L, "simulation: the contact set-up has %d wheelsets, the model %d",
                      contact->nwheelset, src->nwheelset);
  const feTrack *track = lua_isnoneornil(L, 4) ? NULL : fe_lua_checktrack(L, 4);
  const feIrregularity *irr = lua_isnoneornil(L, 4) ? NULL : fe_lua_trackirr(L, 4);
  feRun run;
  fe_defaultRun(src, &run);
  run.dt = dt;
  run.contact = contact;
  run.track = track && !fe_track_is_straight(track) ? track : NULL;   // no frame terms on straight track
  run.irr = irr;
  run.s_start = field_number(L, 2, "start", 0, "simulation");
  lua_getfield(L, 2, "track_s1");   // a bounded track: the run stops at its ends
  if (!lua_isnil(L, -1)) {
    run.track_ends = 1;
    run.track_s0 = field_number(L, 2, "track_s0", 0, "simulation");
    run.track_s1 = field_number(L, 2, "track_s1", 0, "simulation");
    if (!(run.track_s1 > run.track_s0))
      return luaL_error(L, "simulation: the track's range %f to %f m is empty", run.track_s0, run.track_s1);
  }
  lua_pop(L, 1);
  run.irr_fade_in = field_number(L, 2, "fade_in", 0, "simulation");
  if (!(run.irr_fade_in >= 0) || !isfinite(run.irr_fade_in))
    return luaL_error(L, "simulation: field 'fade_in' must be a length >= 0 [m], got %f", run.irr_fade_in);
  run.track_refresh = field_number(L, 2, "track_refresh", 0.2, "simulation");
  run.track_gauge = field_number(L, 2, "gauge", 1.435, "simulation");
  run.hold_speed = field_number(L, 2, "hold_speed", 0, "simulation");
  if (!(run.track_refresh > 0)) return luaL_error(L, "simulation: field 'track_refresh' must be > 0");
  int nspeed = 0;
  lua_getfield(L, 2, "profile_v");
  if (lua_istable(L, -1)) nspeed = (int)luaL_len(L, -1);
  lua_pop(L, 1);
  size_t extra = sizeof(double) * 2 * (size_t)nspeed;
  SimHandle *h = lua_newuserdatauv(L, sizeof(SimHandle) + extra, 3);
  memset(h, 0, sizeof(*h) + extra);
  luaL_setmetatable(L, SIM_MT);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);
  lua_pushvalue(L, 3);
  lua_setiuservalue(L, -2, 2);      // keeps the contact set-up alive
  lua_pushvalue(L, 4);
  lua_setiuservalue(L, -2, 3);      // and the track
  if (nspeed) {                     // profile_x, profile_v, profile_by_distance
    double *x = (double *)(void *)(h + 1), *v = x + nspeed;
    field_vector(L, 2, "profile_x", x, nspeed, "simulation speed profile");
    field_vector(L, 2, "profile_v", v, nspeed, "simulation speed profile");
    lua_getfield(L, 2, "profile_by_distance");
    h->speed = (feSpeed){ lua_toboolean(L, -1), nspeed, x, v };
    lua_pop(L, 1);
    run.speed = &h->speed;
  }
  if (fe_makeData(src, &h->d) != FE_OK) return luaL_error(L, "simulation: out of memory");
  h->d.run = run;
  h->d.speed = nspeed ? h->speed.v[0] : speed;
  h->model = mh;
  h->m = src;
  mh->nsim++;
  h->valid = 1;
  return 1;
}

static int sim_free(lua_State *L) {
  SimHandle *h = luaL_checkudata(L, 1, SIM_MT);
  if (h->valid) {
    fe_recorderClose(&h->rec);
    fe_freeData(&h->d);
    if (--h->model->nsim == 0 && !h->model->valid) fe_freeModel(&h->model->m);   // freed meanwhile
  }
  h->valid = 0;
  return 0;
}

static int sim_tostring(lua_State *L) {
  SimHandle *h = luaL_checkudata(L, 1, SIM_MT);
  if (!h->valid) lua_pushliteral(L, "ferro.Sim (closed)");
  else lua_pushfstring(L, "ferro.Sim (t = %f s, s = %f m, %d steps)", h->d.time,
                       h->d.run.s_start + h->d.dist, (int)h->d.nstep);
  return 1;
}

static feChannel check_channel(lua_State *L, SimHandle *h, const char *name, const char **unit) {
  feChannel ch;
  const char *u;
  if (fe_channelParse(h->m, &h->d, name, &ch, &u) != FE_OK)
    luaL_error(L, "unknown channel '%s' (expected <body>.<x|y|z|phi|chi|psi>, with a 'd' prefix "
               "for velocities, <connection>.<Fx|Fy|Fz|Mx|My|Mz>, or <wheelset>.<L|R>.<N|Q|Y|YQ|...> "
               "with a wheel-rail contact)", name);
  if (unit) *unit = u;
  return ch;
}

/* sim:set(name, value): a position or velocity channel */
static int sim_set(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  const char *name = luaL_checkstring(L, 2);
  double v = luaL_checknumber(L, 3);
  if (!isfinite(v)) return luaL_error(L, "set: value of '%s' is not finite", name);
  feChannel ch = check_channel(L, h, name, NULL);
  if (ch.kind == FE_CH_QPOS) h->d.qpos[ch.index] = v;
  else if (ch.kind == FE_CH_QVEL) h->d.qvel[ch.index] = v;
  else return luaL_error(L, "set: '%s' is not a position or a velocity", name);
  return 0;
}

/* sim:get(name) -> value of any channel at the current state */
static int sim_get(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  feChannel ch = check_channel(L, h, luaL_checkstring(L, 2), NULL);
  if (ch.kind == FE_CH_CONNF || ch.kind == FE_CH_CONND || ch.kind == FE_CH_QACC ||
      ch.kind == FE_CH_WHEEL || ch.kind == FE_CH_FELT) {
    feData *d = &h->d;
    if (d->nstep == 0) fe_forward(h->m, d);  // forces of the initial state
  }
  lua_pushnumber(L, fe_channelValue(h->m, &h->d, ch));
  return 1;
}

/* sim:unit(name) -> SI unit of a channel */
static int sim_unit(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  const char *unit;
  check_channel(L, h, luaL_checkstring(L, 2), &unit);
  lua_pushstring(L, unit);
  return 1;
}

/* sim:record(path, {channel names}, by_distance, interval, step) -> interval used, steps a row:
   the interval on the grid of step (seconds or metres a step; nil: as asked, fe_recorderGrid) */
static int sim_record(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  const char *path = luaL_checkstring(L, 2);
  luaL_checktype(L, 3, LUA_TTABLE);
  int by_distance = lua_toboolean(L, 4);
  long long nsteps;
  double interval = fe_recorderGrid(luaL_checknumber(L, 5), luaL_optnumber(L, 6, 0), &nsteps);
  int n = (int)luaL_len(L, 3);
  feChannel *ch = lua_newuserdatauv(L, sizeof(feChannel) * (size_t)(n + 1), 0);
  const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(n + 1), 0);
  const char **units = lua_newuserdatauv(L, sizeof(char *) * (size_t)(n + 1), 0);
  for (int i = 0; i < n; i++) {
    lua_geti(L, 3, i + 1);
    names[i] = lua_tostring(L, -1);
    if (!names[i]) return luaL_error(L, "record: channel %d is not a string", i + 1);
    ch[i] = check_channel(L, h, names[i], &units[i]);
    lua_pop(L, 1);      // the table keeps the string
  }
  fe_recorderClose(&h->rec);
  char err[FE_ERRLEN];
  if (fe_recorderOpen(&h->rec, path, ch, names, units, n, by_distance, interval, err,
                      sizeof(err)) != FE_OK)
    return luaL_error(L, "%s", err);
  lua_pushnumber(L, interval);
  lua_pushinteger(L, (lua_Integer)nsteps);
  return 2;
}

static int sim_close_record(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  fe_recorderClose(&h->rec);
  return 0;
}

static void push_stats(lua_State *L, const SimHandle *h, const feRunStats *st) {
  lua_createtable(L, 0, 9);
  lua_pushinteger(L, (lua_Integer)st->steps); lua_setfield(L, -2, "steps");
  lua_pushnumber(L, st->wall); lua_setfield(L, -2, "wall");
  lua_pushnumber(L, st->simulated); lua_setfield(L, -2, "simulated");
  lua_pushnumber(L, st->realtime_ratio); lua_setfield(L, -2, "realtime_ratio");
  lua_pushnumber(L, st->wall > 0 ? (double)st->steps / st->wall : 0);
  lua_setfield(L, -2, "steps_per_second");
  lua_pushnumber(L, h->d.min_substep); lua_setfield(L, -2, "min_substep");
  lua_pushinteger(L, (lua_Integer)h->rec.rows); lua_setfield(L, -2, "rows");
}

/* sim:run(time_end, dist_end, progress) -> stats of all runs (field last: this run), status ("ok",
   "interrupted", "diverged", "off_track"), msg. dist_end is a distance run (|d->dist|) */
static int sim_run(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  feRunOption o = { luaL_optnumber(L, 2, HUGE_VAL), luaL_optnumber(L, 3, HUGE_VAL),
                    lua_toboolean(L, 4) };
  if (!isfinite(o.time_end) && !isfinite(o.dist_end))
    return luaL_error(L, "run: give a time or a distance");
  if (isfinite(o.dist_end) && h->d.speed == 0 && !isfinite(o.time_end))
    return luaL_error(L, "run: a distance needs a speed (the simulation runs at rest)");
  feRunStats st;
  int status = fe_run(h->m, &h->d, h->rec.file ? &h->rec : NULL, &o, &st);
  feRunStats *tot = &h->total;
  tot->steps += st.steps;
  tot->wall += st.wall;
  tot->simulated += st.simulated;
  tot->realtime_ratio = tot->wall > 0 ? tot->simulated / tot->wall : HUGE_VAL;
  push_stats(L, h, tot);
  push_stats(L, h, &st);
  lua_setfield(L, -2, "last");
  lua_pushstring(L, status == FE_OK ? "ok" : status == FE_INTERRUPTED ? "interrupted" :
                    status == FE_OFF_TRACK ? "off_track" : "diverged");
  lua_pushstring(L, h->d.message);
  return 3;
}

/* sim:settle(tmax) -> report: the vehicle settled where it stands (fe_settle) */
static int sim_settle(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  feEquilReport r;
  char err[FE_ERRLEN];
  if (fe_settle(h->m, &h->d, luaL_optnumber(L, 2, 30), &r, err, sizeof(err)) != FE_OK)
    return luaL_error(L, "%s", err);
  lua_createtable(L, 0, 4);
  lua_pushinteger(L, (lua_Integer)r.steps); lua_setfield(L, -2, "iterations");
  lua_pushnumber(L, r.time); lua_setfield(L, -2, "time");
  lua_pushnumber(L, r.kinetic); lua_setfield(L, -2, "kinetic");
  lua_pushboolean(L, r.converged); lua_setfield(L, -2, "converged");
  return 1;
}

/* sim:clock() -> time, position of the vehicle's reference on the track, steps, distance run, speed */
static int sim_clock(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  lua_pushnumber(L, h->d.time);
  lua_pushnumber(L, h->d.run.s_start + h->d.dist);
  lua_pushinteger(L, (lua_Integer)h->d.nstep);
  lua_pushnumber(L, h->d.dist);
  double accel;
  lua_pushnumber(L, h->d.run.speed ? fe_speedAt(h->d.run.speed, h->d.time, h->d.dist, &accel) : h->d.speed);
  return 5;
}

static int sim_set_speed(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  double v = luaL_checknumber(L, 2);
  if (!isfinite(v)) return luaL_error(L, "speed must be finite");
  h->d.speed = v;
  return 0;
}

static int sim_reset(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  double speed = h->d.speed;
  fe_resetData(h->m, &h->d);
  h->d.speed = speed;
  memset(&h->total, 0, sizeof(h->total));
  return 0;
}

static int l_isatty(lua_State *L) {
  lua_pushboolean(L, isatty((int)luaL_optinteger(L, 1, 2)));
  return 1;
}

static int l_clock(lua_State *L) {
  lua_pushnumber(L, fe_wallclock());
  return 1;
}

/* core.conn_types() -> { name = { nstate, in_equilibrium } } */
static int l_conn_types(lua_State *L) {
  lua_newtable(L);
  for (int i = 0; i < FE_CONN_NTYPE; i++) {
    lua_createtable(L, 0, 2);
    lua_pushinteger(L, fe_conn_types[i].nstate); lua_setfield(L, -2, "nstate");
    lua_pushboolean(L, fe_conn_types[i].in_equilibrium); lua_setfield(L, -2, "in_equilibrium");
    lua_setfield(L, -2, fe_conn_types[i].name);
  }
  return 1;
}

static const luaL_Reg model_methods[] = {
  { "array", model_array }, { "info", model_info }, { "equilibrate", model_equilibrate },
  { "equilibrium", model_equilibrium }, { "free", model_free }, { NULL, NULL }
};

static const luaL_Reg sim_methods[] = {
  { "set", sim_set }, { "get", sim_get }, { "unit", sim_unit }, { "record", sim_record },
  { "close_record", sim_close_record }, { "run", sim_run }, { "clock", sim_clock },
  { "set_speed", sim_set_speed }, { "reset", sim_reset }, { "settle", sim_settle }, { "close", sim_free }, { NULL, NULL }
};


int luaopen_ferro_core(lua_State *L) {
  fe_lua_newclass(L, MODEL_MT, model_methods, model_free, model_tostring);
  fe_lua_newclass(L, SIM_MT, sim_methods, sim_free, sim_tostring);
  static const luaL_Reg funcs[] = {
    { "compile", l_compile }, { "simulation", l_simulation }, { "isatty", l_isatty },
    { "clock", l_clock }, { "conn_types", l_conn_types }, { NULL, NULL }
  };
  luaL_newlib(L, funcs);
  fe_lua_contact_register(L);
  fe_lua_track_register(L);
  lua_pushliteral(L, FERRO_VERSION);
  lua_setfield(L, -2, "version");
  lua_pushinteger(L, FE_NPAR);
  lua_setfield(L, -2, "npar");
  return 1;
}
