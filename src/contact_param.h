/* The parameters of a wheel-rail contact set-up: the names of the contact models (feContactKind),
   the defaults of the cone model, and the check of a filled feContact that names the field at fault.
   The binding only reads values into an feContact; the ranges are decided here. */
#ifndef FERRO_CONTACT_PARAM_H
#define FERRO_CONTACT_PARAM_H

#include <stddef.h>

#include "contact.h"

// contact models by feContactKind, NULL-terminated (a luaL_checkoption list)
extern const char *const fe_contact_model_names[];

// the cone of a wheelset without its reference ellipse (N_ref, a_ref, b_ref stay 0: set them)
void fe_coneDefaults(feCone *cone);

// FE_OK, or FE_ERROR with "field '<name>' must be ..., got ..." in err: the scalar parameters, the
// model, law and FASTSIM variant, the cones (cone model), the rail support and the rail changes
int fe_contactCheck(const feContact *c, char *err, size_t errlen);

#endif
