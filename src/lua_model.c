/* Lua binding of models ("ferro.Model", see lua_model.h): reads the spec into feBodySpec and
   feConnSpec rows for fe_compile, and the X-macro views of the model's arrays. No numerics here. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "contact.h"
#include "equilibrate.h"
#include "lua_contact.h"
#include "lua_model.h"
#include "lua_util.h"

#define MODEL_MT "ferro.Model"

typedef struct {
  feModel m;
  int valid;              // 0 once freed (its arrays go with the last simulation that uses it)
  int nsim;               // open simulations using the model: it is not changed while any is
} ModelHandle;

/* ---------- reading the spec (lua_util.h readers) ---------- */

#define ANCHOR 5   // stack index of l_compile's table that keeps the names read alive until compiled

/* t[key] as a string (never a number converted in place), kept referenced by the ANCHOR table:
   a string handed out by an __index function has no other reference once popped */
static const char *name_field(lua_State *L, int t, const char *key, const char *where) {
  const char *s = fe_luaString(L, t, key, NULL, where);   // checks the type, raises naming the field
  lua_getfield(L, t, key);
  if (lua_type(L, -1) != LUA_TSTRING)
    luaL_error(L, "%s: field '%s' changed between two reads", where, key);
  s = lua_tostring(L, -1);
  lua_rawseti(L, ANCHOR, (lua_Integer)lua_rawlen(L, ANCHOR) + 1);
  return s;
}

/* a double to an int, range-checked first (a cast of 1e300 or NaN is undefined) */
static int to_int(lua_State *L, double v, const char *where, const char *key) {
  if (!(v >= -2e9 && v <= 2e9) || v != floor(v))
    luaL_error(L, "%s: field '%s' must be an integer, got %f", where, key, v);
  return (int)v;
}

static void read_body(lua_State *L, int t, int i, feBodySpec *b) {
  char where[64];
  snprintf(where, sizeof(where), "body %d", i);
  b->name = name_field(L, t, "name", where);
  snprintf(where, sizeof(where), "body %s", b->name);
  b->level = fe_luaInteger(L, t, "level", 0, where);
  b->parent = fe_luaInteger(L, t, "parent", -1, where);
  double ijk[3] = { 0, 0, 0 };
  fe_luaVector(L, t, "ijk", ijk, 3, where);
  for (int k = 0; k < 3; k++) b->ijk[k] = to_int(L, ijk[k], where, "ijk");
  b->mass = fe_luaNumber(L, t, "mass", 0, where);
  fe_luaVector(L, t, "inertia", b->inertia, 3, where);
  fe_luaVector(L, t, "pos", b->pos, 3, where);
  b->r0 = fe_luaNumber(L, t, "r0", 0, where);
}

static void read_conn(lua_State *L, int t, int i, feConnSpec *c) {
  char where[96];
  snprintf(where, sizeof(where), "connection %d", i + 1);
  c->name = name_field(L, t, "name", where);
  snprintf(where, sizeof(where), "connection %s", c->name);
  const char *type = name_field(L, t, "type", where);
  c->type = fe_connKind(type);
  if (c->type < 0) luaL_error(L, "%s: unknown connection type '%s'", where, type);
  c->a = fe_luaInteger(L, t, "a", -1, where);
  c->b = fe_luaInteger(L, t, "b", -1, where);
  c->load = fe_luaInteger(L, t, "load", -1, where);
  fe_luaVector(L, t, "at", c->at, 3, where);
  fe_luaVector(L, t, "par", c->par, FE_NPAR, where);
}

static void read_option(lua_State *L, int t, feOption *o) {
  fe_defaultOption(o);
  lua_getfield(L, t, "option");
  if (lua_istable(L, -1)) {
    int ot = lua_gettop(L);
    o->dt = fe_luaNumber(L, ot, "dt", o->dt, "option");
    o->gravity = fe_luaNumber(L, ot, "gravity", o->gravity, "option");
    o->max_disp = fe_luaNumber(L, ot, "max_disp", o->max_disp, "option");
    o->max_angle = fe_luaNumber(L, ot, "max_angle", o->max_angle, "option");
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
      fe_luaVector(L, et, eq[i].key, eq[i].data, eq[i].count, "equilibrium");
    }
  }
  lua_pop(L, 1);
}

static int array_length(lua_State *L, int t, const char *key) {
  lua_getfield(L, t, key);
  if (!lua_istable(L, -1)) luaL_error(L, "model spec: field '%s' must be a table", key);
  lua_Integer n = luaL_len(L, -1);
  lua_pop(L, 1);
  lua_Integer max = key[0] == 'b' ? FE_BODY_MAX + 1 : FE_CONN_MAX;
  if (n > max) luaL_error(L, "model spec: field '%s' has %I entries, at most %I", key, (LUAI_UACINT)n, (LUAI_UACINT)max);
  return (int)n;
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
  lua_newtable(L);                      // ANCHOR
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
  lua_pop(L, 3);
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
  if (h->valid && h->nsim == 0) fe_freeModel(&h->m);
  h->valid = 0;
  return 0;
}

void *fe_luaModelhandle(lua_State *L, int i) { return check_model(L, i); }

