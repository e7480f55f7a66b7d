/* Lua binding of simulations ("ferro.Sim", see lua_sim.h). The simulation keeps its model, contact
   set-up and track alive through user values. Argument checking and conversion only: the time loop
   is run.c's. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <string.h>

#include "contact.h"
#include "derail.h"
#include "envelope.h"
#include "equilibrate.h"
#include "lua_contact.h"
#include "lua_model.h"
#include "lua_modes.h"
#include "lua_sim.h"
#include "lua_track.h"
#include "lua_util.h"
#include "model.h"
#include "command.h"
#include "output.h"
#include "pace.h"
#include "run.h"
#include "speed.h"
#include "step.h"

#define SIM_MT "ferro.Sim"

typedef struct SimHandle {
  void *model;            // the model's handle (kept alive as user value 1; fe_luaModeluse)
  const feModel *m;       // its model, shared, never changed
  feData d;               // the state, with the simulation's options in d.run
  feRecorder rec;
  feSpeed speed;          // speed profile (x, v carved after the handle), if any
  feRunStats total;       // all runs since the simulation was made or reset
  int valid;
  feSpeed ramp;           // a linear speed ramp of sim:ramp (x, v: ramp_x, ramp_v), d.run.speed while on
  double ramp_x[2], ramp_v[2];
  feDerail derail;        // the derailment criteria, d.run.derail when any is set
  struct SimHandle *prev, *next;   // the open simulations (fe_luaSimsFinish)
} SimHandle;

static SimHandle *open_sims;      // the simulations not yet released, newest first

static void link_open(SimHandle *h) {
  h->prev = NULL;
  h->next = open_sims;
  if (open_sims) open_sims->prev = h;
  open_sims = h;
}

static void unlink_open(SimHandle *h) {
  if (h->prev) h->prev->next = h->next; else if (open_sims == h) open_sims = h->next;
  if (h->next) h->next->prev = h->prev;
  h->prev = h->next = NULL;
}

void fe_luaSimsDisown(void) { open_sims = NULL; }

int fe_luaSimsFinish(void) {
  int n = 0;
  for (SimHandle *h = open_sims; h; h = h->next, n++) fe_recorderFinish(&h->rec, NULL, 0);
  open_sims = NULL;
  return n;
}

static SimHandle *check_sim(lua_State *L, int i) {
  SimHandle *h = luaL_checkudata(L, i, SIM_MT);
  if (!h->valid) luaL_error(L, "the simulation was closed");
  return h;
}

/* core.simulation(model, { dt, speed }) -> sim handle (keeps the model as its user value) */
static int l_simulation(lua_State *L) {
  const feModel *src = fe_luaCheckmodel(L, 1);
  void *mh = fe_luaModelhandle(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  double dt = fe_luaNumber(L, 2, "dt", src->opt.dt, "simulation");
  double speed = fe_luaNumber(L, 2, "speed", 0, "simulation");
  if (!(dt > 0) || !isfinite(dt)) return luaL_error(L, "simulation: field 'dt' must be > 0, got %f", dt);
  if (!isfinite(speed)) return luaL_error(L, "simulation: field 'speed' must be finite");
  const struct feContact *contact = lua_isnoneornil(L, 3) ? NULL : fe_luaCheckcontact(L, 3);
  if (contact && contact->nwheelset != src->nwheelset)
    return luaL_error(L, "simulation: the contact set-up has %d wheelsets, the model %d",
                      contact->nwheelset, src->nwheelset);
  const feTrack *track = lua_isnoneornil(L, 4) ? NULL : fe_luaChecktrack(L, 4);
  const feIrregularity *irr = lua_isnoneornil(L, 4) ? NULL : fe_luaTrackirr(L, 4);
  feRun run;
  fe_defaultRun(src, &run);
  run.dt = dt;
  run.contact = contact;
  run.track = track && !fe_trackIsStraight(track) ? track : NULL;   // no frame terms on straight track
  run.irr = irr;
  run.s_start = fe_luaNumber(L, 2, "start", 0, "simulation");
  lua_getfield(L, 2, "track_s1");   // a bounded track: the run stops at its ends
  if (!lua_isnil(L, -1)) {
    run.track_ends = 1;
    run.track_s0 = fe_luaNumber(L, 2, "track_s0", 0, "simulation");
    run.track_s1 = fe_luaNumber(L, 2, "track_s1", 0, "simulation");
    if (!(run.track_s1 > run.track_s0))
      return luaL_error(L, "simulation: the track's range %f to %f m is empty", run.track_s0, run.track_s1);
  }
  lua_pop(L, 1);
  run.irr_fade_in = fe_luaNumber(L, 2, "fade_in", 0, "simulation");
  if (!(run.irr_fade_in >= 0) || !isfinite(run.irr_fade_in))
    return luaL_error(L, "simulation: field 'fade_in' must be a length >= 0 [m], got %f", run.irr_fade_in);
  run.track_refresh = fe_luaNumber(L, 2, "track_refresh", 0.2, "simulation");
  run.track_gauge = fe_luaNumber(L, 2, "gauge", 1.435, "simulation");
  run.hold_speed = fe_luaNumber(L, 2, "hold_speed", 0, "simulation");
  if (!(run.track_refresh > 0)) return luaL_error(L, "simulation: field 'track_refresh' must be > 0");
  int nspeed = 0;
  lua_getfield(L, 2, "profile_v");
  if (lua_istable(L, -1)) nspeed = (int)luaL_len(L, -1);
  lua_pop(L, 1);
  size_t extra = sizeof(double) * 2 * (size_t)nspeed;
  SimHandle *h = lua_newuserdatauv(L, sizeof(SimHandle) + extra, 3);   // empty until the end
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
    fe_luaVector(L, 2, "profile_x", x, nspeed, "simulation speed profile");
    fe_luaVector(L, 2, "profile_v", v, nspeed, "simulation speed profile");
    lua_getfield(L, 2, "profile_by_distance");
    h->speed = (feSpeed){ lua_toboolean(L, -1), nspeed, x, v };
    lua_pop(L, 1);
    run.speed = &h->speed;
  }
  h->derail = (feDerail){ fe_luaNumber(L, 2, "derail_lift", 0, "simulation"),
                          fe_luaNumber(L, 2, "derail_nadal", 0, "simulation"),
                          fe_luaNumber(L, 2, "derail_nadal_length", 2, "simulation"),
                          fe_luaNumber(L, 2, "derail_climb", 0, "simulation") };
  if (h->derail.lift > 0 || h->derail.nadal > 0 || h->derail.climb > 0) {
    if (!contact) return luaL_error(L, "simulation: the derailment criteria need a wheel-rail contact");
    run.derail = &h->derail;
  }
  if (fe_makeData(src, &h->d) != FE_OK) return luaL_error(L, "simulation: out of memory");
  h->d.run = run;
  h->d.speed = nspeed ? h->speed.v[0] : speed;
  h->model = mh;
  h->m = src;
  fe_luaModeluse(mh, 1);
  h->valid = 1;
  link_open(h);
  return 1;
}

