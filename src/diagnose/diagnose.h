/* diagnose.h -- what a fitted model leaves out of a recording, found.
 *
 * A diagnosis fits the design's model, locates where its residual is
 * systematic (phase of the run-up, time windows, share of the residual)
 * against the noise floor (the camera's noise on psi plus what the rotor
 * angle's noise does through the drive), and then:
 *   forward:  fits every named effect the design leaves off (docs/model.md §4,
 *             drag law, friction model), adds the best significant one;
 *   backward: after each addition, refits without each effect added before
 *             and drops what no longer earns its place;
 *   generic:  when the named effects leave the model inadequate, fits a
 *             generic correction from basis families that each mean a kind
 *             of physics (src/model/correction.c), adds the best significant
 *             family, and tests the named effects again in its presence;
 * and judges the final model with the same tests as the base. Prefix dx_.
 */
#ifndef AB_DIAGNOSE_H
#define AB_DIAGNOSE_H

#include "autobal.h"
#include "core/design.h"

/* Phases of a run-up, in time order. */
enum dx_phase {
  DX_ACCELERATION, /* below the critical speed */
  DX_CRITICAL,     /* passage of the critical speed */
  DX_APPROACH,     /* above it, until nominal speed */
  DX_POSITIONING,  /* at nominal speed, ball not yet synchronous */
  DX_SYNCHRONOUS,  /* ball turning with the rotor */
  DX_N_PHASES
};
const char *dx_phase_name(int phase);
/* Is psi over this stretch so sensitive that its noise floor is many times
 * the camera's (the drive's share DX_SENSITIVE_FLOOR - 1 times or more)? */
#define DX_SENSITIVE_FLOOR 5.0

/* What the final model is, in one word (JSON verdict_class). */
enum dx_verdict_class {
  DX_ADEQUATE,         /* the base model reaches the noise floor; nothing added */
  DX_EXPLAINED,        /* the added effects (or correction) bring it to the floor */
  DX_PARTLY_EXPLAINED, /* something was added, but a mismatch remains */
  DX_UNEXPLAINED       /* the base misses and nothing earns its place */
};
const char *dx_verdict_class_name(int c);

#define DX_MAX_WINDOWS 32
#define DX_MAX_ADDED 4
#define DX_MAX_ROUNDS 8
#define DX_N_EFFECTS 11
#define DX_MAX_CANDIDATES (2 * AB_N_CORR_FAMILIES) /* correction families on the current and the base model */
#define DX_SHAPE_POINTS 96
#define DX_MAX_RIVALS 3

typedef struct dx_window {
  double t_start_s, t_end_s;
  int phase;     /* phase holding most of the window */
  double share;  /* its share of the whole sum of squared residuals */
  double chi2_per_frame, runs_z;
  double excess; /* chi^2 over what an adequate model leaves (the floor) */
  double p_value; /* of chi^2 under the floor's distribution (noise and drive), smallest merged */
} dx_window;

typedef struct dx_phase_stats {
  double t_start_s, t_end_s;
  long n_frames;
  double share;          /* of the sum of squared psi residuals */
  double chi2_per_frame; /* mean (r / sigma)^2: 1 for camera noise alone */
  double floor_per_frame;/* what an adequate model leaves: 1 + the drive's share + the geometry's */
  double drive_per_frame, geometry_per_frame; /* those two shares */
  double excess;         /* chi2_per_frame / floor_per_frame */
  double runs_z;         /* Wald-Wolfowitz runs test on residual signs; << 0: systematic */
  double p_value;        /* of its chi^2 under the floor's distribution (noise and drive) */
  double lag1;           /* autocorrelation of the residual at one frame */
  double harmonic[6];    /* amplitude of the residual on sin/cos(n psi), n = 1..6, rad */
  int systematic;        /* above the floor by a chi-square test and in size */
} dx_phase_stats;
int dx_phase_sensitive(const dx_phase_stats *s);

