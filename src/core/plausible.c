/* plausible.c -- warnings for values far outside a key's typical range.
 *
 * The table (plausible.def) holds for each key the range seen on real ball
 * balancers and the units a number is commonly given in by mistake; the
 * warning names the first unit that would put the value inside the range.
 */
#include "plausible.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct plausible {
  const char *name;
  double lo, hi;
  const char *unit;
  double factor[2];
  const char *slip[2];
} plausible;

static const plausible table[] = {
#define PLAUSIBLE(name, lo, hi, unit, f1, u1, f2, u2) {name, lo, hi, unit, {f1, f2}, {u1, u2}},
#include "plausible.def"
#undef PLAUSIBLE
};
#define N_TABLE (sizeof table / sizeof table[0])

/* The entry of key, balls.K.X mapped to ball.X; NULL if none. */
static const plausible *lookup(const char *key) {
  char alias[128];
  if (strncmp(key, "balls.", 6) == 0) {
    const char *dot = strchr(key + 6, '.');
    if (dot) {
      snprintf(alias, sizeof alias, "ball%s", dot);
      key = alias;
    }
  }
  for (size_t i = 0; i < N_TABLE; i++)
    if (strcmp(table[i].name, key) == 0) return &table[i];
  return NULL;
}

int des_plausibility(const char *key, double value, char *msg, size_t n) {
  const plausible *p = key ? lookup(key) : NULL;
  if (!p || !isfinite(value) || (value >= p->lo && value <= p->hi)) return 0;
  const char *sp = *p->unit ? " " : "";
  int w = snprintf(msg, n, "%g%s%s is far outside the typical range %g .. %g%s%s", value, sp,
                   p->unit, p->lo, p->hi, sp, p->unit);
  for (int k = 0; k < 2 && w >= 0 && (size_t)w < n; k++) {
    double v = value * p->factor[k];
    if (p->factor[k] == 0 || !(v >= p->lo && v <= p->hi)) continue;
    snprintf(msg + w, n - (size_t)w, "; was it given in %s? (that would be %g%s%s)", p->slip[k], v,
             sp, p->unit);
    return 1;
  }
  return 1;
}
