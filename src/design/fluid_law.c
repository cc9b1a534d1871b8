/* fluid_law.c -- viscosity-temperature laws of catalogue fluids (see
 * fluid_law.h for the forms and why each is used for its shape only). */
#include "fluid_law.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define KELVIN 273.15
#define VTC_LOW_C 37.8   /* 100 degF: the datasheets' coefficient is between these */
#define VTC_HIGH_C 98.9  /* 210 degF */

const char *dsg_law_name(int kind) {
  switch (kind) {
  case DSG_LAW_WALTHER: return "ASTM D341 (Walther)";
  case DSG_LAW_VTC: return "viscosity temperature coefficient (Andrade)";
  case DSG_LAW_TABLE: return "tabulated";
  default: return "none (catalogue temperature only)";
  }
}

/* "T:NU" pairs after the law's word; at least min of them. */
static int parse_points(const char *s, dsg_visc_law *law, int min, char *why, size_t n) {
  law->n = 0;
  for (;;) {
    while (isspace((unsigned char)*s)) s++;
    if (!*s) break;
    if (law->n == DSG_LAW_MAX_POINTS)
      return snprintf(why, n, "more than %d temperature:viscosity points", DSG_LAW_MAX_POINTS), -1;
    char *end;
    double t = strtod(s, &end), nu;
    if (end == s || *end != ':')
      return snprintf(why, n, "'%.24s' is not a point degC:mm^2/s", s), -1;
    s = end + 1;
    nu = strtod(s, &end);
    if (end == s || (*end && !isspace((unsigned char)*end)))
      return snprintf(why, n, "'%.24s' is not a viscosity in mm^2/s", s), -1;
    s = end;
    if (!isfinite(t) || t <= -KELVIN || !(nu > 0) || !isfinite(nu))
      return snprintf(why, n, "point %g:%g: needs T > -273.15 degC and nu > 0", t, nu), -1;
    if (law->n > 0 && !(t > law->t_c[law->n - 1]))
      return snprintf(why, n, "temperatures must increase (%g after %g)", t, law->t_c[law->n - 1]), -1;
    law->t_c[law->n] = t, law->nu[law->n] = nu, law->n++;
  }
  if (law->n < min) return snprintf(why, n, "needs at least %d points degC:mm^2/s", min), -1;
  return 0;
}

int dsg_law_parse(const char *text, dsg_visc_law *law, char *why, size_t n) {
  memset(law, 0, sizeof *law);
  while (isspace((unsigned char)*text)) text++;
  size_t w = strcspn(text, " \t");
  const char *rest = text + w;
  if (w == 0 || (w == 4 && strncmp(text, "none", 4) == 0)) return 0;
  if (w == 7 && strncmp(text, "walther", 7) == 0) {
    law->kind = DSG_LAW_WALTHER;
    if (parse_points(rest, law, 2, why, n)) return -1;
    if (law->n != 2) return snprintf(why, n, "walther takes exactly two points"), -1;
    if (!(law->nu[0] > law->nu[1]))
      return snprintf(why, n, "walther: the viscosity must fall with temperature"), -1;
    return 0;
  }
  if (w == 5 && strncmp(text, "table", 5) == 0) {
    law->kind = DSG_LAW_TABLE;
    if (parse_points(rest, law, 2, why, n)) return -1;
    if (!(law->t_c[0] <= DSG_CATALOGUE_T_C && law->t_c[law->n - 1] >= DSG_CATALOGUE_T_C))
      return snprintf(why, n, "table must include %g degC, the catalogue's temperature", DSG_CATALOGUE_T_C), -1;
    return 0;
  }
  if (w == 3 && strncmp(text, "vtc", 3) == 0) {
    law->kind = DSG_LAW_VTC;
    char *end;
    law->vtc = strtod(rest, &end);
    while (isspace((unsigned char)*end)) end++;
    if (end == rest || *end || !(law->vtc > 0 && law->vtc < 1))
      return snprintf(why, n, "vtc takes one coefficient between 0 and 1 (1 - nu(98.9 degC) / nu(37.8 degC))"), -1;
    return 0;
  }
  return snprintf(why, n, "'%.*s' is not a law (walther, vtc, table or none)", (int)(w > 24 ? 24 : w), text), -1;
}

/* Walther: log10 log10(nu + 0.7) linear in log10 T. */
static double walther(const dsg_visc_law *law, double t_c) {
  double z0 = log10(log10(law->nu[0] + 0.7)), z1 = log10(log10(law->nu[1] + 0.7));
  double l0 = log10(law->t_c[0] + KELVIN), l1 = log10(law->t_c[1] + KELVIN);
  double z = z0 + (z1 - z0) * (log10(t_c + KELVIN) - l0) / (l1 - l0);
  return pow(10, pow(10, z)) - 0.7;
}

/* Andrade through the coefficient: ln nu = a + b / T. */
static double vtc(const dsg_visc_law *law, double t_c) {
  double b = -log(1 - law->vtc) / (1 / (VTC_LOW_C + KELVIN) - 1 / (VTC_HIGH_C + KELVIN));
  return exp(b / (t_c + KELVIN));
}

/* ln nu linear in 1/T between points; NAN outside. */
static double table(const dsg_visc_law *law, double t_c) {
  if (!(t_c >= law->t_c[0] && t_c <= law->t_c[law->n - 1])) return NAN;
  int i = 0;
  while (i < law->n - 2 && t_c > law->t_c[i + 1]) i++;
  double x0 = 1 / (law->t_c[i] + KELVIN), x1 = 1 / (law->t_c[i + 1] + KELVIN);
  double w = (1 / (t_c + KELVIN) - x0) / (x1 - x0);
  return exp(log(law->nu[i]) + w * (log(law->nu[i + 1]) - log(law->nu[i])));
}

static double shape(const dsg_visc_law *law, double t_c) {
  switch (law->kind) {
  case DSG_LAW_WALTHER: return walther(law, t_c);
  case DSG_LAW_VTC: return vtc(law, t_c);
  case DSG_LAW_TABLE: return table(law, t_c);
  default: return 1;
  }
}

double dsg_law_viscosity(const dsg_visc_law *law, double nu_ref, double t_c) {
  if (!(t_c > -KELVIN)) return NAN;
  if (law->kind == DSG_LAW_NONE) return nu_ref;
  return nu_ref * shape(law, t_c) / shape(law, DSG_CATALOGUE_T_C);
}