typedef struct dx_mismatch {
  dx_phase_stats phase[DX_N_PHASES];
  int n_windows;
  dx_window window[DX_MAX_WINDOWS];
  double sigma_psi;
  double chi2_per_frame;  /* whole recording */
  double floor_per_frame; /* expected of an adequate model */
  double excess;          /* chi2_per_frame / floor_per_frame */
  double p_value;         /* of the whole chi^2 under the floor's distribution */
  int adequate;           /* no systematic phase or window, excess within its tolerance */
  double local_excess_chi2; /* chi^2 above the floor over the systematic phases and windows */
  int drive_flipped;      /* drive replicates the model answered with a jump (left out of the floor) */
  int drive_replicates;   /* replicates simulated, flipped included */
  int geometry_flipped;   /* geometry keys whose tolerance made the model jump (left out) */
} dx_mismatch;

typedef struct dx_model_stats {
  double rms_angle_rad, rms_speed_rad_s, chi2, bic, aicc;
  int n_params;
  long n_frames;
  long n_residuals; /* what the information criteria count */
} dx_model_stats;

enum dx_kind { DX_NAMED, DX_GENERIC };

typedef struct dx_candidate {
  const char *effect;      /* an effect's name, or a correction family's */
  const char *signature;   /* where and in which signal it shows */
  int kind;                /* enum dx_kind */
  int index;               /* in dx_effects[] or the correction family */
  double score;            /* agreement of the signature with the located mismatch */
  int fitted;              /* 0 if its fit failed */
  char failure[256];
  dx_model_stats stats;
  double delta_bic;        /* candidate minus current model */
  double lr_p_value;       /* likelihood-ratio test (nested), or NAN */
  double share_explained;  /* of the current model's chi^2 above the floor */
  double linear_gain;      /* share of chi^2 one Gauss-Newton step predicts it removes (NAN: not ranked so) */
  double linear_rank;      /* log of the chi^2 that step leaves */
  int identified;          /* 0: a parameter stayed on an arbitrary bound */
  int screened;            /* only screened (a short fit), not fitted in full: never chosen */
  double scan_cost;        /* best 1/2 chi^2 of its scan over scan_horizon_s (NAN: none) */
  double fit_cost;         /* its fit's 1/2 chi^2 over the same horizon */
  double scan_horizon_s;
  int n_params;
  int magnitude;           /* index of the effect's size parameter (nested), or -1 */
  double magnitude_origin; /* the size the current model has: 0, or a refit's design value */
  double joint_z;          /* a correction's coefficients together, as a normal z (NAN: not one) */
  int refit;               /* the values of an effect the design has on, fitted (not switched on) */
  /* a pair (pairs.c): the second effect fitted with this one, its name
   * (NULL: none), index and whether it is a refit */
  const char *with;
  int with_index, with_refit;
  double floor_chi2;       /* the noise floor of its own fit */
  /* chosen over the effect it contains by their likelihood ratio, its own
   * size test failed (dx_search_choose): the size is unsure */
  int size_by_lr;
  /* its fit leaves no systematic stretch (dx_locate); set only for an
   * effect another effect contains (dx_effect_contained; select.c) */
  int adequate;
  char param_name[AB_FIT_MAX_PARAMS][64];
  double param_value[AB_FIT_MAX_PARAMS], param_stderr[AB_FIT_MAX_PARAMS];
  int param_at_bound[AB_FIT_MAX_PARAMS];
} dx_candidate;

typedef struct dx_round {
  int kind;      /* DX_NAMED or DX_GENERIC candidates */
  int n_candidates;
  dx_candidate candidate[DX_MAX_CANDIDATES];
  int chosen;    /* index in candidate[], or -1 */
} dx_round;

typedef struct dx_removed {
  dx_candidate effect; /* as it was when added */
  int round;           /* 1-based round after which it was dropped */
  double delta_bic;    /* BIC with it minus without it, at the removal */
  int by_correction;   /* replaced by the generic correction on the base model */
} dx_removed;