/* frees the state and the recorder, lets go of the model: FE_ERROR (err) when the recorder's file
   could not be written to its end */
static int sim_release(lua_State *L, SimHandle *h, char *err, size_t errlen) {
  int status = FE_OK;
  if (h->valid) {
    unlink_open(h);
    status = fe_recorderFinish(&h->rec, err, errlen);
    fe_freeData(&h->d);
    fe_luaModeluse(h->model, -1);
    h->valid = 0;
    for (int i = 1; i <= 3; i++) {   // the model, contact set-up and track may be collected now
      lua_pushnil(L);
      lua_setiuservalue(L, 1, i);
    }
  }
  return status;
}

static int sim_free(lua_State *L) {   // __gc, __close: errors dropped
  sim_release(L, luaL_checkudata(L, 1, SIM_MT), NULL, 0);
  return 0;
}

/* sim:close(): everything freed; later calls raise "the simulation was closed"; an error when the
   recorder's file could not be written to its end (the memory is freed all the same) */
static int sim_close(lua_State *L) {
  char err[FE_ERRLEN];
  if (sim_release(L, luaL_checkudata(L, 1, SIM_MT), err, sizeof(err)) != FE_OK)
    return luaL_error(L, "%s", err);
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
    luaL_error(L, "unknown channel '%s' (expected time, s, <body>.<x|y|z|phi|chi|psi> (position), "
               "<body>.d<dof> (velocity), <body>.dd<dof> (acceleration), <body>.<ax|ay|az> (acceleration "
               "felt), <wheelset>.torque, <connection>.<Fx|Fy|Fz|Mx|My|Mz> (force), "
               "<connection>.<dx|dy|dz|dphi|dchi|dpsi> (displacement), or <wheelset>.<L|R>.<N|Q|Y|YQ|...> "
               "with a wheel-rail contact; sim:channels() lists them all)", name);
  if (unit) *unit = u;
  return ch;
}

