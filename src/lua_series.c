/* Lua binding of series (see lua_series.h): "ferro.Table" holds the columns of a CSV read back (or of
   a derived result), "ferro.Series" is one column over a range of its rows, with the table's time and
   distance columns, keeping its table alive as user value. Argument checking and conversion only:
   the numerics are series.c's, signal_*.c's and assess.c's. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assess.h"
#include "lua_series.h"
#include "lua_util.h"
#include "series.h"
#include "signal_proc.h"

#define TABLE_MT "ferro.Table"
#define SERIES_MT "ferro.Series"

typedef struct {
  feTable t;              // the columns (empty until filled: freed by __gc)
  char path[256];         // the file it was read from ("" when derived)
} TableHandle;

typedef struct {
  const feTable *t;       // the table (kept alive as user value 1)
  int col, tcol, scol;    // value, time and distance columns (-1: none)
  long i0, n;             // rows [i0, i0 + n) of the table
} SeriesHandle;

static TableHandle *new_table(lua_State *L) {   // the handle, valid and empty, on the stack
  TableHandle *h = lua_newuserdatauv(L, sizeof(TableHandle), 0);
  memset(h, 0, sizeof(*h));
  luaL_setmetatable(L, TABLE_MT);
  return h;
}

static int table_gc(lua_State *L) {
  fe_tableFree(&((TableHandle *)luaL_checkudata(L, 1, TABLE_MT))->t);
  return 0;
}

static TableHandle *check_table(lua_State *L, int i) { return luaL_checkudata(L, i, TABLE_MT); }
static SeriesHandle *check_series(lua_State *L, int i) { return luaL_checkudata(L, i, SERIES_MT); }

static const double *values(const SeriesHandle *s) { return s->t->col[s->col] + s->i0; }
static const double *times(const SeriesHandle *s) { return s->tcol >= 0 ? s->t->col[s->tcol] + s->i0 : NULL; }
static const double *dists(const SeriesHandle *s) { return s->scol >= 0 ? s->t->col[s->scol] + s->i0 : NULL; }
static const char *sname(const SeriesHandle *s) { return s->t->name[s->col]; }

/* the time and distance columns of a table: "time" (or "t") and "s" */
static void time_columns(const feTable *t, int *tcol, int *scol) {
  *tcol = fe_tableFind(t, "time");
  if (*tcol < 0) *tcol = fe_tableFind(t, "t");
  *scol = fe_tableFind(t, "s");
}

/* pushes the series of column col of the table at index ti, rows [i0, i0 + n) */
static SeriesHandle *push_series(lua_State *L, int ti, int col, long i0, long n) {
  ti = lua_absindex(L, ti);
  TableHandle *th = check_table(L, ti);
  SeriesHandle *s = lua_newuserdatauv(L, sizeof(SeriesHandle), 1);
  s->t = &th->t;
  s->col = col;
  time_columns(&th->t, &s->tcol, &s->scol);
  s->i0 = i0;
  s->n = n;
  luaL_setmetatable(L, SERIES_MT);
  lua_pushvalue(L, ti);
  lua_setiuservalue(L, -2, 1);
  return s;
}

/* a new table of n rows with columns time (if *t), s (if *sd) and the value, pushed as a series;
   *t, *sd, *v receive the columns to fill (a NULL in *t or *sd on entry: no such column) */
static SeriesHandle *push_derived(lua_State *L, long n, double **t, double **sd, double **v, const char *name,
                                  const char *unit) {
  const char *names[3], *units[3];
  int k = 0;
  if (*t) { names[k] = "time"; units[k++] = "s"; }
  if (*sd) { names[k] = "s"; units[k++] = "m"; }
  names[k] = name; units[k++] = unit;
  TableHandle *th = new_table(L);
  char err[FE_ERRLEN];
  if (fe_tableMake(&th->t, k, n, names, units, err, sizeof err) != FE_OK) luaL_error(L, "%s", err);
  th->t.nrow = n;
  k = 0;
  if (*t) *t = th->t.col[k++];
  if (*sd) *sd = th->t.col[k++];
  *v = th->t.col[k];
  SeriesHandle *s = push_series(L, -1, k, 0, n);
  lua_remove(L, -2);
  return s;
}

