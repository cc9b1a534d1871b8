/* race_check.c -- a candidate's entry in a race and its fit's stage check,
 * which reads the bar that race.c keeps (diagnose.h, dx_race): candidate.c
 * enters each fit it makes. Apart from race.c, which runs the candidates
 * (dx_fit_change), so that the two do not call each other. */
#include <limits.h>

#include "diagnose.h"

static int beyond_bars(const dx_race_entry *r, double cost, int converged) {
  double best;
#pragma omp atomic read
  best = r->race->best;
  /* a stage that ran out of iterations is no optimum of its window: its
   * cost may still fall (slip_race from zero on a viscous film: 555 on
   * t <= 12 s unconverged, about 330 on the whole recording at the end) */
  double factor = converged && !r->afresh ? 1 : DX_RACE_UNCONVERGED;
  double bic_cost = cost + r->n_params * r->race->half_log_n, max_cost = r->race->max_cost;
  return (!r->contained && bic_cost > factor * best + DX_RACE_SLACK(best)) ||
         cost > factor * max_cost + DX_RACE_SLACK(max_cost);
}

/* The stage check (a candidate runs on one thread; the bar is shared). */
int dx_race_stage_check(void *user, double cost, double horizon_s, int converged) {
  (void)horizon_s;
  dx_race_entry *r = user;
  int first = INT_MAX;
  if (r->first_rescued) {
#pragma omp atomic read
    first = *r->first_rescued;
  }
  r->stopped = first < r->value || (r->race && beyond_bars(r, cost, converged));
  return r->stopped;
}

int dx_race_could_win_from(const ab_fit_options *fo, double cost) {
  const dx_race_entry *r = dx_race_entry_of(fo);
  return !r || !r->race || !beyond_bars(r, cost, 0);
}

void dx_race_enter(const dx_race *race, const dx_change *ch, int n_params, dx_race_entry *entry,
                   ab_fit_options *fo) {
  *entry = (dx_race_entry){race, n_params, ch->kind == DX_NAMED && ch->add >= 0 && dx_effect_contained(ch->add), 0,
                           ch->afresh || ch->orders_afresh, 0, NULL};
  fo->stage_check = dx_race_stage_check, fo->stage_check_user = entry;
}

dx_race_entry *dx_race_entry_of(const ab_fit_options *fo) {
  return fo->stage_check == dx_race_stage_check ? fo->stage_check_user : NULL;
}

void dx_race_rearm(const ab_fit_options *fo) {
  dx_race_entry *r = dx_race_entry_of(fo);
  if (r) r->stopped = 0;
}

int dx_race_stopped(const ab_fit_options *fo) {
  const dx_race_entry *r = dx_race_entry_of(fo);
  return r && r->stopped;
}