/* sim:set(name, value): a position, velocity or axle-torque channel */
static int sim_set(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  const char *name = luaL_checkstring(L, 2);
  double v = luaL_checknumber(L, 3);
  if (!isfinite(v)) return luaL_error(L, "set: value of '%s' is not finite", name);
  feChannel ch = check_channel(L, h, name, NULL);
  if (fe_channelSet(&h->d, ch, v) != FE_OK)   // the setter of commands during a paced run too
    return luaL_error(L, "set: '%s' cannot be set (positions, velocities, axle torques can)", name);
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
  lua_Integer len = luaL_len(L, 3);
  if (len > FE_REC_CHANNELS_MAX)
    return luaL_error(L, "record: %I channels, at most %d", (LUAI_UACINT)len, FE_REC_CHANNELS_MAX);
  int n = (int)len;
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

/* sim:close_record(): an error naming the file when its rows could not all be written */
static int sim_close_record(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  char err[FE_ERRLEN];
  if (fe_recorderFinish(&h->rec, err, sizeof(err)) != FE_OK) return luaL_error(L, "%s", err);
  return 0;
}

/* sim:flush_record() -> the recorder's file name (nil when none): every row taken so far is in the
   file, which stays open (sim:series reads it back) */
static int sim_flush_record(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  if (!h->rec.file) return 0;
  if (fe_recorderFlush(&h->rec) != FE_OK) return luaL_error(L, "%s", h->rec.message);
  lua_pushstring(L, h->rec.path);
  return 1;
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
  lua_pushinteger(L, (lua_Integer)h->rec.rows_written); lua_setfield(L, -2, "rows");
}

static int push_run(lua_State *L, SimHandle *h, const feRunStats *st, int status);

/* the envelope of a run (envelope.h) from { channels = {names}, window = s } at index i, for a run to
   time_end: its arrays carved from one userdata left on the stack */
static feEnvelope *check_envelope(lua_State *L, SimHandle *h, int i, double time_end) {
  luaL_checktype(L, i, LUA_TTABLE);
  double window = fe_luaNumber(L, i, "window", 1, "run: envelope");
  if (!(window >= h->d.run.dt) || !isfinite(window))
    luaL_error(L, "run: envelope: field 'window' must be at least a step (%g s), got %f", h->d.run.dt, window);
  if (!isfinite(time_end)) luaL_error(L, "run: envelope: give the run a time");
  if (lua_getfield(L, i, "channels") != LUA_TTABLE) luaL_error(L, "run: envelope: field 'channels' must be a list of names");
  int n = (int)luaL_len(L, -1), nw = fe_envelopeWindows(time_end - h->d.time, window);
  if (n < 1) luaL_error(L, "run: envelope: no channels");
  size_t bytes = sizeof(feEnvelope) + sizeof(feChannel) * (size_t)n + sizeof(double) * ((size_t)nw * (2 + 3 * (size_t)n) + 4 * (size_t)n);
  feEnvelope *e = lua_newuserdatauv(L, bytes, 0);
  feChannel *ch = (feChannel *)(void *)(e + 1);
  double *p = (double *)(void *)(ch + n);
  *e = (feEnvelope){ .n = n, .ch = ch, .window = window, .maxwin = nw };
  e->speed = p, p += nw;
  e->time = p, p += nw;
  e->amp = p, p += (size_t)nw * n;
  e->rms = p, p += (size_t)nw * n;
  e->mean = p, p += (size_t)nw * n;
  e->lo = p, e->hi = p + n, e->sum = p + 2 * n, e->sum2 = p + 3 * n;
  for (int j = 0; j < n; j++) {
    lua_geti(L, -2, j + 1);
    const char *name = lua_tostring(L, -1);
    if (!name) luaL_error(L, "run: envelope: channel %d is not a string", j + 1);
    ch[j] = check_channel(L, h, name, NULL);
    lua_pop(L, 1);
  }
  lua_remove(L, -2);       // the channel list; the userdata stays
  fe_envelopeStart(e, &h->d);
  return e;
}

/* { speed = {...}, time = {...}, amp = { {per channel}... }, rms = ..., mean = ... } of an envelope */
static void push_envelope(lua_State *L, const feEnvelope *e) {
  lua_createtable(L, 0, 5);
  const double *cols[2] = { e->speed, e->time };
  const char *names[2] = { "speed", "time" };
  for (int k = 0; k < 2; k++) {
    lua_createtable(L, e->nwin, 0);
    for (int w = 0; w < e->nwin; w++) { lua_pushnumber(L, cols[k][w]); lua_rawseti(L, -2, w + 1); }
    lua_setfield(L, -2, names[k]);
  }
  const double *per[3] = { e->amp, e->rms, e->mean };
  const char *pnames[3] = { "amp", "rms", "mean" };
  for (int k = 0; k < 3; k++) {
    lua_createtable(L, e->n, 0);
    for (int j = 0; j < e->n; j++) {
      lua_createtable(L, e->nwin, 0);
      for (int w = 0; w < e->nwin; w++) { lua_pushnumber(L, per[k][w * e->n + j]); lua_rawseti(L, -2, w + 1); }
      lua_rawseti(L, -2, j + 1);
    }
    lua_setfield(L, -2, pnames[k]);
  }
}

/* sim:run(time_end, dist_end, progress, envelope) -> stats of all runs (field last: this run), status
   ("ok", "interrupted", "diverged", "off_track", "derailed"), msg, and with an envelope table
   { channels, window } its rows (push_envelope). dist_end is a distance run (|d->dist|) */
static int sim_run(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  feRunOption o = { luaL_optnumber(L, 2, HUGE_VAL), luaL_optnumber(L, 3, HUGE_VAL),
                    lua_toboolean(L, 4), NULL };
  if (!isfinite(o.time_end) && !isfinite(o.dist_end))
    return luaL_error(L, "run: give a time or a distance");
  if (isfinite(o.dist_end) && h->d.speed == 0 && !isfinite(o.time_end))
    return luaL_error(L, "run: a distance needs a speed (the simulation runs at rest)");
  if (!lua_isnoneornil(L, 5)) o.env = check_envelope(L, h, 5, o.time_end);
  feRunStats st;
  int status = fe_run(h->m, &h->d, h->rec.file ? &h->rec : NULL, &o, &st);
  push_run(L, h, &st, status);
  if (!o.env) return 3;
  push_envelope(L, o.env);
  return 4;
}

static int push_run(lua_State *L, SimHandle *h, const feRunStats *stp, int status) {
  feRunStats st = *stp;
  feRunStats *tot = &h->total;
  tot->steps += st.steps;
  tot->wall += st.wall;
  tot->simulated += st.simulated;
  tot->realtime_ratio = tot->wall > 0 ? tot->simulated / tot->wall : HUGE_VAL;
  push_stats(L, h, tot);
  push_stats(L, h, &st);
  lua_setfield(L, -2, "last");
  lua_pushstring(L, status == FE_OK ? "ok" : status == FE_INTERRUPTED ? "interrupted" :
                    status == FE_OFF_TRACK ? "off_track" : status == FE_WRITE_ERROR ? "write_error" :
                    status == FE_DERAILED ? "derailed" : "diverged");
  lua_pushstring(L, h->d.message);
  return 3;
}

/* stream channels (names at index i of the options table's list) resolved on the stack; returns the
   number of channels, arrays in *ch, *names, *units */
static int stream_channels(lua_State *L, SimHandle *h, int list, feChannel **ch, const char ***names,
                           const char ***units) {
  int n = (int)luaL_len(L, list);
  *ch = lua_newuserdatauv(L, sizeof(feChannel) * (size_t)(n + 1), 0);
  *names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(n + 1), 0);
  *units = lua_newuserdatauv(L, sizeof(char *) * (size_t)(n + 1), 0);
  for (int i = 0; i < n; i++) {
    lua_geti(L, list, i + 1);
    (*names)[i] = lua_tostring(L, -1);
    if (!(*names)[i]) return luaL_error(L, "stream: channel %d is not a string", i + 1);
    (*ch)[i] = check_channel(L, h, (*names)[i], &(*units)[i]);
    lua_pop(L, 1);
  }
  return n;
}

