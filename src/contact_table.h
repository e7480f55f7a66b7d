/* Pre-computed wheel-rail contact tables from other programs: the rigid contact of a wheelset against
   its lateral shift (vertical position, roll, and per wheel one or more contact zones: rolling radius,
   contact angle, lateral position, transverse curvatures or semi-axes, optionally Kalker's creep
   coefficients and the zone's vertical gap), read from a documented column format
   (doc/contact_mechanics.md) and used as a contact model (FE_CONTACT_TABLE): a zone's indentation is
   the wheel's vertical approach at its point less its gap, the normal and tangential problems those of
   the multi-Hertzian model. Lookup allocates nothing. */
#ifndef FERRO_CONTACT_TABLE_H
#define FERRO_CONTACT_TABLE_H

#include <stddef.h>

#include "contact_geometry.h"

#define FE_CT_MAXZONE 4   // zones per wheel a table may hold (columns suffixed 2, 3, 4 beyond the first)

enum {                  // columns of the wheelset
  FE_CT_Y = 0,          // wheelset lateral shift relative to the track [m] (+ left), increasing
  FE_CT_Z,              // wheelset vertical position in rigid contact [m] (+ up; 0: axle at r0)
  FE_CT_PHI,            // wheelset roll in rigid contact [rad] (+ raises the left wheel)
  FE_CT_NGLOBAL
};

enum {                  // quantities of one zone of one wheel (name + "_L" / "_R", + zone number from 2)
  FE_CQ_R = 0,          // rolling radius [m]
  FE_CQ_DELTA,          // contact angle [rad], + when the wheel's normal tilts towards the track centre
  FE_CQ_YC,             // lateral position of the contact from the wheelset centre [m] (+ left)
  FE_CQ_KW, FE_CQ_KR,   // transverse curvatures of wheel and rail at the contact [1/m] (+ convex)
  FE_CQ_U, FE_CQ_S,     // optional: contact positions on the rail and wheel profiles [m]
  FE_CQ_GAP,            // optional: vertical gap of the zone in the tabulated position [m] (0: touching)
  FE_CQ_A, FE_CQ_B,     // optional: semi-axes (rolling, lateral) at the normal load N [m]
  FE_CQ_N,              //   and that load [N]: Hertz from them instead of the curvatures
  FE_CQ_C11, FE_CQ_C22, FE_CQ_C23, FE_CQ_C33,   // optional: Kalker's creep coefficients [-]
  FE_CQ_DEPTH, FE_CQ_SHARE, FE_CQ_DEPTH2, FE_CQ_SHARE2, FE_CQ_WEIGHT,   // optional: how a zone shares an
                        // indentation beyond the saddles to its neighbours, and its weight (feZone)
  FE_CQ_NQ
};

#define FE_CT_COL(zone, side, q) (FE_CT_NGLOBAL + ((zone) * 2 + (side)) * FE_CQ_NQ + (q))
#define FE_CT_NCOL FE_CT_COL(FE_CT_MAXZONE, 0, 0)

extern const char *const fe_contact_table_quantities[FE_CQ_NQ];   // "r", "delta", ...

typedef struct feContactTable {
  int n;                      // rows, >= 2
  int nzone[2];               // zones per wheel (1..FE_CT_MAXZONE)
  unsigned char has[FE_CT_NCOL];   // 1: the column was given
  unsigned char semi_axes[FE_CT_MAXZONE][2];   // 1: Hertz of that zone from a, b, N
  unsigned char creep[FE_CT_MAXZONE][2];       // 1: its creep coefficients given
  double *col[FE_CT_NCOL];    // n values each (a column absent: zeros; with semi-axes, kw and kr hold
                              // E* A and E* B of the Hertz problem they give [Pa/m])
  double *buffer;
} feContactTable;

// the name of column k ("y", "r_L", "gap_R2", ...) into buf
const char *fe_contactTableColumnName(int k, char *buf, size_t len);

// reads a table: '#' starts a comment, the first other line names the columns (commas or blanks
// between fields), each further line holds one row. FE_ERROR with "file:line: what" in err
int fe_contactTableRead(const char *path, feContactTable *t, char *err, size_t errlen);
// the same from text in memory (name used in messages)
int fe_contactTableParse(const char *text, const char *name, feContactTable *t, char *err, size_t errlen);
void fe_contactTableFree(feContactTable *t);

// one zone of a table at a shift: the zone (pen: the vertical approach at its point less its gap,
// (z_t - z) + yc (phi_t - phi) - gap), its lateral position yc from the wheelset centre and, when the
// table gives them, the Hertz problem (EA = E* A, EB = E* B; else 0) and Kalker's coefficients (else
// c[0] = 0)
typedef struct {
  feZone zone;
  double yc;
  double EA, EB;
  double c[4];            // C11, C22, C23, C33
} feTableZone;

// the zones of wheel `side` (FE_LEFT, FE_RIGHT) with the wheelset at lateral shift y, vertical position
// z and roll phi relative to the rails, all of them (in contact or not; at most FE_CT_MAXZONE); the
// table is held at its end rows beyond its range
int fe_contactTableZones(const feContactTable *t, int side, double y, double z, double phi, feTableZone *zone);

// the first zone (as before zones were added): returns 1 when pen > 0
int fe_contactTableZone(const feContactTable *t, int side, double y, double z, double phi, double *yc,
                        feZone *zone);

// 1 when y lies within the table's range of shifts
int fe_contactTableCovers(const feContactTable *t, double y);

// ferro's own geometry sampled for a table: the rigid position (z, phi) at shift y and per wheel the
// zones of the zone tables there (the multi-Hertzian model's own), sorted by their rail position, each
// with its vertical gap in that position (zone.gap) and yc. FE_ERROR when no rigid contact exists
int fe_contactTableSample(const feWheelRail *g, double y, double *z, double *phi, feTableZone zone[2][FE_CT_MAXZONE],
                          int nzone[2]);

#endif