typedef struct dx_generic {
  int family;
  const char *name, *interpretation, *acts_on, *variable, *shape_unit, *unit;
  int n_terms;
  const char *term_name[AB_CORR_MAX_TERMS], *term_unit[AB_CORR_MAX_TERMS];
  double value[AB_CORR_MAX_TERMS], stderr_[AB_CORR_MAX_TERMS];
  int at_bound[AB_CORR_MAX_TERMS]; /* ended on a bound of its range: not resolved (stderr_ NAN) */
  double rms_angle_rad, delta_bic;
  double shape_x[DX_SHAPE_POINTS], shape_y[DX_SHAPE_POINTS]; /* its shape, for the report */
  /* other families of its round that also came within adequate_excess of
   * their floor, best first: forms the recording tells apart by BIC only */
  int n_rivals;
  const char *rival[DX_MAX_RIVALS];
  double rival_bic_above[DX_MAX_RIVALS]; /* its BIC minus the chosen one's */
} dx_generic;
/* Does the recording resolve term j of g: off its bounds, with a finite
 * standard error (not trading exactly against the others)? */
int dx_generic_term_resolved(const dx_generic *g, int j);

typedef struct dx_result {
  dx_model_stats base, final;
  dx_mismatch mismatch;       /* of the base model */
  dx_mismatch final_mismatch; /* of the final model: remaining[] are its windows */
  int n_rounds;
  dx_round round[DX_MAX_ROUNDS];
  int n_added;
  dx_candidate added[DX_MAX_ADDED]; /* named effects in the final model */
  int n_removed;
  dx_removed removed[DX_MAX_ADDED];
  int has_generic;
  dx_generic generic;
  int verdict_class;
  char verdict[2048];
  ab_fit *base_fit, *final_fit; /* owned */
  double wall_time_s;
  long n_fits;
  int stopped_at_floor; /* the search ended because the model's chi^2 was at its floor */
} dx_result;

typedef struct dx_options {
  ab_fit_options fit;     /* for every fit (params = the base ones) */
  double bic_threshold;   /* an effect is added when Delta BIC < -this (10) */
  double p_threshold;     /* and, when nested, the LR test p < this (0.01) */
  double magnitude_sigmas;/* and its size more than this many standard errors (5) */
  double min_share;       /* and it explains at least this share of the chi^2 above the floor (0.2):
                             on a recording far from the model, effects that only nibble at an
                             unknown mismatch lower BIC too (they absorbed 5-10 % of a warming
                             fluid's misfit, 30 x the noise, and were added) */
  double adequate_excess; /* a model is adequate with chi^2 within this factor of the floor (1.5) */
  double refit_min_change;/* a design's value is called off only if its refit moves it by more than
                             this share of it too (0.1): on static rolling friction (seed 31) the
                             wall law's kappa and C_A, freed beside the friction law, moved by 3.8
                             and 7 % at 2.9 standard errors and lowered BIC by 543 and 455 */
  int generic;            /* try the generic correction (default 1) */
  /* fitted alongside the base parameters in every model, starting at the
   * design's values: a real rig's geometry is never the design's, and the
   * capacity ratio these carry decides where the ball settles (default
   * rotor.unbalance_g_mm, ball.mass_g; n_nuisance = 0: none) */
  int n_nuisance;
  const char *nuisance[4];
  int n_threads;
} dx_options;

void dx_options_default(dx_options *o);
int dx_diagnose(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const dx_options *o,
                dx_result *out);
void dx_result_free(dx_result *r);

/* Phases, systematic windows and adequacy of a fit's psi residual against
 * the noise floor (phases.c); adequate_excess as in dx_options. */
int dx_locate(ab_ctx *ctx, const ab_fit *fit, double adequate_excess, dx_mismatch *out);
/* A weighted sum of chi-squares, sum_j weight_j chi2(dof_j), plus a
 * zero-mean normal of variance normal_var: what a correct model's chi^2
 * over a stretch is (floor_tail.c). Terms past cap are dropped. */