static void push_pace(lua_State *L, const fePaceStats *ps, const feStream *s, const feCommands *c) {
  lua_createtable(L, 0, 12);
  lua_pushinteger(L, (lua_Integer)ps->frames); lua_setfield(L, -2, "frames");
  lua_pushinteger(L, (lua_Integer)ps->misses); lua_setfield(L, -2, "misses");
  lua_pushnumber(L, ps->jitter_min); lua_setfield(L, -2, "jitter_min");
  lua_pushnumber(L, ps->jitter_median); lua_setfield(L, -2, "jitter_median");
  lua_pushnumber(L, ps->jitter_p99); lua_setfield(L, -2, "jitter_p99");
  lua_pushnumber(L, ps->jitter_max); lua_setfield(L, -2, "jitter_max");
  lua_pushnumber(L, ps->load_mean); lua_setfield(L, -2, "load");
  lua_pushnumber(L, ps->load_max); lua_setfield(L, -2, "load_max");
  lua_pushnumber(L, ps->frame_wall); lua_setfield(L, -2, "frame_wall");
  if (s) { lua_pushinteger(L, (lua_Integer)s->sent); lua_setfield(L, -2, "datagrams");
           lua_pushinteger(L, (lua_Integer)s->errors); lua_setfield(L, -2, "send_errors"); }
  lua_createtable(L, c ? c->nlog : 0, 0);
  for (int i = 0; c && i < c->nlog; i++) {
    lua_createtable(L, 0, 4);
    lua_pushinteger(L, (lua_Integer)c->log[i].frame); lua_setfield(L, -2, "frame");
    lua_pushboolean(L, c->log[i].accepted); lua_setfield(L, -2, "accepted");
    lua_pushstring(L, c->log[i].text); lua_setfield(L, -2, "command");
    lua_pushstring(L, c->log[i].why); lua_setfield(L, -2, "result");
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "commands");
}

