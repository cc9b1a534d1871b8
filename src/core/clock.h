/* clock.h -- the one clock the project times itself by: seconds on the
 * monotonic clock (wall time of fits, runs, searches; differences only). */
#ifndef AB_CORE_CLOCK_H
#define AB_CORE_CLOCK_H

double ab_clock_s(void);

#endif