/* a derived series of the same rows as s (its time and distance copied), value column to fill */
static double *push_like(lua_State *L, const SeriesHandle *s, const char *name, const char *unit) {
  double *t = (double *)times(s), *sd = (double *)dists(s), *v;
  const double *t0 = t, *s0 = sd;
  push_derived(L, s->n, &t, &sd, &v, name, unit);
  if (t) memcpy(t, t0, sizeof(double) * (size_t)s->n);
  if (sd) memcpy(sd, s0, sizeof(double) * (size_t)s->n);
  return v;
}

/* core.read(path) -> table of the CSV's columns */
static int l_read(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  TableHandle *h = new_table(L);
  char err[FE_ERRLEN];
  if (fe_tableRead(&h->t, path, err, sizeof err) != FE_OK) return luaL_error(L, "%s", err);
  snprintf(h->path, sizeof h->path, "%s", path);
  return 1;
}

/* core.series(values, { time = {...}, s = {...}, name = "x", unit = "m" }) -> a series from Lua lists */
static int l_series(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  if (lua_isnoneornil(L, 2)) { lua_settop(L, 1); lua_newtable(L); }
  luaL_checktype(L, 2, LUA_TTABLE);
  long n = (long)luaL_len(L, 1);
  const char *name = fe_luaString(L, 2, "name", "value", "series");
  const char *unit = fe_luaString(L, 2, "unit", "", "series");
  int has_t = lua_getfield(L, 2, "time") == LUA_TTABLE, has_s = lua_getfield(L, 2, "s") == LUA_TTABLE;
  lua_pop(L, 2);
  double dummy, *t = has_t ? &dummy : NULL, *sd = has_s ? &dummy : NULL, *v;
  push_derived(L, n, &t, &sd, &v, name, unit);
  for (long i = 0; i < n; i++) {
    if (lua_geti(L, 1, i + 1) != LUA_TNUMBER) return luaL_error(L, "series: value %d is not a number", (int)i + 1);
    v[i] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  const char *keys[2] = { "time", "s" };
  double *cols[2] = { t, sd };
  for (int c = 0; c < 2; c++) {
    if (!cols[c]) continue;
    lua_getfield(L, 2, keys[c]);
    if ((long)luaL_len(L, -1) != n) return luaL_error(L, "series: field '%s' must have %d values like the series", keys[c], (int)n);
    for (long i = 0; i < n; i++) {
      if (lua_geti(L, -1, i + 1) != LUA_TNUMBER) return luaL_error(L, "series: %s[%d] is not a number", keys[c], (int)i + 1);
      cols[c][i] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
  }
  return 1;
}

/* --- tables --- */

static int table_tostring(lua_State *L) {
  TableHandle *h = check_table(L, 1);
  lua_pushfstring(L, "ferro.Table%s%s%s: %d columns, %d rows", h->path[0] ? " '" : "", h->path, h->path[0] ? "'" : "",
                  h->t.ncol, (int)h->t.nrow);
  return 1;
}

static int table_names(lua_State *L) {   // r:names() -> { "time", "s", ... }, { "s", "m", ... } (units)
  TableHandle *h = check_table(L, 1);
  lua_createtable(L, h->t.ncol, 0);
  lua_createtable(L, h->t.ncol, 0);
  for (int j = 0; j < h->t.ncol; j++) {
    lua_pushstring(L, h->t.name[j]); lua_rawseti(L, -3, j + 1);
    lua_pushstring(L, h->t.unit[j]); lua_rawseti(L, -2, j + 1);
  }
  return 2;
}

static int table_rows(lua_State *L) {
  lua_pushinteger(L, check_table(L, 1)->t.nrow);
  return 1;
}

static int table_path(lua_State *L) {
  lua_pushstring(L, check_table(L, 1)->path);
  return 1;
}

/* r:series(name) -> the column as a series; an error listing the columns when there is none */
static int table_series(lua_State *L) {
  TableHandle *h = check_table(L, 1);
  const char *name = luaL_checkstring(L, 2);
  int col = fe_tableFind(&h->t, name);
  if (col < 0) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int j = 0; j < h->t.ncol && j < 40; j++) {
      if (j) luaL_addstring(&b, ", ");
      luaL_addstring(&b, h->t.name[j]);
    }
    if (h->t.ncol > 40) luaL_addstring(&b, ", ...");
    luaL_pushresult(&b);
    return luaL_error(L, "series: no channel '%s' in %s (it has: %s)", name, h->path[0] ? h->path : "the table",
                      lua_tostring(L, -1));
  }
  push_series(L, 1, col, 0, h->t.nrow);
  return 1;
}