/* sim:run_paced(time_end, dist_end, { factor, rate, host, port, channels, file, commands, quiet })
   -> as sim:run, then the paced statistics (with the command log) */
static int sim_run_paced(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  feRunOption o = { luaL_optnumber(L, 2, HUGE_VAL), luaL_optnumber(L, 3, HUGE_VAL), 0, NULL };
  if (!isfinite(o.time_end) && !isfinite(o.dist_end)) return luaL_error(L, "run: give a time or a distance");
  luaL_checktype(L, 4, LUA_TTABLE);
  fePaceOption p = { fe_luaNumber(L, 4, "factor", 1, "run"), fe_luaNumber(L, 4, "rate", 200, "run"), NULL, NULL };
  char err[FE_ERRLEN];
  feStream *s = NULL;
  feCommands *c = NULL;
  if (lua_getfield(L, 4, "commands") == LUA_TSTRING) {
    c = lua_newuserdatauv(L, sizeof(feCommands), 0);   // collected with the stack
    if (fe_commandsOpen(c, lua_tostring(L, -2), err, sizeof(err)) != FE_OK) return luaL_error(L, "run: %s", err);
    lua_getfield(L, 4, "quiet");
    c->quiet = lua_toboolean(L, -1);
  }
  if (lua_getfield(L, 4, "channels") == LUA_TTABLE) {
    feChannel *ch;
    const char **names, **units;
    int n = stream_channels(L, h, lua_absindex(L, -1), &ch, &names, &units);
    lua_getfield(L, 4, "host");
    lua_getfield(L, 4, "file");
    s = lua_newuserdatauv(L, sizeof(feStream), 0);
    if (fe_streamOpen(s, luaL_optstring(L, -3, "127.0.0.1"), (int)fe_luaNumber(L, 4, "port", 0, "run: stream"), ch, names,
                      units, n, luaL_optstring(L, -2, NULL), err, sizeof(err)) != FE_OK) {
      if (c) fe_commandsClose(c);
      return luaL_error(L, "run: %s", err);
    }
  }
  p.stream = s;
  p.commands = c;
  feRunStats st;
  fePaceStats ps;
  int status = fe_runPaced(h->m, &h->d, h->rec.file ? &h->rec : NULL, &o, &p, &st, &ps);
  if (s) fe_streamClose(s);
  if (c) fe_commandsClose(c);
  if (status == FE_ERROR) return luaL_error(L, "run: %s", h->d.message);
  push_run(L, h, &st, status);
  push_pace(L, &ps, s, c);
  return 4;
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
  if (h->d.run.speed && h->d.run.speed != &h->ramp)
    return luaL_error(L, "set_speed: the simulation follows its speed profile; a constant speed needs a "
                      "simulation made with speed = a number");
  h->d.run.speed = NULL;   // a ramp ends here
  h->d.speed = v;
  return 0;
}