typedef struct dx_chi2_mix {
  int n, cap;
  double *weight, *dof;
  double normal_var;
} dx_chi2_mix;
int dx_mix_init(dx_chi2_mix *q, int cap); /* 0, or -1 out of memory */
void dx_mix_free(dx_chi2_mix *q);
void dx_mix_add(dx_chi2_mix *q, double weight, double dof);
/* The eigenvalues of scale * gram (m x m, overwritten) as one-dof terms. */
int dx_mix_add_gram(dx_chi2_mix *q, int m, double *gram, double scale);
double dx_mix_mean(const dx_chi2_mix *q);
double dx_mix_var(const dx_chi2_mix *q);
/* P(Q > x): Imhof's inversion; the scaled chi-square of the same mean and
 * variance where that is below 1e-14 or Imhof's digits run out. */
double dx_mix_tail(const dx_chi2_mix *q, double x);

/* Added effect i of r needs the recording (chi^2 fell far) but the final
 * fit leaves its size within DX_UNMOVED_SIGMAS standard errors of where it
 * started, or it was taken over the effect it contains by their
 * likelihood ratio (size_by_lr; its value is then that of its own
 * parameter with the largest relative standard error): the recording
 * shows the effect, not how large it is. 1 then,
 * with its value and standard error and the parameter it trades against
 * (the largest correlation; verdict.c). */
typedef struct dx_unsure {
  const char *name; /* the parameter said to be unsure (the final fit's name) */
  double value, stderr_, correlation;
  const char *with; /* the final fit's parameter name, or NULL */
} dx_unsure;
int dx_size_unsure(const dx_result *r, int i, dx_unsure *u);
/* The same for candidate c in the model fitted as fit. */
int dx_size_unsure_in(const ab_fit *fit, const dx_candidate *c, dx_unsure *u);

/* RMS, chi^2, BIC and AICc of a fit. */
void dx_model_stats_of(const ab_fit *fit, dx_model_stats *s);

/* ---- the named effects (effects.c): data, not special cases ---- */

typedef struct dx_setting { const char *key, *value; } dx_setting;

/* A scan axis: a key and the values its global scan tries. */
typedef struct dx_axis {
  const char *key;
  int n;
  double value[8];
} dx_axis;

typedef struct dx_effect {
  const char *name;
  const char *signature;
  double phase_weight[DX_N_PHASES]; /* acceleration .. synchronous */
  int harmonic_evidence;           /* shows as a harmonic of psi */
  int (*applicable)(const ab_design *d); /* NULL: always in the model, only its values refitted */
  dx_setting sets[3];              /* switched on with these (generic start values) */
  int (*start)(ab_ctx *ctx, ab_design *d); /* start values derived from the design, or NULL */
  const char *params[3];           /* parameters it adds to the fit */
  /* the key that stands for params[j] where the design gives it (NULL:
   * none): a support given in N/m and N s/m rather than as omega_1 and a
   * damping ratio (dx_effect_param) */
  const char *given[3];
  const char *drops[2];            /* fitted parameters of the law it replaces */
  const char *contains;            /* an effect it contains as a special case */
  const char *retires[2];          /* alternatives it replaces when added */
  int nested;                      /* the current model is this one with its size at 0 */
  int fresh;                       /* fit it as afresh (a different law, or a strong effect) */
  int size;                        /* index in params[] of its size, or -1 */
  /* added only where it brings the model to the noise floor (within
   * adequate_excess), like a refit of a design's values */
  int completes_only;
  const char *advice; /* said in the verdict when it is added (NULL: nothing) */
  /* its own size test beyond the size parameter's (NULL: none) */
  int (*size_ok)(const dx_candidate *c, double sigmas);
  /* The correction family of its kind (AB_CORR_NONE: none). A model with
   * the effect that still misses has physics of that kind in another form:
   * the family is fitted on the base model too, in its place. */
  int family;
  /* Its name when the design has it on and its values are fitted instead
   * (NULL: it has none to fit): a design's virtual-mass coefficient, an
   * eccentricity or a wall-law constant can be off as much as missing. */
  const char *refit_name;
  /* a refit's size: its parameter that moved most in standard errors
   * (else params[size], or params[0]), and the least relative move that
   * calls the design's value off (0: dx_options.refit_min_change) */
  int size_any;
  double min_change;
  dx_axis scan[3];                 /* global scan before the local fit (key NULL: none) */
  double scan_horizon_s;           /* over t <= this (0: the whole recording) */
} dx_effect;
extern const dx_effect dx_effects[DX_N_EFFECTS];
int dx_effect_index(const char *name);
int dx_effect_contained(int e); /* does another effect contain effect e (dx_effect.contains)? */
int dx_effect_has_param(const dx_effect *e, const char *key); /* is key one of e->params or e->given? */
/* the key of e's parameter j in design d: e->given[j] where d gives it,
 * else e->params[j] (NULL past the last) */
