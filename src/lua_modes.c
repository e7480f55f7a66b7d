/* fe_luaModes (see lua_modes.h): option reading and the conversion of the modes into Lua tables;
   the numerics are modes.c's and linearise.c's. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lua_modes.h"
#include "lua_util.h"
#include "modes.h"
#include "step.h"

#define LIST_SHARE 0.01   // DOFs and bodies listed from this share of a mode's kinetic energy
#define LIST_MAX 8        // at most this many DOFs listed per mode

static const char *const mode_fields[] = { "step", "dt_state", "fmin", "shapes", NULL };
static const char *const shape_options[] = { "all", "least", NULL };

typedef struct { double share; int i; } Rank;

static int by_share(const void *a, const void *b) {
  const Rank *x = a, *y = b;
  if (x->share != y->share) return x->share > y->share ? -1 : 1;
  return x->i - y->i;
}

/* mode k's DOFs (share, amplitude and phase relative to the first) and bodies, largest first */
static void push_shares(lua_State *L, const feModel *m, const feModes *md, int k, Rank *rank) {
  const double *share = md->share + (size_t)k * md->ndof;
  const double *sr = md->shape_re + (size_t)k * md->ndof, *si = md->shape_im + (size_t)k * md->ndof;
  for (int j = 0; j < md->ndof; j++) rank[j] = (Rank){ share[j], j };
  qsort(rank, (size_t)md->ndof, sizeof(Rank), by_share);
  lua_newtable(L);
  for (int r = 0; r < md->ndof && r < LIST_MAX && rank[r].share >= LIST_SHARE; r++) {
    int j = rank[r].i;
    lua_createtable(L, 0, 4);
    lua_pushfstring(L, "%s.%s", fe_bodyName(m, 1 + j / FE_NDOF), fe_dof_names[j % FE_NDOF]);
    lua_setfield(L, -2, "dof");
    lua_pushnumber(L, share[j]); lua_setfield(L, -2, "share");
    lua_pushnumber(L, hypot(sr[j], si[j])); lua_setfield(L, -2, "amplitude");
    lua_pushnumber(L, atan2(si[j], sr[j]) * 180 / M_PI); lua_setfield(L, -2, "phase");
    lua_rawseti(L, -2, r + 1);
  }
  lua_setfield(L, -2, "dofs");
  int nb = m->nbody - 1;
  for (int b = 0; b < nb; b++) {
    rank[b] = (Rank){ 0, b };
    for (int j = 0; j < FE_NDOF; j++) rank[b].share += share[FE_NDOF * b + j];
  }
  qsort(rank, (size_t)nb, sizeof(Rank), by_share);
  lua_newtable(L);
  for (int r = 0; r < nb && rank[r].share >= LIST_SHARE; r++) {
    lua_createtable(L, 0, 2);
    lua_pushstring(L, fe_bodyName(m, 1 + rank[r].i)); lua_setfield(L, -2, "body");
    lua_pushnumber(L, rank[r].share); lua_setfield(L, -2, "share");
    lua_rawseti(L, -2, r + 1);
  }
  lua_setfield(L, -2, "bodies");
}

int fe_luaModes(lua_State *L, const feModel *m, feData *d, int opt) {
  feLinOption o;
  fe_defaultLinOption(&o);
  double fmin = 0.05;
  int least_only = 0;     // shapes = "least": eigenvalues alone, the least-damped mode's shape by inverse iteration
  if (!lua_isnoneornil(L, opt)) {
    luaL_checktype(L, opt, LUA_TTABLE);
    lua_pushnil(L);
    while (lua_next(L, opt)) {
      lua_pop(L, 1);
      int known = 0;
      for (int i = 0; mode_fields[i]; i++) known |= lua_type(L, -1) == LUA_TSTRING && !strcmp(lua_tostring(L, -1), mode_fields[i]);
      if (!known) return luaL_error(L, "modes: unknown option '%s' (expected step, dt_state, fmin, shapes)", luaL_tolstring(L, -1, NULL));
    }
    o.step = fe_luaNumber(L, opt, "step", o.step, "modes");
    o.dt_state = fe_luaNumber(L, opt, "dt_state", o.dt_state, "modes");
    fmin = fe_luaNumber(L, opt, "fmin", fmin, "modes");
    least_only = fe_luaOption(L, opt, "shapes", 0, shape_options, "modes");
    if (!(fmin >= 0) || !isfinite(fmin)) return luaL_error(L, "modes: option 'fmin' must be a frequency >= 0 [Hz], got %f", fmin);
  }
  feModes md;
  char err[FE_ERRLEN];
  int least = -1, status = least_only ? fe_modesLeast(m, d, &o, fmin, &md, &least, err, sizeof(err))
                                      : fe_modes(m, d, &o, &md, err, sizeof(err));
  if (status != FE_OK) return luaL_error(L, "%s", err);
  if (!least_only) least = fe_leastDamped(&md, fmin);
  Rank *rank = malloc(sizeof(Rank) * (size_t)(m->ndof + m->nbody));
  if (!rank) {
    fe_freeModes(&md);
    return luaL_error(L, "modes: out of memory");
  }
  lua_createtable(L, md.nmode, 5);
  lua_pushinteger(L, md.nstate); lua_setfield(L, -2, "nstate");
  lua_pushnumber(L, md.residual); lua_setfield(L, -2, "residual");
  lua_pushnumber(L, d->speed); lua_setfield(L, -2, "speed");
  lua_pushnumber(L, fmin); lua_setfield(L, -2, "fmin");
  if (least >= 0) { lua_pushinteger(L, least + 1); lua_setfield(L, -2, "least"); }
  for (int k = 0; k < md.nmode; k++) {
    lua_createtable(L, 0, 6);
    lua_pushnumber(L, md.freq[k]); lua_setfield(L, -2, "freq");
    lua_pushnumber(L, md.zeta[k]); lua_setfield(L, -2, "damping");
    lua_pushnumber(L, md.re[k]); lua_setfield(L, -2, "re");
    lua_pushnumber(L, md.im[k]); lua_setfield(L, -2, "im");
    push_shares(L, m, &md, k, rank);
    lua_rawseti(L, -2, k + 1);
  }
  free(rank);
  fe_freeModes(&md);
  return 1;
}
