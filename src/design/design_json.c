/* design_json.c -- JSON of fronts, knees and catalogue sweeps (see design_json.h). */
#include "design_json.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *dsg_infeasible_text(int flags, char *buf, size_t n) {
  static const struct {
    int bit;
    const char *text;
  } reasons[] = {{DSG_NOT_SYNCHRONISED, "not synchronised at the end"},
                 {DSG_RESIDUAL, "residual vibration above search.max_residual_m"},
                 {DSG_POSITIONING, "positioning error above search.max_positioning_error_rad"},
                 {DSG_INVALID, "not a valid fluid for this design"},
                 {DSG_FAILED, "the simulation failed"}};
  size_t len = 0;
  buf[0] = '\0';
  if (flags & DSG_INVALID) flags &= ~DSG_FAILED; /* it never ran: one reason */
  for (size_t i = 0; i < sizeof reasons / sizeof reasons[0]; i++)
    if ((flags & reasons[i].bit) && len < n)
      len += (size_t)snprintf(buf + len, n - len, "%s%s", len ? "; " : "", reasons[i].text);
  return buf;
}

void dsg_json_point_members(json_writer *w, const dsg_point *p, int feasibility) {
  json_number(w, "density_kg_m3", p->density_kg_m3);
  json_number(w, "viscosity_mm2_s", p->viscosity_mm2_s);
  json_number(w, "beta_fl", p->beta_fl);
  json_number(w, "peak_amplitude_m", p->peak_amplitude_m);
  json_number(w, "sync_delay_s", p->sync_delay_s);
  json_number(w, "residual_amplitude_m", p->residual_amplitude_m);
  json_number(w, "positioning_error_rad", p->positioning_error_rad);
  json_bool(w, "synchronised", p->synchronised);
  if (feasibility) {
    char why[256];
    json_bool(w, "feasible", dsg_feasible(p));
    json_string(w, "infeasible_because", dsg_infeasible_text(p->infeasible, why, sizeof why));
  }
}

void dsg_json_problem(json_writer *w, const dsg_problem *pb) {
  json_begin_object(w, "reference_fluid");
  json_number(w, "density_kg_m3", pb->rho_ref);
  json_number(w, "viscosity_mm2_s", pb->nu_ref);
  json_number(w, "beta_fl", pb->beta_ref);
  json_end_object(w);
  json_string(w, "beta_transfer",
              "beta_fl = beta_ref (rho / rho_ref) sqrt(nu / nu_ref): Ekman scaling at the same "
              "geometry and speed (docs/model.md section 4), a modelling assumption");
  json_begin_object(w, "bounds");
  json_number(w, "density_min_kg_m3", pb->rho_min);
  json_number(w, "density_max_kg_m3", pb->rho_max);
  json_number(w, "viscosity_min_mm2_s", pb->nu_min);
  json_number(w, "viscosity_max_mm2_s", pb->nu_max);
  json_end_object(w);
  json_begin_object(w, "constraints");
  json_number(w, "max_residual_m", pb->max_residual_m); /* null = none */
  json_number(w, "max_positioning_error_rad", pb->max_pos_err_rad);
  json_string(w, "unsynchronised_runs", "infeasible (never on a front)");
  json_end_object(w);
  json_number(w, "hold_at_nominal_s", pb->hold_s);
  json_bool(w, "measured_drive", pb->measured_drive);
  if (pb->has_temps) {
    json_begin_object(w, "temperature_range");
    json_number(w, "min_c", pb->t_min_c);
    json_number(w, "max_c", pb->t_max_c);
    json_int(w, "points", pb->n_temps);
    json_string(w, "rule", "each catalogue fluid is judged by its worst case over the range: the "
                           "largest peak and delay, infeasible if any temperature is");
    json_end_object(w);
  }
}

void dsg_json_at_bound(json_writer *w, const dsg_problem *pb, const dsg_point *p) {
  const char *keys[4];
  int n = dsg_at_bound(pb, p->density_kg_m3, p->viscosity_mm2_s, keys, 4);
  json_begin_array(w, "at_bound");
  for (int i = 0; i < n; i++) json_string(w, NULL, keys[i]);
  json_end_array(w);
}