const char *dx_effect_param(const dx_effect *e, const ab_design *d, int j);
/* 1 if design d has effect e on as the effect's settings switch it on
 * (its parameters at any value), 0 if not, or an error code below 0. */
int dx_effect_on(ab_ctx *ctx, const ab_design *d, int e);

/* ---- candidates (candidate.c): one fitted alternative to the model ---- */

/* A model in the diagnosis: its fit and what it has on. */
typedef struct dx_model dx_model;
struct dx_model {
  ab_fit *fit;
  int n_params;
  char params[AB_FIT_MAX_PARAMS][64];
  dx_model_stats stats;
  double floor_chi2;  /* chi^2 an adequate model would leave */
  double misfit_chi2; /* of chi^2, what an effect could explain (dx_model_set_misfit) */
  int has[DX_N_EFFECTS];
  int generic;        /* correction family on, or AB_CORR_NONE */
};

/* A forward round's race. Candidates are fitted in parallel, and a
 * window's optimum bounds a candidate's cost on the whole recording from
 * below, so a candidate is stopped at the first window where it can no
 * longer be chosen: its cost there plus its parameters' BIC share exceeds
 * the best finished significant candidate's (`best`), or its cost there
 * leaves less than min_share of the misfit above the floor explained
 * (`max_cost`). An effect another contains (rolling in static rolling
 * friction) is held to the second bar only: the container must beat it by
 * more than BIC (choose()), and with rolling stopped, static rolling
 * friction won on eccentricity + rolling friction. race.c runs the race
 * and keeps the bar; race_check.c's stage check (dx_race_stage_check) reads it. */
typedef struct dx_race {
  double best;        /* cost + k ln(n) / 2 of the best finished one; INFINITY before */
  double half_log_n;  /* ln(residuals) / 2 */
  double max_cost;    /* 1/2 chi^2 that still explains min_share of the excess */
} dx_race;

/* The slack a window's cost may exceed a bar by (its optimum is a local one). */
#define DX_RACE_SLACK(bar) (5 + 0.05 * (bar))
/* ... and the factor it may exceed it by where its stage did not converge */
#define DX_RACE_UNCONVERGED 4

typedef struct dx_env {
  const ab_design *design;   /* as diagnosed */
  const ab_measurement *m;
  const dx_options *o;
  dx_race *race;             /* NULL: no race (removals, screening, generic refits) */
} dx_env;

/* Fit `current` with named effect e switched on (e < 0: refit unchanged),
 * or with correction family g on (kind DX_GENERIC), or without effect
 * `remove` (>= 0). The candidate's fit goes to *out (NULL if it failed). */
typedef struct dx_change {
  int kind;   /* DX_NAMED or DX_GENERIC */
  int add;    /* effect or family to add, -1 none */
  int remove; /* named effect to drop, -1 none */
  int remove_generic; /* drop the correction */
  int screen; /* a short fit, to rank candidates */
  int refit;  /* add: fit the values of an effect the design has on */
  int afresh; /* from the design's values of the base parameters (a correction at 0, a named effect at its scan's point; candidate.c) */
  int orders_afresh; /* every value of an axis the fit does not move, fitted afresh (candidate.c) */
  const ab_fit *start; /* start the added parameters where this fit ended (NULL: their defaults) */
  const struct dx_effect *also; /* a second named effect switched on with add (NULL: none; pairs.c) */
  int also_refit;               /* ... its values refitted rather than switched on */
  const struct dx_model *from; /* change this model instead of the current one (NULL: current) */
  int has_scanned; /* a correction's scanned term has its start (generic_start.c) */
  double scanned;  /* ... that start */
} dx_change;

