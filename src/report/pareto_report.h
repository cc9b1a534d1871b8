/* pareto_report.h -- the fluid design reports: one self-contained HTML page
 * (inline SVG, no network) for `autobal optimise --report` and one for
 * `autobal sweep --report`.
 *
 * The optimise page shows the fronts in objective space with the catalogue
 * fluids and the knee marked, the design space (density against viscosity)
 * coloured by each objective, run-ups of the knee and the front's ends, and
 * the front as a table. The pages only draw: the run-ups and the tabulated
 * points at 0.9 and 1.1 times their viscosity are simulated beforehand by
 * dsg_study_shown_run / dsg_traces_run (design/report_runs.h) and handed
 * in. Output depends only on the inputs.
 */
#ifndef AB_REPORT_PARETO_REPORT_H
#define AB_REPORT_PARETO_REPORT_H

#include "design/optimise.h"
#include "design/report_runs.h"

/* The optimise page as malloc'd HTML in *html (caller frees); shown is
 * dsg_study_shown_run of s. cat may be NULL. command is shown in the
 * footer. */
int rp_pareto_optimise_html(ab_ctx *ctx, const char *design_path, const char *command,
                            const dsg_study *s, const dsg_study_shown *shown,
                            const dsg_catalogue *cat, char **html);
/* The same written atomically to file. */
int rp_pareto_optimise_report(ab_ctx *ctx, const char *file, const char *design_path,
                              const char *command, const dsg_study *s, const dsg_study_shown *shown,
                              const dsg_catalogue *cat);

/* The sweep page: every catalogue fluid at each of n problems; traces[i]
 * is dsg_traces_run of sweep i (its points, front and knee). */
int rp_pareto_sweep_html(ab_ctx *ctx, const char *design_path, const char *command, int n,
                         const dsg_problem *pb, const dsg_sweep *sw, const dsg_traces *traces,
                         const dsg_catalogue *cat, char **html);
int rp_pareto_sweep_report(ab_ctx *ctx, const char *file, const char *design_path,
                           const char *command, int n, const dsg_problem *pb, const dsg_sweep *sw,
                           const dsg_traces *traces, const dsg_catalogue *cat);

#endif