/* r:write(path, { names }) -> the chosen columns (all when nil) to a CSV file */
static int table_write(lua_State *L) {
  TableHandle *h = check_table(L, 1);
  const char *path = luaL_checkstring(L, 2);
  int n = lua_istable(L, 3) ? (int)luaL_len(L, 3) : h->t.ncol;
  int *cols = lua_newuserdatauv(L, sizeof(int) * (size_t)(n + 1), 0);
  for (int k = 0; k < n; k++) {
    if (!lua_istable(L, 3)) { cols[k] = k; continue; }
    lua_geti(L, 3, k + 1);
    const char *name = lua_tostring(L, -1);
    cols[k] = name ? fe_tableFind(&h->t, name) : -1;
    if (cols[k] < 0) return luaL_error(L, "write: no channel '%s' in the table", name ? name : "?");
    lua_pop(L, 1);
  }
  char err[FE_ERRLEN];
  if (fe_tableWrite(&h->t, path, cols, n, 0, h->t.nrow, err, sizeof err) != FE_OK) return luaL_error(L, "%s", err);
  return 0;
}

/* --- series: access --- */

static int push_array(lua_State *L, const double *x, long n) {
  lua_createtable(L, (int)n, 0);
  for (long i = 0; i < n; i++) { lua_pushnumber(L, x[i]); lua_rawseti(L, -2, i + 1); }
  return 1;
}

static int series_values(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  return push_array(L, values(s), s->n);
}

static int series_times(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  if (!times(s)) return luaL_error(L, "series '%s' has no time column", sname(s));
  return push_array(L, times(s), s->n);
}

static int series_distances(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  if (!dists(s)) return luaL_error(L, "series '%s' has no distance column 's'", sname(s));
  return push_array(L, dists(s), s->n);
}

/* s:raw() -> light userdata of the first value (doubles, contiguous), count: for C consumers, valid
   while s is alive */
static int series_raw(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  lua_pushlightuserdata(L, (void *)values(s));
  lua_pushinteger(L, s->n);
  return 2;
}

static int series_len(lua_State *L) {
  lua_pushinteger(L, check_series(L, 1)->n);
  return 1;
}

/* s[i] (1-based value), s.name, s.unit, s.n, then the methods */
static int series_index(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  if (lua_type(L, 2) == LUA_TNUMBER) {
    lua_Integer i = luaL_checkinteger(L, 2);
    if (i < 1 || i > s->n) lua_pushnil(L); else lua_pushnumber(L, values(s)[i - 1]);
    return 1;
  }
  const char *k = luaL_checkstring(L, 2);
  if (!strcmp(k, "name")) { lua_pushstring(L, sname(s)); return 1; }
  if (!strcmp(k, "unit")) { lua_pushstring(L, s->t->unit[s->col]); return 1; }
  if (!strcmp(k, "n")) { lua_pushinteger(L, s->n); return 1; }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushvalue(L, 2);
  lua_rawget(L, -2);
  return 1;
}

static int series_tostring(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  feStats st;
  fe_seriesStats(values(s), s->n, &st);
  lua_pushfstring(L, "series '%s' [%s]: %d samples", sname(s), s->t->unit[s->col], (int)s->n);
  if (s->n && times(s)) lua_pushfstring(L, ", t %f to %f s", times(s)[0], times(s)[s->n - 1]);
  else lua_pushliteral(L, "");
  if (s->n && dists(s)) lua_pushfstring(L, ", s %f to %f m", dists(s)[0], dists(s)[s->n - 1]);
  else lua_pushliteral(L, "");
  lua_pushfstring(L, ", min %f, mean %f, max %f", st.min, st.mean, st.max);
  lua_concat(L, 4);
  return 1;
}

/* --- series: statistics --- */

static int series_stats(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  feStats st;
  fe_seriesStats(values(s), s->n, &st);
  lua_createtable(L, 0, 6);
  lua_pushinteger(L, st.n); lua_setfield(L, -2, "n");
  lua_pushnumber(L, st.min); lua_setfield(L, -2, "min");
  lua_pushnumber(L, st.max); lua_setfield(L, -2, "max");
  lua_pushnumber(L, st.mean); lua_setfield(L, -2, "mean");
  lua_pushnumber(L, st.rms); lua_setfield(L, -2, "rms");
  lua_pushnumber(L, st.std); lua_setfield(L, -2, "std");
  return 1;
}