void fe_luaModeluse(void *handle, int delta) {
  ModelHandle *h = handle;
  h->nsim += delta;
  if (h->nsim == 0 && !h->valid) fe_freeModel(&h->m);   // freed meanwhile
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

/* model:array(name) -> a Lua table copy of a model array (X-macro field view), and its rows, cols */
static int model_array(lua_State *L) {
  ModelHandle *h = check_model(L, 1);
  const char *name = luaL_checkstring(L, 2);
  feModel *m = &h->m;
#define push_int(ptr, n) push_ints(L, ptr, n)
#define push_double(ptr, n) push_doubles(L, ptr, n)
#define push_char(ptr, n) lua_pushlstring(L, ptr, (size_t)(n))
#define X(type, fname, rows, cols, comment) \
  if (!strcmp(name, #fname)) { \
    push_##type(m->fname, m->rows * (cols)); \
    lua_pushinteger(L, m->rows); \
    lua_pushinteger(L, cols); \
    return 3; \
  }
  FE_MODEL_ARRAYS(X)
#undef X
#undef push_int
#undef push_double
#undef push_char
  return luaL_error(L, "model:array: no array named '%s'", name);
}

/* core.model_fields() -> { { name, type, rows, cols, comment, equilibrium }, ... } in table order:
   rows names the size (nbody, nconn, ...), cols the elements per row */
static int l_model_fields(lua_State *L) {
  lua_newtable(L);
  int i = 0;
#define FIELD(type, fname, rows, cols, comment, equil) \
  lua_createtable(L, 0, 6); \
  lua_pushliteral(L, #fname); lua_setfield(L, -2, "name"); \
  lua_pushliteral(L, #type); lua_setfield(L, -2, "type"); \
  lua_pushliteral(L, #rows); lua_setfield(L, -2, "rows"); \
  lua_pushinteger(L, cols); lua_setfield(L, -2, "cols"); \
  lua_pushliteral(L, comment); lua_setfield(L, -2, "comment"); \
  lua_pushboolean(L, equil); lua_setfield(L, -2, "equilibrium"); \
  lua_rawseti(L, -2, ++i);
#define X(type, fname, rows, cols, comment) FIELD(type, fname, rows, cols, comment, 0)
#define E(type, fname, rows, cols, comment) FIELD(type, fname, rows, cols, comment, 1)
  FE_MODEL_ARRAYS_MARKED(X, E)
#undef X
#undef E
#undef FIELD
  return 1;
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
    o.tau = fe_luaNumber(L, 2, "tau", o.tau, "equilibrate");
    o.tmax = fe_luaNumber(L, 2, "tmax", o.tmax, "equilibrate");
    o.dt = fe_luaNumber(L, 2, "dt", o.dt, "equilibrate");
    o.residual_tol = fe_luaNumber(L, 2, "tol", o.residual_tol, "equilibrate");
  }
  const struct feContact *contact = lua_isnoneornil(L, 3) ? NULL : fe_luaCheckcontact(L, 3);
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

/* core.conn_types() -> { name = { kind, nstate, in_equilibrium, doc, par = { name = { offset, count } } } }:
   the registry of conn.h, kind its feConnKind + 1 (the order of the list), offsets from 0 */
static int l_conn_types(lua_State *L) {
  lua_newtable(L);
  for (int i = 0; i < FE_CONN_NTYPE; i++) {
    const feConnType *t = &fe_conn_types[i];
    lua_createtable(L, 0, 5);
    lua_pushinteger(L, i + 1); lua_setfield(L, -2, "kind");
    lua_pushinteger(L, t->nstate); lua_setfield(L, -2, "nstate");
    lua_pushboolean(L, t->in_equilibrium); lua_setfield(L, -2, "in_equilibrium");
    lua_pushstring(L, t->doc); lua_setfield(L, -2, "doc");
    lua_newtable(L);
    for (const feConnPar *p = t->par; p->name; p++) {
      lua_createtable(L, 0, 2);
      lua_pushinteger(L, p->offset); lua_setfield(L, -2, "offset");
      lua_pushinteger(L, p->count); lua_setfield(L, -2, "count");
      lua_setfield(L, -2, p->name);
    }
    lua_setfield(L, -2, "par");
    lua_setfield(L, -2, t->name);
  }
  return 1;
}

feModel *fe_luaCheckmodel(lua_State *L, int i) {
  return &check_model(L, i)->m;
}

void fe_luaModelRegister(lua_State *L) {
  static const luaL_Reg model_methods[] = {
    { "array", model_array }, { "info", model_info }, { "equilibrate", model_equilibrate },
    { "equilibrium", model_equilibrium }, { "free", model_free }, { NULL, NULL }
  };
  fe_luaNewclass(L, MODEL_MT, model_methods, model_free, model_tostring);
  static const luaL_Reg funcs[] = {
    { "compile", l_compile }, { "conn_types", l_conn_types }, { "model_fields", l_model_fields }, { NULL, NULL }
  };
  luaL_setfuncs(L, funcs, 0);
  lua_pushinteger(L, FE_NPAR);
  lua_setfield(L, -2, "npar");
}