/* A fluid's J1 and J2 at each temperature: p[0..m) at pb's temperatures. */
static void json_over_temperature(json_writer *w, const dsg_problem *pb, const dsg_point *p, size_t m) {
  json_begin_array(w, "over_temperature");
  for (size_t k = 0; k < m; k++, p++) {
    json_begin_object(w, NULL);
    json_number(w, "temperature_c", dsg_problem_temp(pb, (int)k));
    json_number(w, "viscosity_mm2_s", p->viscosity_mm2_s);
    json_number(w, "peak_amplitude_m", p->peak_amplitude_m);
    json_number(w, "sync_delay_s", p->sync_delay_s);
    json_bool(w, "feasible", dsg_feasible(p));
    json_end_object(w);
  }
  json_end_array(w);
}

/* How the search judged its points: worst case over the temperature range
 * (with the law a searched fluid follows), or at one temperature. */
static void worst_case_rule(json_writer *w, const dsg_problem *pb) {
  json_bool(w, "worst_case_over_temperature", pb->has_temps);
  if (!pb->has_temps) return;
  json_begin_object(w, "search_over_temperature");
  json_number(w, "min_c", pb->t_min_c);
  json_number(w, "max_c", pb->t_max_c);
  json_int(w, "points", pb->n_temps);
  json_number(w, "viscosity_vtc", pb->search_vtc);
  json_string(w, "rule", "every searched fluid (density, viscosity at 25 degC) follows Andrade's "
                         "law through search.viscosity_vtc, as a silicone oil, is run at each "
                         "temperature and judged by its worst case: the largest peak and delay, "
                         "infeasible if any temperature is");
  json_end_object(w);
}

static void reference_point(json_writer *w, double j1, double j2) {
  json_begin_object(w, "reference_point");
  json_number(w, "peak_amplitude_m", j1);
  json_number(w, "sync_delay_s", j2);
  json_end_object(w);
}

void dsg_json_study(json_writer *w, const dsg_study *s, const dsg_catalogue *cat) {
  json_begin_array(w, "fronts");
  for (int i = 0; i < s->n; i++) {
    const dsg_search *r = &s->front[i].search;
    json_begin_object(w, NULL);
    json_number(w, "accel_rad_s2", r->accel_rad_s2);
    json_begin_array(w, "points");
    for (size_t j = 0; j < r->n_front; j++) {
      json_begin_object(w, NULL);
      dsg_json_point_members(w, &r->archive[r->front[j]], 0);
      json_end_object(w);
    }
    json_end_array(w);
    json_int(w, "evaluations", r->evaluations);
    json_int(w, "simulations", r->simulations);
    json_int(w, "failed_simulations", r->failed);
    worst_case_rule(w, &s->front[i].problem);
    json_begin_object(w, "plan");
    json_int(w, "grid_density", r->plan.n_rho);
    json_int(w, "grid_viscosity", r->plan.n_nu);
    json_int(w, "epsilon_problems", r->plan.n_eps);
    json_int(w, "direct_l_evaluations_each", r->plan.global_evals);
    json_int(w, "cobyla_evaluations_each", r->plan.local_evals);
    json_int(w, "seeds", (long)r->n_seeds);
    json_end_object(w);
    json_number(w, "wall_time_s", r->wall_time_s);
    json_end_object(w);
  }
  json_end_array(w);

  json_begin_array(w, "hypervolume");
  for (int i = 0; i < s->n; i++) {
    const dsg_search *r = &s->front[i].search;
    json_begin_object(w, NULL);
    json_number(w, "accel_rad_s2", r->accel_rad_s2);
    json_number(w, "value_m_s", r->hypervolume_m_s);
    json_number(w, "normalised", r->hypervolume_normalised);
    reference_point(w, r->ref_peak_m, r->ref_delay_s);
    json_string(w, "reference_rule",
                "peak: steady resonance amplitude with the balls' full capacity on the heavy side, "
                "(m_u r_u + sum m_e R_b) omega_1 / c at the lowest density searched; delay: the "
                "time held at nominal speed (never synchronised)");
    if (s->front[i].have_sweep) {
      json_number(w, "catalogue_value_m_s", s->front[i].sweep.hypervolume_m_s);
      json_number(w, "catalogue_in_bounds_value_m_s", s->front[i].sweep.hypervolume_in_bounds_m_s);
    }
    json_end_object(w);
  }
  json_end_array(w);

  json_begin_array(w, "knee");
  for (int i = 0; i < s->n; i++) {
    const dsg_search *r = &s->front[i].search;
    json_begin_object(w, NULL);
    json_number(w, "accel_rad_s2", r->accel_rad_s2);
    if (r->knee >= 0) {
      dsg_json_point_members(w, &r->archive[r->front[r->knee]], 0);
      dsg_json_at_bound(w, &s->front[i].problem, &r->archive[r->front[r->knee]]);
      if (s->front[i].n_knee_temps) {
        json_over_temperature(w, &s->front[i].problem, s->front[i].knee_temps,
                              (size_t)s->front[i].n_knee_temps);
        char as[128];
        snprintf(as, sizeof as, "a silicone-oil-like fluid of the knee's viscosity at 25 degC "
                 "(vtc %g, search.viscosity_vtc), as the search judged it", s->front[i].problem.search_vtc);
        json_string(w, "over_temperature_as", as);
      }
      json_string(w, "rule", r->knee_rule);
      json_number(w, "distance_below_line", r->knee_distance);
      json_number(w, "peak_amplitude_at_0_9_viscosity_m", s->front[i].knee_lo.peak_amplitude_m);
      json_number(w, "peak_amplitude_at_1_1_viscosity_m", s->front[i].knee_hi.peak_amplitude_m);
    }
    json_string(w, "why", s->front[i].knee_why);
    json_end_object(w);
  }
  json_end_array(w);

  if (cat && s->n > 0 && s->front[0].have_sweep) {
    dsg_problem pb[DSG_MAX_ACCELS];
    dsg_sweep sw[DSG_MAX_ACCELS];
    for (int i = 0; i < s->n; i++) pb[i] = s->front[i].problem, sw[i] = s->front[i].sweep;
    json_string(w, "catalogue", cat->path);
    dsg_json_sweeps(w, s->n, pb, sw, cat);
  }
  json_int(w, "evaluations", s->evaluations);
  json_number(w, "wall_time_s", s->wall_time_s);
}