static int one_stat(lua_State *L, int which) {
  SeriesHandle *s = check_series(L, 1);
  feStats st;
  fe_seriesStats(values(s), s->n, &st);
  const double v[5] = { st.min, st.max, st.mean, st.rms, st.std };
  lua_pushnumber(L, v[which]);
  return 1;
}
static int series_min(lua_State *L) { return one_stat(L, 0); }
static int series_max(lua_State *L) { return one_stat(L, 1); }
static int series_mean(lua_State *L) { return one_stat(L, 2); }
static int series_rms(lua_State *L) { return one_stat(L, 3); }
static int series_std(lua_State *L) { return one_stat(L, 4); }

/* s:percentile(p, ...) -> the p-th percentiles (0..100), one result per argument */
static int series_percentile(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  int np = lua_gettop(L) - 1;
  if (np < 1) return luaL_error(L, "percentile: give p in [0, 100]");
  double *scratch = lua_newuserdatauv(L, sizeof(double) * (size_t)(s->n + 1), 0);
  for (int k = 0; k < np; k++) {
    double p = luaL_checknumber(L, 2 + k);
    if (!(p >= 0 && p <= 100)) return luaL_error(L, "percentile: p must lie in [0, 100], got %f", p);
    lua_pushnumber(L, fe_seriesPercentile(values(s), s->n, p, scratch));
  }
  return np;
}

/* --- series: slicing --- */

static int slice_by(lua_State *L, const double *x, const char *what) {
  SeriesHandle *s = check_series(L, 1);
  double a = luaL_checknumber(L, 2), b = luaL_optnumber(L, 3, HUGE_VAL);
  if (!x) return luaL_error(L, "slice: series '%s' has no %s column", sname(s), what);
  if (!fe_seriesMonotone(x, s->n)) return luaL_error(L, "slice: the %s of series '%s' does not increase", what, sname(s));
  if (!(b >= a)) return luaL_error(L, "slice: the end %f is before the start %f", b, a);
  long i0 = fe_seriesLower(x, s->n, a), i1 = fe_seriesLower(x, s->n, b);
  while (i1 < s->n && x[i1] <= b) i1++;   // b itself included
  lua_getiuservalue(L, 1, 1);
  SeriesHandle *r = push_series(L, -1, s->col, s->i0 + i0, i1 - i0);
  r->tcol = s->tcol;
  r->scol = s->scol;
  return 1;
}
static int series_slice_time(lua_State *L) { return slice_by(L, times(check_series(L, 1)), "time"); }
static int series_slice_distance(lua_State *L) { return slice_by(L, dists(check_series(L, 1)), "distance"); }

/* --- series: arithmetic --- */

static int arith(lua_State *L, char op) {
  SeriesHandle *a = luaL_testudata(L, 1, SERIES_MT), *b = luaL_testudata(L, 2, SERIES_MT);
  const SeriesHandle *like = a ? a : b;
  if (a && b && a->n != b->n)
    return luaL_error(L, "series: '%s' has %d samples, '%s' %d (slice them to the same rows)", sname(a), (int)a->n, sname(b), (int)b->n);
  double ka = a ? 0 : luaL_checknumber(L, 1), kb = b ? 0 : luaL_checknumber(L, 2);
  if (op == 'u') { kb = 0; b = NULL; }
  char name[160];
  if (op == 'u') snprintf(name, sizeof name, "-%s", sname(a));
  else snprintf(name, sizeof name, "%s %c %s", a ? sname(a) : "k", op, b ? sname(b) : "k");
  const char *ua = a ? a->t->unit[a->col] : "", *ub = b ? b->t->unit[b->col] : "";
  const char *unit = (op == '+' || op == '-' || op == 'u') ? like->t->unit[like->col] :
                     (a && b) ? lua_pushfstring(L, op == '*' ? "%s %s" : "%s/%s", ua, ub) : like->t->unit[like->col];
  if (a && b && op == '/' && !strcmp(ua, ub)) unit = "-";
  double *v = push_like(L, like, name, unit);
  const double *x = a ? values(a) : NULL, *y = b ? values(b) : NULL;
  for (long i = 0; i < like->n; i++) {
    double p = x ? x[i] : ka, q = y ? y[i] : kb;
    v[i] = op == '+' ? p + q : op == '-' ? p - q : op == '*' ? p * q : op == '/' ? p / q : -p;
  }
  return 1;
}
static int series_add(lua_State *L) { return arith(L, '+'); }
static int series_sub(lua_State *L) { return arith(L, '-'); }
static int series_mul(lua_State *L) { return arith(L, '*'); }
static int series_div(lua_State *L) { return arith(L, '/'); }
static int series_unm(lua_State *L) { return arith(L, 'u'); }

