/* Lua binding of wheel-rail contact set-ups ("ferro.Contact", see lua_contact.h): reads the options
   into an feContact, which fe_contactCheck validates; exports the registries and the defaults. The
   numerics are in contact*.c and creep*.c. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <string.h>

#include "contact_param.h"
#include "contact_solve.h"
#include "lua_contact.h"
#include "lua_contact_table.h"
#include "lua_geometry.h"
#include "lua_util.h"

#define CONTACT_MT "ferro.Contact"

typedef struct {
  feContact c;
  int valid;
  const feWheelRail **geo;  // carved after the struct
  feCone *cone;
} ContactHandle;

/* core.contact_setup{ model = "multi-hertz"|"cone", creep = "polach", mu, E, nu, k_serial,
   c_normal, vmin, jerk_tol, max_substeps, wheelsets = { geometry handle | cone table, ... } } */
static int l_contact_setup(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_getfield(L, 1, "wheelsets");
  luaL_checktype(L, -1, LUA_TTABLE);
  int n = (int)luaL_len(L, -1);
  lua_pop(L, 1);
  lua_getfield(L, 1, "rail_changes");
  int nch = lua_istable(L, -1) ? (int)luaL_len(L, -1) : 0;
  lua_pop(L, 1);
  size_t bytes = sizeof(ContactHandle) + (size_t)(n + 1) * (2 * sizeof(void *) + sizeof(feCone)) +
                 (size_t)nch * (2 * sizeof(double) + (size_t)n * sizeof(void *));
  ContactHandle *h = lua_newuserdatauv(L, bytes, 1);
  memset(h, 0, bytes);
  luaL_setmetatable(L, CONTACT_MT);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);       // keeps the geometries alive
  h->geo = (const feWheelRail **)(void *)(h + 1);
  h->cone = (feCone *)(void *)(h->geo + n + 1);
  double *change_s = (double *)(void *)(h->cone + n + 1);
  const feWheelRail **change_geo = (const feWheelRail **)(void *)(change_s + 2 * nch);
  const struct feContactTable **tables = (const struct feContactTable **)(void *)(change_geo + (size_t)nch * n);
  feContact *c = &h->c;
  fe_contactDefaults(c);
  const char *where = "contact";
  c->kind = fe_luaOption(L, 1, "model", c->kind, fe_contact_model_names, where);
  c->law = fe_luaOption(L, 1, "creep", c->law, fe_creep_law_names, where);
  c->fastsim_flex = fe_luaOption(L, 1, "fastsim_flex", c->fastsim_flex, fe_fastsim_flex_names, where);
  c->mu = fe_luaNumber(L, 1, "mu", c->mu, where);
  c->E = fe_luaNumber(L, 1, "E", c->E, where);
  c->nu = fe_luaNumber(L, 1, "nu", c->nu, where);
  c->k_serial = fe_luaNumber(L, 1, "k_serial", c->k_serial, where);
  c->c_normal = fe_luaNumber(L, 1, "c_normal", c->c_normal, where);
  c->vmin = fe_luaNumber(L, 1, "vmin", c->vmin, where);
  c->jerk_tol = fe_luaNumber(L, 1, "jerk_tol", c->jerk_tol, where);
  c->max_substeps = fe_luaInteger(L, 1, "max_substeps", c->max_substeps, where);
  c->fastsim_n = fe_luaInteger(L, 1, "fastsim_grid", c->fastsim_n, where);
  c->implicit_speed = fe_luaNumber(L, 1, "implicit_speed", c->implicit_speed, where);
  c->sigma_max = fe_luaNumber(L, 1, "sigma_max", c->sigma_max, where);
  lua_getfield(L, 1, "implicit");
  c->explicit_only = lua_isboolean(L, -1) && !lua_toboolean(L, -1);
  lua_pop(L, 1);
  const char *factors[3] = { "f11", "f22", "f23" };   // creep coefficient factors, shear modulus, spin
  for (int i = 0; i < 3; i++) c->creep_factor[i] = fe_luaNumber(L, 1, factors[i], 1, where);
  c->G_creep = fe_luaNumber(L, 1, "G", 0, where);
  lua_getfield(L, 1, "spin_moment");
  c->no_spin_moment = lua_isboolean(L, -1) && !lua_toboolean(L, -1);
  lua_pop(L, 1);
  lua_getfield(L, 1, "wheelsets");
  for (int w = 0; w < n; w++) {
    lua_geti(L, -1, w + 1);
    h->geo[w] = fe_luaTogeometry(L, -1);
    tables[w] = fe_luaTocontacttable(L, -1);   // a pre-computed contact table
    if (!h->geo[w] && !tables[w] && lua_istable(L, -1)) {   // a cone: the defaults of fe_coneDefaults where absent
      int t = lua_gettop(L);
      feCone *cn = &h->cone[w];
      fe_coneDefaults(cn);
      const char *keys[] = { "conicity", "b0", "k_vertical", "flange_gap", "k_flange", "N_ref", "a_ref", "b_ref" };
      double *dst[] = { &cn->conicity, &cn->b0, &cn->k_vertical, &cn->flange_gap, &cn->k_flange, &cn->N_ref,
                        &cn->a_ref, &cn->b_ref };
      for (int k = 0; k < 8; k++) *dst[k] = fe_luaNumber(L, t, keys[k], *dst[k], "contact: cone");
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  c->nwheelset = n;
  c->geo = h->geo;
  c->cone = h->cone;
  c->table = tables;
  for (int i = 0; i < nch; i++) {   // rail_changes[i] = { s0, s1, wheelsets = { geometry ... } }
    lua_getfield(L, 1, "rail_changes");
    lua_geti(L, -1, i + 1);
    int t = lua_gettop(L);
    change_s[i] = fe_luaNumber(L, t, "s0", 0, "contact: rail change");
    change_s[nch + i] = fe_luaNumber(L, t, "s1", 0, "contact: rail change");
    lua_getfield(L, t, "wheelsets");
    for (int w = 0; w < n; w++) {
      lua_geti(L, -1, w + 1);
      change_geo[i * n + w] = fe_luaTogeometry(L, -1);   // NULL: fe_contactCheck names it
      lua_pop(L, 1);
    }
    lua_pop(L, 3);
  }
  lua_getfield(L, 1, "rail_support");        // { m = {3}, k = {3}, c = {3}, h = }
  if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    feRailSupport *r = &c->rail;
    fe_luaVector(L, t, "m", r->m, 3, "contact: rail_support");
    fe_luaVector(L, t, "k", r->k, 3, "contact: rail_support");
    fe_luaVector(L, t, "c", r->c, 3, "contact: rail_support");
    r->h = fe_luaNumber(L, t, "h", 0.15, "contact: rail_support");
    r->on = 1;
  }
  lua_pop(L, 1);
  c->nchange = nch;
  c->change_s0 = change_s;
  c->change_s1 = change_s + nch;
  c->change_geo = change_geo;
  char err[FE_ERRLEN];
  if (fe_contactCheck(c, err, sizeof(err)) != FE_OK) return luaL_error(L, "contact: %s", err);
  fe_contactPrepare(c);
  h->valid = 1;
  return 1;
}

