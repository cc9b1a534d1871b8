/* html.h -- one self-contained HTML report page, built up block by block.
 *
 * The page has inline CSS only and a Content-Security-Policy that forbids
 * every fetch, so it opens the same offline, from e-mail or from an archive.
 * Text arguments are HTML-escaped unless the function says "trusted".
 * Blocks appear in call order, except key/value pairs, which are gathered
 * into summary cards at the top of the page.
 *
 * Functions returning int give 0 on success and -1 on a bad argument or when
 * memory runs out (the page is then unchanged).  Output is deterministic:
 * no timestamps, nothing from the environment.
 */
#ifndef AB_REPORT_HTML_H
#define AB_REPORT_HTML_H

#include <stddef.h>

#include "autobal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rp_html rp_html;

/* New page titled title (NULL: "Report"). NULL on out-of-memory. */
rp_html *rp_html_create(const char *title);
void rp_html_destroy(rp_html *h); /* NULL-safe */

/* Section heading; level 1..6 (clamped; the page title is the only h1 by
 * convention, so sections usually use 2). */
int rp_html_heading(rp_html *h, int level, const char *text);
int rp_html_paragraph(rp_html *h, const char *text);
/* Trusted snippet copied verbatim. */
int rp_html_raw(rp_html *h, const char *html);
/* Inline figure: trusted svg (e.g. from rp_plot_svg), escaped caption
 * (NULL: none). */
int rp_html_svg(rp_html *h, const char *svg, const char *caption);
/* Table of nrows x ncols cells, row-major; header (ncols entries) and
 * caption may be NULL, NULL cells print empty.  Cells that parse as numbers
 * are right-aligned in tabular figures. */
int rp_html_table(rp_html *h, const char *caption, int ncols, const char *const *header, int nrows,
                  const char *const *cells);
/* Summary card "key: value" shown at the top of the page. */
int rp_html_keyvalue(rp_html *h, const char *key, const char *value);
/* The design review's warnings (ab_design_review) under a "Warnings"
 * heading; nothing when there are none. */
int rp_html_design_warnings(rp_html *h, const ab_design *d);

/* The whole page; malloc'd, caller frees.  NULL on out-of-memory. */
char *rp_html_string(const rp_html *h);

/* Replace path with len bytes of data so readers see the old file or the
 * new one, never a mix: write "path.tmp.XXXXXX" beside it (mkstemp), fsync,
 * rename over path.  A new file gets mode 0644, a replaced one keeps its
 * mode.  On failure the temporary is removed, path is untouched, err (if
 * errlen > 0) holds "path: reason", and -1 is returned; 0 on success. */
int rp_write_file_atomic(const char *path, const char *data, size_t len, char *err, size_t errlen);
/* rp_html_string + rp_write_file_atomic. */
int rp_html_write(const rp_html *h, const char *path, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
