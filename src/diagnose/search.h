/* search.h -- the diagnosis loop's state and the steps its rounds share
 * (search_steps.c), for select.c (named effects, forward and backward),
 * generic_round.c (the correction families) and contained.c. Internal to
 * src/diagnose. */
#ifndef AB_DIAGNOSE_SEARCH_H
#define AB_DIAGNOSE_SEARCH_H

#include "core/progress.h"
#include "diagnose.h"

typedef struct dx_state {
  ab_ctx *ctx;
  dx_env env;
  dx_result *r;
  dx_model cur;
  int retired[DX_N_EFFECTS];        /* added, or replaced by an alternative */
  double previous_delta[DX_N_EFFECTS];
  int retried[DX_N_EFFECTS];        /* an effect that made the fit worse, given its second chance */
  int fitted_last[DX_N_EFFECTS];    /* its fit in the last named round ran to the end */
  dx_mismatch located;              /* of the current model */
  int n_threads;
  int looking_ahead;                /* in the round fitted from a completing candidate (select.c) */
  int looked_ahead[DX_N_EFFECTS];   /* taken tentatively by a look-ahead that no effect completed */
} dx_state;

/* Progress lines go to the fit options' callback, as the fits' own do (a
 * macro: the arguments are passed on to the shared printf-style helper). */
#define progress(st, ...) \
  ab_progressf((st)->env.o->fit.progress, (st)->env.o->fit.progress_user, __VA_ARGS__)

/* Fit n changes of the current model in parallel. */
void dx_search_fit_all(dx_state *st, int n, const dx_change *ch, dx_candidate *c, ab_fit **fits);
/* ... as a race (race.c), in the order given (NULL: as they come). */
void dx_search_race_all(dx_state *st, int n, const int *order, const dx_change *ch, dx_candidate *c, ab_fit **fits,
                        const dx_round *so_far);
/* The round's best significant candidate, or -1. */
int dx_search_choose(const dx_state *st, dx_round *round);
/* The changes again[0..k) of the round's slots pick[], raced against its
 * fits; a slot takes the new fit where its old one did not run or ends
 * worse. */
void dx_search_race_again(dx_state *st, dx_round *round, int k, const int *pick, const dx_change *again,
                          ab_fit **fits);
/* Locate the current model's mismatch again. */
int dx_search_relocate(dx_state *st);
/* Slot of named effect `effect` in r->added[], or -1. */
int dx_search_added_slot(const dx_result *r, int effect);
/* Take an added effect out of the result (delta_bic: what its removal cost). */
void dx_search_drop_added(dx_result *r, int effect, double delta_bic);
/* A container in the current model whose extra size no longer holds,
 * replaced by the effect it contains where that does as well (contained.c);
 * 1 if one was. */
int dx_search_demote_containers(dx_state *st, int *status);
/* Can named effect e be a candidate in a model of design d, and is it then
 * a refit of the design's values (*refit: the design has it on, or it is
 * always in the model)? */
int dx_search_candidate_kind(const dx_state *st, const ab_design *d, int e, int *refit);
/* Adopt the chosen named candidate c (both effects of a pair) and its fit,
 * which the model takes (*fit becomes NULL). */
void dx_search_take_named(dx_state *st, const dx_candidate *c, ab_fit **fit);
/* The round of pairs of laws (pairs.c), on the current model or on the
 * base one (on_base: a pair taken replaces the named effects); returns 1
 * if a pair was added. */
int dx_forward_pairs(dx_state *st, int on_base, int *status);
/* A new round of the given kind, or NULL when there are DX_MAX_ROUNDS. */
dx_round *dx_search_new_round(dx_state *st, int kind);
/* The generic round (generic_round.c): returns 1 if a correction was added. */
int dx_forward_generic(dx_state *st, int *status);
/* The challenge of named effects whose size the recording does not show,
 * or that leave the model at the edge of its floor (generic_round.c): 1
 * if a correction on the base model replaced them. */
int dx_challenge_unsure(dx_state *st, int *status);

#endif