static int series_abs(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  double *v = push_like(L, s, lua_pushfstring(L, "|%s|", sname(s)), s->t->unit[s->col]);
  for (long i = 0; i < s->n; i++) v[i] = fabs(values(s)[i]);
  return 1;
}

/* --- series: signal processing --- */

/* the sampling rate of abscissa x (time or distance): evenly spaced within 0.1 % or an error */
static double rate_of(lua_State *L, const SeriesHandle *s, const double *x, const char *what) {
  if (!x) luaL_error(L, "series '%s' has no %s column: give fs", sname(s), what);
  if (s->n < 2) luaL_error(L, "series '%s' has fewer than 2 samples", sname(s));
  double d = (x[s->n - 1] - x[0]) / (double)(s->n - 1);
  if (!(d > 0)) luaL_error(L, "series '%s': the %s does not increase", sname(s), what);
  for (long i = 1; i < s->n; i++)
    if (fabs(x[i] - x[i - 1] - d) > 1e-3 * d)
      luaL_error(L, "series '%s': the samples are not evenly spaced in %s (row %d: step %f, mean %f); resample first or give fs",
                 sname(s), what, (int)i + 1, x[i] - x[i - 1], d);
  return 1 / d;
}

static double sampling_rate(lua_State *L, const SeriesHandle *s, int opts) {
  double fs = opts ? fe_luaNumber(L, opts, "fs", 0, "filter") : 0;
  return fs > 0 ? fs : rate_of(L, s, times(s), "time");
}

/* applies flt to s (zero_phase: forwards-backwards) into a new series named name */
static int push_filtered(lua_State *L, const SeriesHandle *s, const feFilter *flt, int zero_phase, const char *name) {
  double *v = push_like(L, s, name, s->t->unit[s->col]);
  if (zero_phase) {
    double *scratch = lua_newuserdatauv(L, sizeof(double) * (size_t)(s->n + 2 * fe_filterPad(flt, s->n) + 1), 0);
    fe_filterZeroPhase(flt, values(s), v, s->n, 0, scratch);
    lua_pop(L, 1);
  } else fe_filterApplyFrom(flt, values(s), v, s->n);
  return 1;
}

/* s:filter{ kind = "lowpass"|"highpass"|"bandpass", f = Hz | { f1, f2 }, order = 4, zero_phase, fs } */
static int series_filter(lua_State *L) {
  static const char *const kinds[] = { "lowpass", "highpass", "bandpass", NULL };
  SeriesHandle *s = check_series(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  int kind = fe_luaOption(L, 2, "kind", -1, kinds, "filter");
  double f[2] = { 0, 0 };
  if (kind == FE_BANDPASS) fe_luaVector(L, 2, "f", f, 2, "filter");
  else f[0] = fe_luaNumber(L, 2, "f", 0, "filter");
  int order = fe_luaInteger(L, 2, "order", 4, "filter");
  feFilter flt;
  char err[FE_ERRLEN];
  if (fe_butter(&flt, (feFilterKind)kind, order, f[0], f[1], sampling_rate(L, s, 2), err, sizeof err) != FE_OK)
    return luaL_error(L, "%s (series '%s')", err, sname(s));
  return push_filtered(L, s, &flt, fe_luaFlag(L, 2, "zero_phase"), lua_pushfstring(L, "%s (%s)", sname(s), kinds[kind]));
}

/* s:weight(name, { fs }) -> the series through a comfort weighting (Wb, Wc, Wd, Wk, Wb_iso, Bz, By) */
static int series_weight(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  const char *w = luaL_checkstring(L, 2);
  int k = 0;
  while (fe_weight_names[k] && strcmp(fe_weight_names[k], w)) k++;
  if (!fe_weight_names[k]) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int i = 0; fe_weight_names[i]; i++) {
      if (i) luaL_addstring(&b, ", ");
      luaL_addstring(&b, fe_weight_names[i]);
    }
    luaL_pushresult(&b);
    return luaL_error(L, "weight: unknown weighting '%s' (one of %s)", w, lua_tostring(L, -1));
  }
  feFilter flt;
  char err[FE_ERRLEN];
  if (fe_weightFilter(&flt, (feWeight)k, sampling_rate(L, s, lua_istable(L, 3) ? 3 : 0), err, sizeof err) != FE_OK)
    return luaL_error(L, "%s", err);
  return push_filtered(L, s, &flt, 0, lua_pushfstring(L, "%s (%s)", sname(s), w));
}

