/* pareto_report.h -- the fluid design reports: one self-contained HTML page
 * (inline SVG, no network) for `autobal optimise --report` and one for
 * `autobal sweep --report`.
 *
 * The optimise page shows the fronts in objective space with the catalogue
 * fluids and the knee marked, the design space (density against viscosity)
 * coloured by each objective, run-ups of the knee and the front's ends, and
 * the front as a table. Making it runs a few more simulations (the run-ups,
 * and each tabulated point at 0.9 and 1.1 times its viscosity), in
 * parallel with n_threads (0: OpenMP's default). Output depends only on
 * the inputs.
 */
#ifndef AB_REPORT_PARETO_REPORT_H
#define AB_REPORT_PARETO_REPORT_H

#include "design/optimise.h"

/* The optimise page as malloc'd HTML in *html (caller frees). cat may be
 * NULL. command is shown in the footer. */
int rp_pareto_optimise_html(ab_ctx *ctx, const char *design_path, const char *command,
                            const dsg_study *s, const dsg_catalogue *cat, int n_threads,
                            char **html);
/* The same written atomically to file. */
int rp_pareto_optimise_report(ab_ctx *ctx, const char *file, const char *design_path,
                              const char *command, const dsg_study *s, const dsg_catalogue *cat,
                              int n_threads);

/* The sweep page: every catalogue fluid at each of n problems. */
int rp_pareto_sweep_html(ab_ctx *ctx, const char *design_path, const char *command, int n,
                         const dsg_problem *pb, const dsg_sweep *sw, const dsg_catalogue *cat,
                         int n_threads, char **html);
int rp_pareto_sweep_report(ab_ctx *ctx, const char *file, const char *design_path,
                           const char *command, int n, const dsg_problem *pb, const dsg_sweep *sw,
                           const dsg_catalogue *cat, int n_threads);

#endif
