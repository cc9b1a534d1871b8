/* plausible.h -- typical ranges of design keys (plausible.def) and the
 * warning a value far outside one deserves. */
#ifndef AB_CORE_PLAUSIBLE_H
#define AB_CORE_PLAUSIBLE_H

#include <stddef.h>

/* If value is outside the typical range of key (a design key's dotted
 * name; balls.K.X is looked up as ball.X), write "VALUE UNIT is far
 * outside ..." naming the range and the probable unit slip into msg and
 * return 1; else 0
 * (also for keys without a typical range and for non-finite values). */
int des_plausibility(const char *key, double value, char *msg, size_t n);

#endif