/* s:resample(ds) -> the series at every ds metres of distance (time interpolated as well) */
static int series_resample(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  double ds = luaL_checknumber(L, 2);
  if (!dists(s)) return luaL_error(L, "resample: series '%s' has no distance column 's'", sname(s));
  if (!(ds > 0) || !isfinite(ds)) return luaL_error(L, "resample: the spacing must be > 0 m, got %f", ds);
  if (s->n < 2) return luaL_error(L, "resample: series '%s' has fewer than 2 samples", sname(s));
  const double *x = dists(s);
  long m = (long)floor((x[s->n - 1] - x[0]) / ds + 1e-9) + 1;
  double dummy, *t = times(s) ? &dummy : NULL, *sd = &dummy, *v;
  push_derived(L, m, &t, &sd, &v, sname(s), s->t->unit[s->col]);
  char err[FE_ERRLEN];
  if (fe_resample(x, values(s), s->n, x[0], ds, m, v, err, sizeof err) != FE_OK ||
      (t && fe_resample(x, times(s), s->n, x[0], ds, m, t, err, sizeof err) != FE_OK))
    return luaL_error(L, "%s (series '%s')", err, sname(s));
  for (long k = 0; k < m; k++) sd[k] = x[0] + (double)k * ds;
  return 1;
}

/* s:sliding{ window = 2, step = 0.5, rms = false, over = "distance" | "time" } -> a series of
   the window means (or rms) at the windows' centres */