/* One candidate's entry in a race: its fit's stage check (race_check.c). A
 * candidate runs on one thread; the bar it reads is shared. */
typedef struct dx_race_entry {
  const dx_race *race; /* NULL: no bar, only the value check below */
  int n_params;
  int contained; /* another effect contains it: BIC alone does not decide */
  int stopped;   /* the last fit was stopped by the race */
  int afresh;    /* fitted afresh: a window's optimum may be a local valley's (race_check.c) */
  /* candidate.c's lobe orders afresh: the value this fit is of, and the
   * first value that needed no rescue (none: INT_MAX); a later value stops */
  int value;
  const int *first_rescued;
} dx_race_entry;

/* Enter change ch's fit (n_params) in the race: fo's stage check reads the bar. */
void dx_race_enter(const dx_race *race, const dx_change *ch, int n_params, dx_race_entry *entry,
                   ab_fit_options *fo);
/* The stage check (ab_fit_options.stage_check): 1 where the fit cannot win. */
int dx_race_stage_check(void *user, double cost, double horizon_s, int converged);
/* fo's race entry, or NULL if fo is in no race. */
dx_race_entry *dx_race_entry_of(const ab_fit_options *fo);
/* Could a fit that ends at cost on the whole recording still win? */
int dx_race_could_win_from(const ab_fit_options *fo, double cost);
/* Before another fit of the same entry; whether its last fit was stopped. */
void dx_race_rearm(const ab_fit_options *fo);
int dx_race_stopped(const ab_fit_options *fo);
void dx_fit_change(const dx_env *env, const dx_model *current, const dx_change *ch, dx_candidate *c,
                   ab_fit **out);
/* The race (race.c): n changes of `cur` fitted on n_threads in the order
 * given (NULL: as they come), each stopped where it can no longer win against those finished
 * (so_far: significant candidates of the round fitted before, or NULL). */
void dx_race_all(const dx_env *env, const dx_model *cur, int n_threads, int n, const int *order,
                 const dx_change *ch, dx_candidate *c, ab_fit **fits, const dx_round *so_far);
/* Order of candidates by score, best first. */
void dx_by_score(const dx_candidate *c, int n, int *order);
/* One Gauss-Newton step of the change's new parameters (and the model's
 * own), predicted from one simulation, to rank changes before fitting
 * them: c->linear_gain, the share of chi^2 it removes on the whole
 * recording; c->linear_rank, the log of the chi^2 it leaves there (lower
 * is better; comparable across the models changed, since all are judged
 * on the same data); NAN if the run fails. */
void dx_rank_change(const dx_env *env, const dx_model *current, dx_change *ch, dx_candidate *c);

/* Where correction family's terms start (generic_start.c): 0 for linear
 * terms, a share of the run for the others, ch's scanned value (if any)
 * for the scanned one. dx_generic_scan sets that value in ch and d: the
 * best of a scan across the run by the Gauss-Newton step of the family's
 * linear terms (d holds the family at its starts). */
int dx_generic_scanned(int family);
/* The design key of correction coefficient j, correction.cj. */
void dx_correction_key(int j, char *key, size_t size);
int dx_generic_start(ab_ctx *ctx, ab_design *d, int family, const dx_change *ch);
int dx_generic_scan(const dx_env *env, ab_ctx *ctx, ab_design *d, int family, dx_change *ch);
/* Has fit f's correction of a family with a scanned term the form the
 * family means (its moment inside the run, its width short of a share of
 * it)? If not, why says so. */
int dx_generic_form_ok(int family, const ab_fit *f, char *why, size_t why_size);
/* Fill c with fit f judged against the model `current` (what dx_fit_change
 * does after its fit; also used to judge an effect already in the model
 * against the model without it). */