void dsg_json_sweeps(json_writer *w, int n, const dsg_problem *pb, const dsg_sweep *sw,
                     const dsg_catalogue *cat) {
  json_begin_array(w, "sweeps");
  for (int i = 0; i < n; i++) {
    const dsg_sweep *s = &sw[i];
    json_begin_object(w, NULL);
    json_number(w, "accel_rad_s2", s->accel_rad_s2);
    json_begin_array(w, "fluids");
    for (size_t j = 0; j < s->n; j++) {
      int on_front = 0;
      for (size_t k = 0; k < s->n_front; k++) on_front |= s->front[k] == j;
      json_begin_object(w, NULL);
      json_string(w, "name", cat->fluid[j].name);
      dsg_json_point_members(w, &s->points[j], 1);
      json_bool(w, "in_search_bounds", s->in_bounds[j]);
      json_bool(w, "non_dominated", on_front);
      json_string(w, "source", cat->fluid[j].source);
      if (s->why && s->why[j]) json_string(w, "why", s->why[j]);
      json_string(w, "viscosity_law", dsg_law_name(cat->fluid[j].law.kind));
      json_string(w, "law_source", cat->fluid[j].law_source);
      if (pb[i].has_temps && s->temp_points)
        json_over_temperature(w, &pb[i], &s->temp_points[j * s->n_temps], s->n_temps);
      json_end_object(w);
    }
    json_end_array(w);
    json_begin_array(w, "non_dominated");
    for (size_t k = 0; k < s->n_front; k++) json_string(w, NULL, cat->fluid[s->front[k]].name);
    json_end_array(w);
    json_number(w, "hypervolume_m_s", s->hypervolume_m_s);
    json_number(w, "hypervolume_in_bounds_m_s", s->hypervolume_in_bounds_m_s);
    json_number(w, "hypervolume_normalised", s->hypervolume_normalised);
    reference_point(w, s->ref_peak_m, s->ref_delay_s);
    json_number(w, "hold_at_nominal_s", pb[i].hold_s);
    json_end_object(w);
  }
  json_end_array(w);
}
