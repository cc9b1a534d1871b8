/* diagnose.h -- what a fitted model leaves out of a recording, found.
 *
 * A diagnosis fits the design's model, locates where its residual is
 * systematic (phase of the run-up, time windows, share of the residual),
 * names every effect of MODEL.md §4 (and the drag-law and friction-model
 * changes) the design leaves off with the signature it would leave, fits
 * each switched on, compares by BIC and a likelihood-ratio test, adds the
 * best significant one and repeats until none is. Prefix dx_.
 */
#ifndef AB_DIAGNOSE_H
#define AB_DIAGNOSE_H

#include "autobal.h"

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

#define DX_MAX_WINDOWS 32
#define DX_MAX_ADDED 4
#define DX_N_EFFECTS 8

typedef struct dx_window {
  double t_start_s, t_end_s;
  int phase;    /* phase holding most of the window */
  double share; /* its share of the whole sum of squared residuals */
  double chi2_per_frame, runs_z;
} dx_window;

typedef struct dx_phase_stats {
  double t_start_s, t_end_s;
  long n_frames;
  double share;          /* of the sum of squared psi residuals */
  double chi2_per_frame; /* mean (r / sigma)^2: 1 for noise */
  double runs_z;         /* Wald-Wolfowitz runs test on residual signs; << 0: systematic */
  double lag1;           /* autocorrelation of the residual at one frame */
  double harmonic[6];    /* amplitude of the residual on sin/cos(n psi), n = 1..6, rad */
  int systematic;
} dx_phase_stats;

typedef struct dx_mismatch {
  dx_phase_stats phase[DX_N_PHASES];
  int n_windows;
  dx_window window[DX_MAX_WINDOWS];
  double sigma_psi;
} dx_mismatch;

typedef struct dx_model_stats {
  double rms_angle_rad, rms_speed_rad_s, chi2, bic, aicc;
  int n_params;
  long n_frames;
} dx_model_stats;

typedef struct dx_candidate {
  const char *effect;      /* fixed names of issue 4 */
  const char *signature;   /* where and in which signal it shows */
  double score;            /* agreement of the signature with the located mismatch */
  int fitted;              /* 0 if its fit failed */
  char failure[256];
  dx_model_stats stats;
  double delta_bic;        /* candidate minus current model */
  double lr_p_value;       /* likelihood-ratio test (nested), or NAN */
  int n_params;
  int magnitude;           /* index of the effect's size parameter (nested), or -1 */
  char param_name[AB_FIT_MAX_PARAMS][64];
  double param_value[AB_FIT_MAX_PARAMS], param_stderr[AB_FIT_MAX_PARAMS];
} dx_candidate;

typedef struct dx_round {
  int n_candidates;
  dx_candidate candidate[DX_N_EFFECTS];
  int chosen; /* index in candidate[], or -1 */
} dx_round;

typedef struct dx_result {
  dx_model_stats base, final;
  dx_mismatch mismatch;       /* of the base model */
  dx_mismatch final_mismatch; /* of the final model */
  int n_rounds;
  dx_round round[DX_MAX_ADDED + 1];
  int n_added;
  dx_candidate added[DX_MAX_ADDED];
  char verdict[512];
  ab_fit *base_fit, *final_fit; /* owned */
  double wall_time_s;
  long n_fits;
} dx_result;

typedef struct dx_options {
  ab_fit_options fit;     /* for every fit (params = the base ones) */
  double bic_threshold;   /* an effect is added when Delta BIC < -this (10) */
  double p_threshold;     /* and, when nested, the LR test p < this (0.01) */
  double magnitude_sigmas;/* and its size more than this many standard errors (5) */
  int n_threads;
} dx_options;

void dx_options_default(dx_options *o);
int dx_diagnose(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const dx_options *o,
                dx_result *out);
void dx_result_free(dx_result *r);

/* Phases and systematic windows of a fit's psi residual (phases.c). */
int dx_locate(ab_ctx *ctx, const ab_fit *fit, dx_mismatch *out);
/* RMS, chi^2, BIC and AICc of a fit. */
void dx_model_stats_of(const ab_fit *fit, dx_model_stats *s);

/* The candidate effects (candidates.c). */
typedef struct dx_effect {
  const char *name;
  const char *signature;
  double phase_weight[DX_N_PHASES];
  int harmonic_evidence; /* lobes: periodic in n psi */
  int (*applicable)(const ab_design *d);
  /* switch the effect on with start values; fills the parameters to fit
   * beyond (or instead of) the base ones */
  int (*apply)(ab_ctx *ctx, ab_design *d, const dx_mismatch *m, int *n_extra,
               const char **extra, int *drops_mu);
  int nested; /* the base model is this one with a parameter fixed */
  int fresh;  /* fit it as afresh (from the acceleration phase, all starts):
                 a different law, or an effect too strong to start small */
} dx_effect;
extern const dx_effect dx_effects[DX_N_EFFECTS];

#endif
