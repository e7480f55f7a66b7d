/* Lua binding of tracks: "ferro.TrackGeometry" userdata owning an feTrack (from segments or tables)
   and optionally an feIrregularity (synthesised from a PSD or read from a file); evaluation methods.
   Argument reading and conversion only; the numerics are in track.c and irregularity*.c. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "irregularity_psd.h"
#include "lua_track.h"
#include "lua_util.h"
#include "model.h"

typedef struct {
  feTrack t;
  feIrregularity irr;
  int valid, has_irr;
  int nseg, nvert, ngch;      // elements of a designed track; nrow of a table
  int nrow;
  int synth;                  // the irregularities were synthesised (sy, var hold the parameters)
  feIrrSynth sy;
  double var[FE_IRR_NCHAN];   // discrete variance of each synthesised channel [m^2]
  char irr_path[256];         // file of the irregularities, if read
  feTrackCursor cur;          // lookup hints of the methods
  int hint;
} TrackHandle;

static const char *const chan_names[FE_IRR_NCHAN] = { "align", "level", "cross", "gauge" };

/* ---------------------------------------------------------------- reading the spec */

/* scratch memory owned by a userdata left on the stack (collected with it) */
static void *scratch(lua_State *L, size_t bytes) {
  void *p = lua_newuserdatauv(L, bytes ? bytes : 1, 0);
  memset(p, 0, bytes ? bytes : 1);
  return p;
}

/* the length of the list t[key] (0 if absent); leaves the list (or nil) on the stack */
static int get_list(lua_State *L, int t, const char *key) {
  int ty = lua_getfield(L, t, key);
  if (ty == LUA_TNIL) return 0;
  if (ty != LUA_TTABLE) return luaL_error(L, "track: field '%s' must be a list", key);
  return (int)luaL_len(L, -1);
}

static const char *const seg_kinds[] = { "straight", "transition", "curve", NULL };
static const char *const shapes[] = { "clothoid", "bloss", "cosine", NULL };
static const char *const vert_kinds[] = { "grade", "curve", NULL };

static const feSegSpec *read_segments(lua_State *L, int spec, int *n) {
  *n = get_list(L, spec, "segments");
  int lt = lua_gettop(L);
  feSegSpec *seg = scratch(L, (size_t)*n * sizeof *seg);
  for (int k = 0; k < *n; k++) {
    lua_geti(L, lt, k + 1);
    int e = lua_gettop(L);
    luaL_checktype(L, e, LUA_TTABLE);
    seg[k].kind = fe_luaOption(L, e, "kind", -1, seg_kinds, "track");
    seg[k].length = fe_luaNumber(L, e, "length", NAN, "track");
    seg[k].radius = fe_luaNumber(L, e, "radius", 0, "track");
    seg[k].cant = fe_luaNumber(L, e, "cant", 0, "track");
    seg[k].shape = fe_luaOption(L, e, "shape", FE_SHAPE_CLOTHOID, shapes, "track");
    lua_pop(L, 1);
  }
  return seg;
}

static const feVertSpec *read_vertical(lua_State *L, int spec, int *n) {
  *n = get_list(L, spec, "vertical");
  int lt = lua_gettop(L);
  feVertSpec *v = scratch(L, (size_t)*n * sizeof *v);
  for (int k = 0; k < *n; k++) {
    lua_geti(L, lt, k + 1);
    int e = lua_gettop(L);
    luaL_checktype(L, e, LUA_TTABLE);
    v[k].kind = fe_luaOption(L, e, "kind", -1, vert_kinds, "track");
    v[k].length = fe_luaNumber(L, e, "length", 0, "track");
    v[k].radius = fe_luaNumber(L, e, "radius", 0, "track");
    v[k].grade = fe_luaNumber(L, e, "grade", 0, "track");
    lua_pop(L, 1);
  }
  return v;
}

static const feGaugeSpec *read_gauges(lua_State *L, int spec, int *n) {
  *n = get_list(L, spec, "gauges");
  int lt = lua_gettop(L);
  feGaugeSpec *g = scratch(L, (size_t)*n * sizeof *g);
  for (int k = 0; k < *n; k++) {
    lua_geti(L, lt, k + 1);
    int e = lua_gettop(L);
    luaL_checktype(L, e, LUA_TTABLE);
    g[k].s = fe_luaNumber(L, e, "s", NAN, "track");
    g[k].length = fe_luaNumber(L, e, "length", NAN, "track");
    g[k].gauge = fe_luaNumber(L, e, "gauge", NAN, "track");
    lua_pop(L, 1);
  }
  return g;
}