static int series_sliding(lua_State *L) {
  static const char *const over[] = { "distance", "time", NULL };
  SeriesHandle *s = check_series(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  double L_ = fe_luaNumber(L, 2, "window", 2, "sliding"), step = fe_luaNumber(L, 2, "step", 0.5, "sliding");
  int by_time = fe_luaOption(L, 2, "over", 0, over, "sliding"), rms = fe_luaFlag(L, 2, "rms");
  const double *x = by_time ? times(s) : dists(s);
  if (!x) return luaL_error(L, "sliding: series '%s' has no %s column", sname(s), over[by_time]);
  long m = fe_slidingCount(x, s->n, L_, step);
  double dummy, *t = &dummy, *sd = by_time ? NULL : &dummy, *v;
  push_derived(L, m, &t, &sd, &v, lua_pushfstring(L, "%s (%s %f %s)", sname(s), rms ? "sliding rms" : "sliding mean", L_, by_time ? "s" : "m"),
               s->t->unit[s->col]);
  char err[FE_ERRLEN];
  double *centre = by_time ? t : sd;
  if (fe_sliding(x, values(s), s->n, L_, step, rms, centre, v, err, sizeof err) != FE_OK)
    return luaL_error(L, "%s (series '%s')", err, sname(s));
  if (!by_time) {   // the time at each centre (NaN where the distance does not increase strictly)
    for (long k = 0; k < m; k++) t[k] = (double)NAN;
    if (times(s) && m > 0) fe_resample(x, times(s), s->n, centre[0], step, m, t, err, sizeof err);
  }
  return 1;
}

static long pow2_below(long n) { long p = 1; while (p * 2 <= n) p *= 2; return p; }

/* s:psd{ nseg = 256, overlap = 0.5, window = "hann"|"boxcar", detrend = true, over = "time"|"distance", fs }
   -> { f = {...}, psd = {...}, unit, fs, nseg }: Welch's one-sided density (f in Hz, or 1/m over distance) */
static int series_psd(lua_State *L) {
  static const char *const wins[] = { "hann", "boxcar", NULL }, *const over[] = { "time", "distance", NULL };
  SeriesHandle *s = check_series(L, 1);
  if (lua_isnoneornil(L, 2)) { lua_settop(L, 1); lua_newtable(L); }
  luaL_checktype(L, 2, LUA_TTABLE);
  long nseg = fe_luaInteger(L, 2, "nseg", (int)(s->n >= 256 ? 256 : pow2_below(s->n)), "psd");
  double overlap = fe_luaNumber(L, 2, "overlap", 0.5, "psd");
  int win = fe_luaOption(L, 2, "window", 0, wins, "psd"), by_dist = fe_luaOption(L, 2, "over", 0, over, "psd");
  lua_getfield(L, 2, "detrend");
  int detrend = lua_isnil(L, -1) ? 1 : lua_toboolean(L, -1);
  lua_pop(L, 1);
  double fs = fe_luaNumber(L, 2, "fs", 0, "psd");
  if (!(fs > 0)) fs = by_dist ? rate_of(L, s, dists(s), "distance") : rate_of(L, s, times(s), "time");
  if (nseg < 2 || nseg > s->n) return luaL_error(L, "psd: field 'nseg' must lie in [2, %d] (the samples), got %d", (int)s->n, (int)nseg);
  long nf = nseg / 2 + 1;
  double *psd = lua_newuserdatauv(L, sizeof(double) * (size_t)nf, 0);
  double *scratch = lua_newuserdatauv(L, sizeof(double) * (size_t)(4 * nseg), 0);
  char err[FE_ERRLEN];
  if (fe_welch(values(s), s->n, fs, nseg, overlap, (feWindow)win, detrend, psd, scratch, err, sizeof err) != FE_OK)
    return luaL_error(L, "%s (series '%s')", err, sname(s));
  lua_createtable(L, 0, 5);
  lua_createtable(L, (int)nf, 0);
  for (long k = 0; k < nf; k++) { lua_pushnumber(L, (double)k * fs / (double)nseg); lua_rawseti(L, -2, k + 1); }
  lua_setfield(L, -2, "f");
  push_array(L, psd, nf);
  lua_setfield(L, -2, "psd");
  lua_pushfstring(L, "(%s)^2/%s", s->t->unit[s->col], by_dist ? "(1/m)" : "Hz");
  lua_setfield(L, -2, "unit");
  lua_pushnumber(L, fs); lua_setfield(L, -2, "fs");
  lua_pushinteger(L, nseg); lua_setfield(L, -2, "nseg");
  return 1;
}

/* s:write(path): time, s (those it has) and the value as CSV */
static int series_write(lua_State *L) {
  SeriesHandle *s = check_series(L, 1);
  const char *path = luaL_checkstring(L, 2);
  int cols[3], n = 0;
  if (s->tcol >= 0) cols[n++] = s->tcol;
  if (s->scol >= 0) cols[n++] = s->scol;
  cols[n++] = s->col;
  char err[FE_ERRLEN];
  if (fe_tableWrite(s->t, path, cols, n, s->i0, s->i0 + s->n, err, sizeof err) != FE_OK) return luaL_error(L, "%s", err);
  return 0;
}

/* core.tgamma(Fx, xi, Fy, eta) -> series |Fx xi| + |Fy eta| (four series of the same rows) */
static int l_tgamma(lua_State *L) {
  SeriesHandle *s[4];
  for (int k = 0; k < 4; k++) {
    s[k] = check_series(L, k + 1);
    if (s[k]->n != s[0]->n) return luaL_error(L, "tgamma: the four series must have the same rows");
  }
  double *v = push_like(L, s[0], "Tgamma", "N");
  fe_tgamma(values(s[0]), values(s[1]), values(s[2]), values(s[3]), s[0]->n, v);
  return 1;
}

/* core.rcf(series of T gamma, "rail"|"wheel") -> series of the damage per axle pass */
static int l_rcf(lua_State *L) {
  static const char *const kinds[] = { "rail", "wheel", NULL };
  SeriesHandle *s = check_series(L, 1);
  int kind = luaL_checkoption(L, 2, "rail", kinds);
  feRcf r;
  if (kind == 0) fe_rcfRail(&r); else fe_rcfWheel(&r);
  double *v = push_like(L, s, "RCF damage", "-");
  for (long i = 0; i < s->n; i++) v[i] = fe_rcfDamage(&r, values(s)[i]);
  return 1;
}

/* core.nadal(angle, mu), core.prudhomme(Q0, alpha), core.nmv(ax, ay, az), core.nvd(ax50, ay50, az50,
   ay95), core.nva(az95, ayA95, azA95, axD95), core.sperling(rms): the formulas of assess.h */
static int l_nadal(lua_State *L) { lua_pushnumber(L, fe_nadal(luaL_checknumber(L, 1), luaL_checknumber(L, 2))); return 1; }
static int l_prudhomme(lua_State *L) { lua_pushnumber(L, fe_prudhomme(luaL_checknumber(L, 1), luaL_optnumber(L, 2, 1))); return 1; }
static int l_nmv(lua_State *L) {
  lua_pushnumber(L, fe_nmv(luaL_checknumber(L, 1), luaL_checknumber(L, 2), luaL_checknumber(L, 3)));
  return 1;
}
static int l_nvd(lua_State *L) {
  lua_pushnumber(L, fe_nvd(luaL_checknumber(L, 1), luaL_checknumber(L, 2), luaL_checknumber(L, 3), luaL_checknumber(L, 4)));
  return 1;
}
static int l_nva(lua_State *L) {
  lua_pushnumber(L, fe_nva(luaL_checknumber(L, 1), luaL_checknumber(L, 2), luaL_checknumber(L, 3), luaL_checknumber(L, 4)));
  return 1;
}
static int l_sperling(lua_State *L) { lua_pushnumber(L, fe_sperling(luaL_checknumber(L, 1))); return 1; }

/* core.weight_gain(name, f) -> |W(j 2 pi f)| of the analog weighting */
static int l_weight_gain(lua_State *L) {
  int k = luaL_checkoption(L, 1, NULL, fe_weight_names);
  lua_pushnumber(L, cabs(fe_weightResponse((feWeight)k, luaL_checknumber(L, 2))));
  return 1;
}

void fe_luaSeriesRegister(lua_State *L) {
  static const luaL_Reg table_methods[] = {
    { "names", table_names }, { "rows", table_rows }, { "path", table_path }, { "series", table_series },
    { "write", table_write }, { NULL, NULL } };
  fe_luaNewclass(L, TABLE_MT, table_methods, table_gc, table_tostring);
  static const luaL_Reg series_methods[] = {
    { "values", series_values }, { "times", series_times }, { "distances", series_distances }, { "raw", series_raw },
    { "stats", series_stats }, { "min", series_min }, { "max", series_max }, { "mean", series_mean },
    { "rms", series_rms }, { "std", series_std }, { "percentile", series_percentile },
    { "slice_time", series_slice_time }, { "slice_distance", series_slice_distance }, { "abs", series_abs },
    { "filter", series_filter }, { "weight", series_weight }, { "resample", series_resample },
    { "sliding", series_sliding }, { "psd", series_psd }, { "write", series_write }, { NULL, NULL } };
  static const luaL_Reg series_meta[] = {
    { "__len", series_len }, { "__tostring", series_tostring }, { "__add", series_add }, { "__sub", series_sub },
    { "__mul", series_mul }, { "__div", series_div }, { "__unm", series_unm }, { NULL, NULL } };
  luaL_newmetatable(L, SERIES_MT);
  luaL_setfuncs(L, series_meta, 0);
  luaL_newlib(L, series_methods);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "methods");               // the method table, for Lua-side additions
  lua_pushcclosure(L, series_index, 1);
  lua_setfield(L, -2, "__index");
  lua_getfield(L, -1, "methods");
  lua_setfield(L, -3, "series_methods");        // core.series_methods
  lua_pop(L, 1);
  static const luaL_Reg funcs[] = {
    { "read", l_read }, { "series", l_series }, { "tgamma", l_tgamma }, { "rcf", l_rcf }, { "nadal", l_nadal },
    { "prudhomme", l_prudhomme }, { "nmv", l_nmv }, { "nvd", l_nvd }, { "nva", l_nva }, { "sperling", l_sperling }, { "weight_gain", l_weight_gain },
    { NULL, NULL } };
  luaL_setfuncs(L, funcs, 0);
  fe_luaPushnames(L, fe_weight_names);
  lua_setfield(L, -2, "weightings");           // core.weightings: the names s:weight takes
}