/* sim:ramp(t_end, v_end): the speed goes linearly from its present value to v_end at time t_end, then
   holds (a speed profile against time; set_speed ends it) */
static int sim_ramp(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  double t1 = luaL_checknumber(L, 2), v1 = luaL_checknumber(L, 3), accel;
  if (h->d.run.speed && h->d.run.speed != &h->ramp)
    return luaL_error(L, "ramp: the simulation follows its speed profile already");
  if (!(t1 > h->d.time) || !isfinite(t1) || !isfinite(v1))
    return luaL_error(L, "ramp: the end time must be finite and after t = %f s, the speed finite", h->d.time);
  double v0 = h->d.run.speed ? fe_speedAt(h->d.run.speed, h->d.time, h->d.dist, &accel) : h->d.speed;
  h->ramp_x[0] = h->d.time, h->ramp_x[1] = t1;
  h->ramp_v[0] = v0, h->ramp_v[1] = v1;
  h->ramp = (feSpeed){ 0, 2, h->ramp_x, h->ramp_v };
  h->d.run.speed = &h->ramp;
  return 0;
}

/* sim:derailment() -> nil, or { wheelset, side ("L"/"R"), criterion, value, limit, time, s } of the
   derailment that stopped the last run */
static int sim_derailment(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  const feData *d = &h->d;
  if (!d->derail_kind) return 0;
  lua_createtable(L, 0, 7);
  lua_pushstring(L, fe_bodyName(h->m, h->m->wheelset_body[d->derail_wheel / 2])); lua_setfield(L, -2, "wheelset");
  lua_pushstring(L, d->derail_wheel % 2 ? "R" : "L"); lua_setfield(L, -2, "side");
  lua_pushstring(L, fe_derail_names[d->derail_kind]); lua_setfield(L, -2, "criterion");
  lua_pushnumber(L, d->derail_value); lua_setfield(L, -2, "value");
  lua_pushnumber(L, d->derail_limit); lua_setfield(L, -2, "limit");
  lua_pushnumber(L, d->time); lua_setfield(L, -2, "time");
  lua_pushnumber(L, d->run.s_start + d->dist); lua_setfield(L, -2, "s");
  return 1;
}

feData *fe_luaSimState(lua_State *L, int i, const feModel **m) {
  SimHandle *h = check_sim(L, i);
  *m = h->m;
  return &h->d;
}

static int sim_reset(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  double speed = h->d.speed;
  if (h->d.run.speed == &h->ramp) h->d.run.speed = NULL, speed = h->ramp_v[0];   // before the ramp
  fe_resetData(h->m, &h->d);
  h->d.speed = speed;
  memset(&h->total, 0, sizeof(h->total));
  return 0;
}

/* sim:modes{ step, dt_state, fmin } -> the modes of the linearisation about the current state */
static int sim_modes(lua_State *L) {
  SimHandle *h = check_sim(L, 1);
  return fe_luaModes(L, h->m, &h->d, 2);
}

void fe_luaSimRegister(lua_State *L) {
  static const luaL_Reg sim_methods[] = {
    { "set", sim_set }, { "get", sim_get }, { "unit", sim_unit }, { "record", sim_record },
    { "close_record", sim_close_record }, { "run", sim_run }, { "run_paced", sim_run_paced }, { "clock", sim_clock },
    { "set_speed", sim_set_speed }, { "reset", sim_reset }, { "ramp", sim_ramp }, { "derailment", sim_derailment },
    { "settle", sim_settle }, { "close", sim_close }, { "modes", sim_modes }, { "flush_record", sim_flush_record },
    { NULL, NULL }
  };
  fe_luaNewclass(L, SIM_MT, sim_methods, sim_free, sim_tostring);
  lua_pushcfunction(L, l_simulation);
  lua_setfield(L, -2, "simulation");
}