static int contact_tostring(lua_State *L) {
  ContactHandle *h = luaL_checkudata(L, 1, CONTACT_MT);
  lua_pushfstring(L, "ferro.Contact (%s, %s, %d wheelsets)", fe_contact_model_names[h->c.kind],
                  fe_creep_law_names[h->c.law], h->c.nwheelset);
  return 1;
}

const feContact *fe_luaCheckcontact(lua_State *L, int i) {
  ContactHandle *h = luaL_checkudata(L, i, CONTACT_MT);
  if (!h->valid) luaL_error(L, "the contact set-up is not valid");
  return &h->c;
}

static void push_patch(lua_State *L, const fePatch *p) {
  lua_createtable(L, 0, 16);
  double v[] = { p->N, p->a, p->b, p->p0, p->delta, p->u_rail, p->s_wheel, p->r, p->xi, p->eta,
                 p->spin, p->Fx, p->Fy, p->Mz, M_PI * p->a * p->b };
  const char *k[] = { "N", "a", "b", "p0", "delta", "u_rail", "s_wheel", "r", "xi", "eta", "spin",
                      "Fx", "Fy", "Mz", "area" };
  for (int i = 0; i < (int)(sizeof(v) / sizeof(v[0])); i++) { lua_pushnumber(L, v[i]); lua_setfield(L, -2, k[i]); }
}

