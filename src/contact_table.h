/* Pre-computed wheel-rail contact tables from other programs: the rigid contact of a wheelset against
   its lateral shift (vertical position, roll, and per wheel the rolling radius, contact angle, lateral
   contact position, transverse curvatures of wheel and rail), read from a documented column format
   (doc/contact_mechanics.md) and used as a contact model (FE_CONTACT_TABLE): the wheel's indentation
   is its vertical approach at the tabulated contact point, the normal and tangential problems those
   of the multi-Hertzian model for one zone. Lookup allocates nothing. */
#ifndef FERRO_CONTACT_TABLE_H
#define FERRO_CONTACT_TABLE_H

#include <stddef.h>

#include "contact_geometry.h"

enum {                  // columns of a table, in this order in feContactTable.col
  FE_CT_Y = 0,          // wheelset lateral shift relative to the track [m] (+ left), increasing
  FE_CT_Z,              // wheelset vertical position in rigid contact [m] (+ up; 0: axle at r0)
  FE_CT_PHI,            // wheelset roll in rigid contact [rad] (+ raises the left wheel)
  FE_CT_R_L, FE_CT_R_R,           // rolling radii [m]
  FE_CT_DELTA_L, FE_CT_DELTA_R,   // contact angles [rad], + when the wheel's normal tilts towards the track centre
  FE_CT_YC_L, FE_CT_YC_R,         // lateral position of each contact from the wheelset centre [m] (+ left)
  FE_CT_KW_L, FE_CT_KR_L,         // transverse curvatures of wheel and rail at the contact [1/m] (+ convex)
  FE_CT_KW_R, FE_CT_KR_R,
  FE_CT_NREQUIRED,
  FE_CT_U_L = FE_CT_NREQUIRED, FE_CT_U_R,   // optional: contact positions on the rail profiles [m]
  FE_CT_S_L, FE_CT_S_R,                     // optional: and on the wheel profiles [m]
  FE_CT_NCOL
};

extern const char *const fe_contact_table_columns[FE_CT_NCOL];

typedef struct feContactTable {
  int n;                  // rows, >= 2
  double *col[FE_CT_NCOL];  // n values each (an optional column absent: zeros)
  double *buffer;
} feContactTable;

// reads a table: '#' starts a comment, the first other line names the columns (commas or blanks
// between fields), each further line holds one row. FE_ERROR with "file:line: what" in err
int fe_contactTableRead(const char *path, feContactTable *t, char *err, size_t errlen);
// the same from text in memory (name used in messages)
int fe_contactTableParse(const char *text, const char *name, feContactTable *t, char *err, size_t errlen);
void fe_contactTableFree(feContactTable *t);

// the contact of wheel `side` (FE_LEFT, FE_RIGHT) with the wheelset at lateral shift y, vertical
// position z and roll phi relative to the rails: the zone at the tabulated contact point (pen: the
// vertical approach there, (z_t - z) + yc (phi_t - phi); the table held at its ends) and its lateral
// position yc from the wheelset centre. Returns 1 when pen > 0
int fe_contactTableZone(const feContactTable *t, int side, double y, double z, double phi, double *yc,
                        feZone *zone);

#endif
