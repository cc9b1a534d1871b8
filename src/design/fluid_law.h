/* fluid_law.h -- the viscosity of a catalogue fluid over temperature.
 *
 * A catalogue gives each fluid's viscosity at DSG_CATALOGUE_T_C and, in the
 * optional column viscosity_law, how it changes with temperature:
 *
 *   walther T1:NU1 T2:NU2   ASTM D341 (Walther) for mineral oils:
 *                           log10 log10(nu + 0.7) = A - B log10(T / K),
 *                           through two datasheet points (degC:mm^2/s)
 *   vtc C                   the silicone-oil datasheet's viscosity
 *                           temperature coefficient C = 1 - nu(98.9 degC) /
 *                           nu(37.8 degC), with Andrade's ln nu = a + b / T
 *   table T1:NU1 T2:NU2 ... tabulated (water, glycols, glycerol-water):
 *                           ln nu linear in 1 / T between points; outside
 *                           the table the fluid has no viscosity
 *   none (or empty)         no law: the fluid is judged at DSG_CATALOGUE_T_C
 *
 * Every law is used for its shape: nu(T) = nu_25 law(T) / law(25 degC), so
 * the catalogue's own 25 degC value always holds.
 */
#ifndef AB_DESIGN_FLUID_LAW_H
#define AB_DESIGN_FLUID_LAW_H

#include <stddef.h>

#define DSG_CATALOGUE_T_C 25.0 /* the catalogue's viscosities are at this temperature */
#define DSG_LAW_MAX_POINTS 16

enum dsg_law_kind { DSG_LAW_NONE, DSG_LAW_WALTHER, DSG_LAW_VTC, DSG_LAW_TABLE };

typedef struct dsg_visc_law {
  int kind;
  int n;                            /* points (walther 2, table >= 2) */
  double t_c[DSG_LAW_MAX_POINTS];   /* degC, increasing */
  double nu[DSG_LAW_MAX_POINTS];    /* mm^2/s */
  double vtc;                       /* vtc law */
} dsg_visc_law;

/* Parse the text of a viscosity_law field. 0, or -1 with the reason in
 * why (the caller adds file, line and column). */
int dsg_law_parse(const char *text, dsg_visc_law *law, char *why, size_t n);
/* nu at t_c (degC) of a fluid with nu_ref at DSG_CATALOGUE_T_C; NAN outside
 * a table's range (or below absolute zero). */
double dsg_law_viscosity(const dsg_visc_law *law, double nu_ref, double t_c);
/* Name of the law ("ASTM D341 (Walther)", ...), static. */
const char *dsg_law_name(int kind);

#endif