/* the strips of semi-Hertzian patch k: { { u_rail, s_wheel, y, width, a, p, d, adhesion }, ... } */
static void push_strips(lua_State *L, const feStripsWheel *sw, int k) {
  const feStripPatch *q = &sw->n.patch_[k];
  lua_createtable(L, q->j1 - q->j0, 0);
  for (int j = q->j0; j < q->j1; j++) {
    double sigma = sw->n.sigma, p = sigma > 0 && sw->n.p[j] > sigma ? sigma : sw->n.p[j];
    double v[] = { sw->s.u[j], sw->s.s[j], sw->s.y[j] - q->yc, sw->s.w[j], sw->n.a[j], p, sw->n.d[j], sw->adh[j] };
    const char *key[] = { "u_rail", "s_wheel", "y", "width", "a", "p", "d", "adhesion" };
    lua_createtable(L, 0, 8);
    for (int i = 0; i < 8; i++) { lua_pushnumber(L, v[i]); lua_setfield(L, -2, key[i]); }
    lua_rawseti(L, -2, j - q->j0 + 1);
  }
}

static void push_wheel(lua_State *L, const feWheelResult *r, const feStripsWheel *sw) {
  lua_createtable(L, r->npatch, FE_WOUT + 1);
  for (int i = 0, k = 0; i < r->npatch; i++) {
    push_patch(L, &r->patch[i]);
    while (sw && k < sw->n.npatch && !(sw->n.patch_[k].N > 0 && sw->n.patch_[k].b > 0)) k++;
    if (sw && k < sw->n.npatch) {   // the strips' own area, not the equivalent ellipse's
      lua_pushnumber(L, sw->n.patch_[k].area);
      lua_setfield(L, -2, "area");
      push_strips(L, sw, k++);
      lua_setfield(L, -2, "strips");
    }
    lua_rawseti(L, -2, i + 1);
  }
  for (int k = 0; k < FE_WOUT; k++) { lua_pushnumber(L, r->out[k]); lua_setfield(L, -2, fe_wheel_out_names[k]); }
  lua_createtable(L, 6, 0);
  for (int k = 0; k < 6; k++) { lua_pushnumber(L, r->force[k]); lua_rawseti(L, -2, k + 1); }
  lua_setfield(L, -2, "force");
}

/* contact:solve(w, { y, yaw, load, speed, r0, roll, omega, wheel = "left"|"right" })
   -> { z, phi, omega, iterations, left = {...}, right = {...} } */
static int contact_solve(lua_State *L) {
  const feContact *c = fe_luaCheckcontact(L, 1);
  lua_Integer wi = luaL_checkinteger(L, 2);   // range-checked before the conversion to int
  luaL_argcheck(L, wi >= 1 && wi <= c->nwheelset, 2, "wheelset index");
  int w = (int)wi - 1;
  luaL_checktype(L, 3, LUA_TTABLE);
  feSolveSpec s = { fe_luaNumber(L, 3, "y", 0, "solve"), fe_luaNumber(L, 3, "yaw", 0, "solve"), fe_luaNumber(L, 3, "load", 0, "solve"),
                    fe_luaNumber(L, 3, "speed", 0, "solve"), fe_luaNumber(L, 3, "r0", 0.46, "solve"), 0, 0, 0, 0, FE_LEFT };
  lua_getfield(L, 3, "roll");
  if (!lua_isnil(L, -1)) { s.fix_roll = 1; s.roll = luaL_checknumber(L, -1); }
  lua_getfield(L, 3, "omega");
  if (!lua_isnil(L, -1)) { s.fix_omega = 1; s.omega = luaL_checknumber(L, -1); }
  lua_getfield(L, 3, "wheel");               // the wheel balanced when the roll is prescribed
  if (!lua_isnil(L, -1)) {
    static const char *const wheels[] = { "left", "right", NULL };
    s.wheel = fe_luaOption(L, 3, "wheel", -1, wheels, "solve") ? FE_RIGHT : FE_LEFT;
  }
  lua_pop(L, 3);
  feSolveResult *r = lua_newuserdatauv(L, sizeof(feSolveResult), 0);
  char err[FE_ERRLEN];
  if (fe_contactSolve(c, w, &s, r, err, sizeof(err)) != 0) return luaL_error(L, "%s", err);
  lua_createtable(L, 0, 6);
  lua_pushnumber(L, r->z); lua_setfield(L, -2, "z");
  lua_pushnumber(L, r->phi); lua_setfield(L, -2, "phi");
  lua_pushnumber(L, r->omega); lua_setfield(L, -2, "omega");
  lua_pushinteger(L, r->iterations); lua_setfield(L, -2, "iterations");
  feStripsWheel *sw = NULL;
  if (c->kind == FE_CONTACT_SEMIHERTZ) {   // the solved state again, keeping the strips
    sw = lua_newuserdatauv(L, 2 * sizeof(feStripsWheel), 0);
    double q[6] = { 0, s.y, r->z, r->phi, 0, s.yaw }, v[6] = { 0, 0, 0, 0, r->omega - s.V / s.r0, 0 };
    feWheelsetKin k = { .q = q, .v = v, .V = s.V, .r0 = s.r0 };
    for (int side = 0; side < 2; side++) fe_contactWheelStrips(c, w, side, &k, &r->wheel[side], &sw[side]);
    lua_insert(L, -2);
  }
  push_wheel(L, &r->wheel[0], sw); lua_setfield(L, -2, "left");
  push_wheel(L, &r->wheel[1], sw ? sw + 1 : NULL); lua_setfield(L, -2, "right");
  return 1;
}


