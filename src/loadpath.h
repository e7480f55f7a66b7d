/* Load paths before an equilibration: every body's weight must reach the track (body 0, or the
   wheel-rail contact of a wheelset) through static stiffness, else the equilibration would only
   fail later with a divergence of whichever body falls first. */
#ifndef FERRO_LOADPATH_H
#define FERRO_LOADPATH_H

#include <stddef.h>

#include "model.h"

// Checks the linear connections' static stiffness (the stiffness of their types, at their arms,
// with a wheelset's spin left out as the step does) plus kground (ndof, NULL: none), a diagonal
// stiffness of each DOF to the track (the wheel-rail contact's estimate). FE_OK, or FE_ERROR with
// a message naming the body without a load path, or the body and DOFs in which no stiffness
// carries the weight (gravity moves them freely), and the bodies that move with them.
int fe_checkLoadPath(const feModel *m, const double *kground, char *err, size_t errlen);

#endif