void dx_describe(const dx_model *current, const dx_change *ch, const ab_fit *f, dx_candidate *c);
/* The share of current's chi^2 above its floor that a model of chi^2 chi2
 * removes (NAN when current is at its floor). */
double dx_share_explained(const dx_model *current, double chi2);
/* How far c's size moved from where it started (c->magnitude >= 0; judge.c). */
double dx_size_moved(const dx_candidate *c);
/* Did named candidate c leave its size within DX_UNMOVED_SIGMAS standard
 * errors of where it started (0 for a new effect, the design's value for a
 * refit)? 0 for a correction or an effect without a size. On the two-ball
 * spindle with a 20 um race eccentricity, race lobes at 0.04 +- 0.12 um
 * and virtual_mass_values at C_A 2.002 +- 0.048 (the design's 2) each
 * lowered BIC by 1.7e4-1.9e4 by moving the eccentricity, and were added. */
#define DX_UNMOVED_SIGMAS 2.0
int dx_size_unmoved(const dx_candidate *c);
/* A candidate added only where it reaches the floor (a refit of a design's
 * values, or an effect the table marks completes_only: dx_significant). */
int dx_completes_only(const dx_candidate *c);
/* Did c's fit reach its own floor (within adequate_excess)? */
int dx_at_floor(const dx_candidate *c, const dx_options *o);
/* Is c a significant improvement over a model of chi^2 current_chi2? */
int dx_significant(const dx_candidate *c, const dx_options *o, double current_chi2);
void dx_model_adopt(dx_model *m, ab_fit *fit, const ab_fit *keep);
void dx_model_set_misfit(dx_model *m, const dx_mismatch *located);
/* dx_locate of the model's fit into out, and its misfit from it. */
int dx_model_locate(ab_ctx *ctx, dx_model *m, double adequate_excess, dx_mismatch *out);
double dx_floor_chi2(const ab_fit *fit);
/* A correction's coefficients in fit f tested together: the Wald
 * statistic on their covariance as the normal z of its p-value (judge.c;
 * NAN when f has none the fit resolves). */
double dx_correction_joint_z(const ab_fit *f);

/* The parameters a candidate's fit will free (names[n], at their values in
 * the design scanned), for a scan that ranks its points by one
 * Gauss-Newton step; horizon_s is the scan's own. */
typedef struct dx_scan_params {
  int n;
  const char *names[AB_FIT_MAX_PARAMS];
  double horizon_s;
} dx_scan_params;

/* Global scan of effect e's parameters on d (scan.c): sets d to the best
 * point, returns its 1/2 chi^2 (NAN: no scan or none simulated). If the
 * scan has an axis the fit does not move (a lobe order) and alt and sp are
 * not NULL, the best point of each value on that axis within
 * DX_RUNNER_UP_RATIO of the best cost is ranked by one Gauss-Newton step
 * over sp's parameters: d stays at the grid's best, alt[0 .. *n_alt - 1]
 * become copies of d at the other values, best-ranked first (at most
 * DX_MAX_ALTERNATIVES; the caller destroys them). */
#define DX_MAX_ALTERNATIVES 4
/* Does e's scan have an axis its fit does not move (a lobe order)? */
int dx_effect_fixed_axis(const dx_effect *e);
double dx_scan(const dx_env *env, const dx_effect *e, ab_ctx *ctx, ab_design *d, const dx_scan_params *sp,
               ab_design **alt, int *n_alt);
#define DX_RUNNER_UP_RATIO 3.0

/* The verdict (verdict.c). */
void dx_write_verdict(dx_result *r);
/* The generic correction's description and shape (generic.c). */
void dx_generic_describe(const ab_fit *fit, int family, const dx_candidate *c, dx_generic *g);
/* Its terms, standard errors and shape as fit holds them: the final model's,
 * once named effects beside it were removed and the model refitted. */
void dx_generic_read_fit(const ab_fit *fit, dx_generic *g);

#endif