/* core.hertz(A, B, E, nu, N) -> a, b, p0, approach: the exact Hertz solution for two steel-like
   bodies of the same E and nu */
static int l_hertz(lua_State *L) {
  double A = luaL_checknumber(L, 1), B = luaL_checknumber(L, 2), E = luaL_checknumber(L, 3);
  double nu = luaL_checknumber(L, 4), N = luaL_checknumber(L, 5);
  feHertz h;
  int rc = fe_hertzForce(A, B, fe_hertzEstar(E, nu, E, nu), N, &h);
  if (rc < 0) return luaL_error(L, "hertz: %s", fe_hertzStrerror(rc));
  lua_pushnumber(L, h.a);
  lua_pushnumber(L, h.b);
  lua_pushnumber(L, h.p0);
  lua_pushnumber(L, h.delta);
  return 4;
}

/* core.kalker(a_over_b, nu) -> C11, C22, C23, C33 (Kalker's linear-theory coefficients) */
static int l_kalker(lua_State *L) {
  feKalkerCoef k;
  if (fe_kalkerCoef(luaL_checknumber(L, 1), luaL_checknumber(L, 2), &k) != FE_CREEP_OK)
    return luaL_error(L, "kalker: a/b must be > 0 and 0 <= nu <= 0.5");
  lua_pushnumber(L, k.C11);
  lua_pushnumber(L, k.C22);
  lua_pushnumber(L, k.C23);
  lua_pushnumber(L, k.C33);
  return 4;
}

/* core.contact_defaults() -> the parameters of fe_contactDefaults by their option names, and
   cone = { the fields of fe_coneDefaults } */
static int l_contact_defaults(lua_State *L) {
  feContact c;
  fe_contactDefaults(&c);
  feCone cone;
  fe_coneDefaults(&cone);
  lua_createtable(L, 0, 14);
  lua_pushstring(L, fe_contact_model_names[c.kind]); lua_setfield(L, -2, "model");
  lua_pushstring(L, fe_creep_law_names[c.law]); lua_setfield(L, -2, "creep");
  lua_pushstring(L, fe_fastsim_flex_names[c.fastsim_flex]); lua_setfield(L, -2, "fastsim_flex");
  const char *keys[] = { "mu", "E", "nu", "k_serial", "c_normal", "vmin", "jerk_tol" };
  double v[] = { c.mu, c.E, c.nu, c.k_serial, c.c_normal, c.vmin, c.jerk_tol };
  for (int k = 0; k < 7; k++) { lua_pushnumber(L, v[k]); lua_setfield(L, -2, keys[k]); }
  lua_pushinteger(L, c.max_substeps); lua_setfield(L, -2, "max_substeps");
  lua_createtable(L, 0, 5);
  const char *ckeys[] = { "conicity", "b0", "k_vertical", "flange_gap", "k_flange" };
  double cv[] = { cone.conicity, cone.b0, cone.k_vertical, cone.flange_gap, cone.k_flange };
  for (int k = 0; k < 5; k++) { lua_pushnumber(L, cv[k]); lua_setfield(L, -2, ckeys[k]); }
  lua_setfield(L, -2, "cone");
  return 1;
}

void fe_luaContactRegister(lua_State *L) {
  static const luaL_Reg methods[] = { { "solve", contact_solve }, { NULL, NULL } };
  fe_luaNewclass(L, CONTACT_MT, methods, NULL, contact_tostring);
  static const luaL_Reg funcs[] = {
    { "contact_setup", l_contact_setup }, { "contact_defaults", l_contact_defaults },
    { "hertz", l_hertz }, { "kalker", l_kalker }, { NULL, NULL } };
  luaL_setfuncs(L, funcs, 0);
  fe_luaPushnames(L, fe_contact_model_names); lua_setfield(L, -2, "contact_models");
  fe_luaPushnames(L, fe_creep_law_names); lua_setfield(L, -2, "creep_laws");
  fe_luaPushnames(L, fe_fastsim_flex_names); lua_setfield(L, -2, "fastsim_flexes");
}