/* the numbers of tab[key] (n of them, or sets *n when *n < 0); NULL if absent */
static const double *read_column(lua_State *L, int tab, const char *key, int *n) {
  if (lua_getfield(L, tab, key) == LUA_TNIL) { lua_pop(L, 1); return NULL; }
  if (!lua_istable(L, -1)) luaL_error(L, "track: table column '%s' must be a list of numbers", key);
  int len = (int)luaL_len(L, -1);
  if (*n < 0) *n = len;
  else if (len != *n) luaL_error(L, "track: table column '%s' has %d rows, s has %d", key, len, *n);
  int col = lua_gettop(L);
  double *v = scratch(L, (size_t)len * sizeof *v);
  for (int i = 0; i < len; i++) {
    lua_geti(L, col, i + 1);
    if (!lua_isnumber(L, -1)) luaL_error(L, "track: table column '%s', row %d: not a number", key, i + 1);
    v[i] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  return v;   // the column table and the scratch stay on the stack until the call returns
}

/* ---------------------------------------------------------------- building */

static int build_segments(lua_State *L, TrackHandle *h, int spec, char *err, size_t errlen) {
  feTrackSpec sp;
  memset(&sp, 0, sizeof sp);
  sp.s0 = fe_luaNumber(L, spec, "s0", 0, "track");
  sp.gauge = fe_luaNumber(L, spec, "gauge", 0, "track");
  sp.b0 = fe_luaNumber(L, spec, "b0", 0, "track");
  sp.psi0 = fe_luaNumber(L, spec, "psi0", 0, "track");
  sp.grade0 = fe_luaNumber(L, spec, "grade0", 0, "track");
  sp.seg = read_segments(L, spec, &sp.nseg);
  sp.vert = read_vertical(L, spec, &sp.nvert);
  sp.gch = read_gauges(L, spec, &sp.ngch);
  h->nseg = sp.nseg;
  h->nvert = sp.nvert;
  h->ngch = sp.ngch;
  return fe_trackBuild(&h->t, &sp, err, errlen);
}

static int build_table(lua_State *L, TrackHandle *h, int spec, char *err, size_t errlen) {
  lua_getfield(L, spec, "table");
  int tab = lua_gettop(L);
  feTrackTable tb;
  memset(&tb, 0, sizeof tb);
  int n = -1;
  tb.s = read_column(L, tab, "s", &n);
  if (!tb.s) return luaL_error(L, "track: the table has no column 's'");
  tb.kappa = read_column(L, tab, "kappa", &n);
  if (!tb.kappa) return luaL_error(L, "track: the table has no column 'kappa'");
  tb.cant = read_column(L, tab, "cant", &n);
  tb.kappav = read_column(L, tab, "kappav", &n);
  tb.gauge = read_column(L, tab, "gauge", &n);
  tb.n = n;
  tb.smooth = fe_luaFlag(L, tab, "smooth");
  tb.gauge0 = fe_luaNumber(L, spec, "gauge", 0, "track");
  tb.b0 = fe_luaNumber(L, spec, "b0", 0, "track");
  tb.psi0 = fe_luaNumber(L, spec, "psi0", 0, "track");
  tb.grade0 = fe_luaNumber(L, spec, "grade0", 0, "track");
  h->nrow = n;
  return fe_trackFromTable(&h->t, &tb, err, errlen);
}

static int build_psd(lua_State *L, TrackHandle *h, int irr, char *err, size_t errlen) {
  feIrrSynth *sy = &h->sy;
  lua_getfield(L, irr, "spectrum");
  sy->spectrum = fe_psdLookup(lua_tostring(L, -1));
  lua_pop(L, 1);
  if (sy->spectrum < 0) return luaL_error(L, "track: irregularities: unknown spectrum");
  lua_getfield(L, irr, "seed");
  int isint;
  lua_Integer seed = lua_tointegerx(L, -1, &isint);
  lua_pop(L, 1);
  sy->seed = isint ? (uint64_t)seed : 1;
  sy->lambda_min = fe_luaNumber(L, irr, "lambda_min", 0, "track");
  sy->lambda_max = fe_luaNumber(L, irr, "lambda_max", 0, "track");
  sy->s0 = fe_luaNumber(L, irr, "s0", 0, "track");
  sy->length = fe_luaNumber(L, irr, "length", 0, "track");
  sy->ds = fe_luaNumber(L, irr, "ds", 0, "track");
  sy->fade = fe_luaNumber(L, irr, "fade", 0, "track");
  sy->cubic = fe_luaFlag(L, irr, "cubic");
  if (lua_getfield(L, irr, "scale") == LUA_TTABLE)
    for (int c = 0; c < FE_IRR_NCHAN; c++) {
      lua_geti(L, -1, c + 1);
      sy->scale[c] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
  lua_pop(L, 1);
  h->synth = 1;
  return fe_irrSynth(&h->irr, sy, h->var, err, errlen);
}

static int build_irr_file(lua_State *L, TrackHandle *h, int irr, char *err, size_t errlen) {
  static const char *const cols[] = { "none", "combined", "rails", NULL };
  static const char *const units[] = { "none", "m", "mm", NULL };
  lua_getfield(L, irr, "path");
  const char *path = lua_tostring(L, -1);
  if (!path) return luaL_error(L, "track: irregularities: no file path");
  snprintf(h->irr_path, sizeof h->irr_path, "%s", path);
  lua_pop(L, 1);
  feIrrOptions o = { fe_luaOption(L, irr, "columns", FE_IRR_COLS_NONE, cols, "track"),
                     fe_luaOption(L, irr, "unit", FE_IRR_UNIT_NONE, units, "track"), fe_luaFlag(L, irr, "cubic"),
                     fe_luaNumber(L, irr, "fade", 0, "track") };
  return fe_irrRead(&h->irr, h->irr_path, &o, err, errlen);
}

static int build_irregularities(lua_State *L, TrackHandle *h, int spec, char *err, size_t errlen) {
  if (lua_getfield(L, spec, "irregularities") == LUA_TNIL) { lua_pop(L, 1); return FE_OK; }
  int irr = lua_gettop(L);
  luaL_checktype(L, irr, LUA_TTABLE);
  lua_getfield(L, irr, "kind");
  const char *kind = lua_tostring(L, -1);
  lua_pop(L, 1);
  int st;
  if (kind && !strcmp(kind, "psd")) st = build_psd(L, h, irr, err, errlen);
  else if (kind && !strcmp(kind, "file")) st = build_irr_file(L, h, irr, err, errlen);
  else return luaL_error(L, "track: irregularities: kind must be \"psd\" or \"file\"");
  if (st == FE_OK) h->has_irr = 1;
  return st;
}

/* core.track(spec) -> handle, warning (or nil). spec: { s0, gauge, b0, psi0, grade0,
   segments = { { kind, length, radius, cant, shape } }, vertical = { { kind = "grade"|"curve",
   length, radius, grade } }, gauges = { { s, length, gauge } } } or { table = { s, kappa, cant,
   kappav, gauge, smooth } }, and irregularities = { kind = "psd", spectrum, seed, lambda_min,
   lambda_max, s0, length, ds, fade, scale = {4}, cubic } | { kind = "file", path, columns, unit,
   cubic, fade } */
static int l_track(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  TrackHandle *h = lua_newuserdatauv(L, sizeof(TrackHandle), 0);   // valid empty state first
  memset(h, 0, sizeof *h);
  luaL_setmetatable(L, FE_LUA_TRACK_MT);
  int hidx = lua_gettop(L);
  char err[FE_ERRLEN] = "";
  int is_table = lua_getfield(L, 1, "table") != LUA_TNIL;
  lua_pop(L, 1);
  int st = is_table ? build_table(L, h, 1, err, sizeof err) : build_segments(L, h, 1, err, sizeof err);
  if (st != FE_OK) return luaL_error(L, "track: %s", err);
  h->valid = 1;
  char warning[FE_ERRLEN];
  memcpy(warning, err, sizeof warning);
  if (build_irregularities(L, h, 1, err, sizeof err) != FE_OK)
    return luaL_error(L, "irregularities: %s", err);
  lua_pushvalue(L, hidx);
  if (warning[0]) lua_pushstring(L, warning);
  else lua_pushnil(L);
  return 2;
}

/* ---------------------------------------------------------------- handle */

static TrackHandle *check_handle(lua_State *L, int i) {
  TrackHandle *h = luaL_checkudata(L, i, FE_LUA_TRACK_MT);
  if (!h->valid) luaL_error(L, "the track was freed");
  return h;
}

static TrackHandle *to_handle(lua_State *L, int i) {
  if (lua_istable(L, i)) {
    lua_getfield(L, i, "_h");
    TrackHandle *h = luaL_testudata(L, -1, FE_LUA_TRACK_MT);
    lua_pop(L, 1);   // the table keeps it alive
    if (!h) luaL_error(L, "bad argument #%d: expected a track", i);
    if (!h->valid) luaL_error(L, "the track was freed");
    return h;
  }
  return check_handle(L, i);
}

const feTrack *fe_luaChecktrack(lua_State *L, int i) {
  return &to_handle(L, i)->t;
}

const feIrregularity *fe_luaTrackirr(lua_State *L, int i) {
  TrackHandle *h = to_handle(L, i);
  return h->has_irr ? &h->irr : NULL;
}

static int track_gc(lua_State *L) {
  TrackHandle *h = luaL_checkudata(L, 1, FE_LUA_TRACK_MT);
  if (h->valid) fe_trackFree(&h->t);
  if (h->has_irr) fe_irrFree(&h->irr);
  h->valid = h->has_irr = 0;
  return 0;
}

static int track_tostring(lua_State *L) {
  TrackHandle *h = luaL_checkudata(L, 1, FE_LUA_TRACK_MT);
  if (!h->valid) lua_pushliteral(L, "ferro.TrackGeometry (freed)");
  else lua_pushfstring(L, "ferro.TrackGeometry (s %f to %f m, %s)", h->t.s0, h->t.s1,
                       h->has_irr ? "with irregularities" : "no irregularities");
  return 1;
}

static void set_num(lua_State *L, const char *key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}

/* h:at(s) -> { kappa, dkappa, cant, dcant, d2cant, phi, dphi, d2phi, kappav, dkappav, grade,
   gauge, dgauge, psi } */
static int track_at(lua_State *L) {
  TrackHandle *h = check_handle(L, 1);
  double s = luaL_checknumber(L, 2);
  feTrackPoint p;
  fe_trackAt(&h->t, s, &h->cur, &p);
  lua_createtable(L, 0, 15);
  set_num(L, "s", s);
  set_num(L, "kappa", p.kappa); set_num(L, "dkappa", p.dkappa);
  set_num(L, "cant", p.cant); set_num(L, "dcant", p.dcant); set_num(L, "d2cant", p.d2cant);
  set_num(L, "phi", p.phi); set_num(L, "dphi", p.dphi); set_num(L, "d2phi", p.d2phi);
  set_num(L, "kappav", p.kappav); set_num(L, "dkappav", p.dkappav);
  set_num(L, "grade", p.grade);
  set_num(L, "gauge", p.gauge); set_num(L, "dgauge", p.dgauge);
  set_num(L, "psi", p.psi);
  return 1;
}

/* h:geometric(s_c, r_ax, r_bx) -> { y, z, psi, grade, phi, dy, dz, dpsi, dgrade, dphi } */
static int track_geometric(lua_State *L) {
  TrackHandle *h = check_handle(L, 1);
  feTrackRel r;
  fe_trackGeometric(&h->t, luaL_checknumber(L, 2), luaL_checknumber(L, 3), luaL_checknumber(L, 4),
                     &h->cur, &r);
  lua_createtable(L, 0, 10);
  set_num(L, "y", r.y); set_num(L, "z", r.z); set_num(L, "psi", r.psi);
  set_num(L, "grade", r.grade); set_num(L, "phi", r.phi);
  set_num(L, "dy", r.dy); set_num(L, "dz", r.dz); set_num(L, "dpsi", r.dpsi);
  set_num(L, "dgrade", r.dgrade); set_num(L, "dphi", r.dphi);
  return 1;
}

/* h:xy(s) -> X, Y (plane position of the centre line from (0, 0) at s0) */
static int track_xy(lua_State *L) {
  TrackHandle *h = check_handle(L, 1);
  double X, Y;
  fe_trackXy(&h->t, luaL_checknumber(L, 2), &X, &Y);
  lua_pushnumber(L, X);
  lua_pushnumber(L, Y);
  return 2;
}

/* h:z(s) -> elevation of the centre line [m] from 0 at s0 */
static int track_z(lua_State *L) {
  TrackHandle *h = check_handle(L, 1);
  lua_pushnumber(L, fe_trackZ(&h->t, luaL_checknumber(L, 2)));
  return 1;
}

/* h:irregularity(s) -> { yl, yr, zl, zr, dyl, dyr, dzl, dzr, align, level, cross, gauge }
   (all zero without irregularities) */
static int track_irregularity(lua_State *L) {
  TrackHandle *h = check_handle(L, 1);
  double s = luaL_checknumber(L, 2);
  feIrrPoint p;
  memset(&p, 0, sizeof p);
  if (h->has_irr) fe_irrAt(&h->irr, s, &h->hint, &p);
  lua_createtable(L, 0, 12);
  set_num(L, "yl", p.yl); set_num(L, "yr", p.yr); set_num(L, "zl", p.zl); set_num(L, "zr", p.zr);
  set_num(L, "dyl", p.dyl); set_num(L, "dyr", p.dyr); set_num(L, "dzl", p.dzl); set_num(L, "dzr", p.dzr);
  set_num(L, "align", p.align); set_num(L, "level", p.level);
  set_num(L, "cross", p.cross); set_num(L, "gauge", p.gauge);
  return 1;
}

/* h:export_irregularities(path, columns = "combined"|"rails", unit = "m"|"mm") */
static int track_export(lua_State *L) {
  static const char *const cols[] = { "combined", "rails", NULL };
  static const char *const units[] = { "m", "mm", NULL };
  TrackHandle *h = check_handle(L, 1);
  const char *path = luaL_checkstring(L, 2);
  int columns = luaL_checkoption(L, 3, "combined", cols) ? FE_IRR_COLS_RAILS : FE_IRR_COLS_COMBINED;
  int unit = luaL_checkoption(L, 4, "m", units) ? FE_IRR_UNIT_MM : FE_IRR_UNIT_M;
  if (!h->has_irr) return luaL_error(L, "export_irregularities: the track has no irregularities");
  char err[FE_ERRLEN];
  if (fe_irrWrite(&h->irr, path, columns, unit, err, sizeof err) != FE_OK)
    return luaL_error(L, "export_irregularities: %s", err);
  return 0;
}

static void push_channels(lua_State *L, const double v[FE_IRR_NCHAN]) {
  lua_createtable(L, 0, FE_IRR_NCHAN);
  for (int c = 0; c < FE_IRR_NCHAN; c++) set_num(L, chan_names[c], v[c]);
}

/* the synthesis parameters as used (defaults filled), discrete and band variances */
static void push_synth(lua_State *L, const TrackHandle *h) {
  const feIrrSynth *sy = &h->sy;
  double lmin = sy->lambda_min > 0 ? sy->lambda_min : 3, lmax = sy->lambda_max > 0 ? sy->lambda_max : 150;
  double band[FE_IRR_NCHAN];
  int any = 0;
  for (int c = 0; c < FE_IRR_NCHAN; c++) any |= sy->scale[c] != 0;
  for (int c = 0; c < FE_IRR_NCHAN; c++) {
    double k = any ? sy->scale[c] : 1;
    band[c] = k * k * fe_psdVariance(sy->spectrum, c, 2 * M_PI / lmax, 2 * M_PI / lmin);
  }
  lua_pushstring(L, fe_psdName(sy->spectrum)); lua_setfield(L, -2, "spectrum");
  lua_pushinteger(L, (lua_Integer)sy->seed); lua_setfield(L, -2, "seed");
  lua_createtable(L, 2, 0);
  lua_pushnumber(L, lmin); lua_rawseti(L, -2, 1);
  lua_pushnumber(L, lmax); lua_rawseti(L, -2, 2);
  lua_setfield(L, -2, "band");
  push_channels(L, h->var); lua_setfield(L, -2, "variance");
  push_channels(L, band); lua_setfield(L, -2, "band_variance");
}

static void push_irr_info(lua_State *L, const TrackHandle *h) {
  const feIrregularity *irr = &h->irr;
  lua_createtable(L, 0, 12);
  lua_pushstring(L, h->synth ? "psd" : "file"); lua_setfield(L, -2, "kind");
  lua_pushinteger(L, irr->n); lua_setfield(L, -2, "n");
  set_num(L, "s0", irr->s[0]);
  set_num(L, "s1", irr->s[irr->n - 1]);
  set_num(L, "ds", irr->ds);
  lua_pushboolean(L, irr->slope != NULL); lua_setfield(L, -2, "cubic");
  if (h->synth) push_synth(L, h);
  else { lua_pushstring(L, h->irr_path); lua_setfield(L, -2, "path"); }
}

/* h:info() -> { s0, s1, length, b0, nseg, nvert, ngauge, nrow, npieces, irregularity = {...} } */
static int track_info(lua_State *L) {
  TrackHandle *h = check_handle(L, 1);
  lua_createtable(L, 0, 10);
  set_num(L, "s0", h->t.s0);
  set_num(L, "s1", h->t.s1);
  set_num(L, "length", h->t.s1 - h->t.s0);
  set_num(L, "b0", h->t.b0);
  lua_pushinteger(L, h->nseg); lua_setfield(L, -2, "nseg");
  lua_pushinteger(L, h->nvert); lua_setfield(L, -2, "nvert");
  lua_pushinteger(L, h->ngch); lua_setfield(L, -2, "ngauge");
  lua_pushinteger(L, h->nrow); lua_setfield(L, -2, "nrow");
  lua_pushinteger(L, h->t.kappa.n - 2); lua_setfield(L, -2, "npieces");
  if (h->has_irr) { push_irr_info(L, h); lua_setfield(L, -2, "irregularity"); }
  return 1;
}

/* core.psd(spectrum, channel, omega) -> S [m^2/(rad/m)]; core.psd_variance(spectrum, channel,
   omega_min, omega_max) -> [m^2]; channel "align"|"level"|"cross"|"gauge" */
static int spectrum_arg(lua_State *L, int i) {
  int sp = fe_psdLookup(luaL_checkstring(L, i));
  if (sp < 0) luaL_argerror(L, i, "unknown spectrum");
  return sp;
}

static int l_psd(lua_State *L) {
  int sp = spectrum_arg(L, 1), c = luaL_checkoption(L, 2, NULL, chan_names);
  lua_pushnumber(L, fe_psd(sp, c, luaL_checknumber(L, 3)));
  return 1;
}

static int l_psd_variance(lua_State *L) {
  int sp = spectrum_arg(L, 1), c = luaL_checkoption(L, 2, NULL, chan_names);
  lua_pushnumber(L, fe_psdVariance(sp, c, luaL_checknumber(L, 3), luaL_checknumber(L, 4)));
  return 1;
}

void fe_luaTrackRegister(lua_State *L) {
  static const luaL_Reg methods[] = {
    { "at", track_at }, { "geometric", track_geometric }, { "xy", track_xy }, { "z", track_z },
    { "irregularity", track_irregularity }, { "export_irregularities", track_export },
    { "info", track_info }, { "free", track_gc }, { NULL, NULL } };
  luaL_newmetatable(L, FE_LUA_TRACK_MT);
  luaL_newlib(L, methods);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, track_gc); lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, track_gc); lua_setfield(L, -2, "__close");
  lua_pushcfunction(L, track_tostring); lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
  static const luaL_Reg funcs[] = {
    { "track", l_track }, { "psd", l_psd }, { "psd_variance", l_psd_variance }, { NULL, NULL } };
  luaL_setfuncs(L, funcs, 0);
  set_num(L, "track_min_radius", FE_TRACK_MIN_RADIUS);
  set_num(L, "track_warn_cant", FE_TRACK_WARN_CANT);
  lua_createtable(L, FE_PSD_NSPECTRUM - 1, 0);
  for (int i = 1; i < FE_PSD_NSPECTRUM; i++) {
    lua_pushstring(L, fe_psdName(i));
    lua_rawseti(L, -2, i);
  }
  lua_setfield(L, -2, "track_spectra");
}
