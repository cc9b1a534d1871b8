/* html.c -- self-contained HTML report pages and atomic file replacement.
 *
 * A page is two growing text buffers: the summary cards and the body, each
 * holding finished, escaped HTML; rp_html_string wraps them in the fixed
 * head (inline CSS, CSP that blocks all fetches).  A failed call leaves both
 * buffers as they were: blocks are formatted into a scratch buffer first.
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fsync, fchmod, O_DIRECTORY */

#include "html.h"
#include "text_buf.h"

#include "core/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef rp_text hbuf;

struct rp_html {
  char *title;
  hbuf cards, body;
};

/* Appends the scratch buffer to dst, or reports failure leaving dst as is. */
static int commit(hbuf *dst, hbuf *tmp) {
  int ok = !tmp->oom;
  if (ok && tmp->len) {
    rp_text_put(dst, tmp->s, tmp->len);
    ok = !dst->oom;
    if (!ok) dst->oom = 0; /* rp_text_put() appends nothing when it fails */
  }
  free(tmp->s);
  return ok ? 0 : -1;
}

rp_html *rp_html_create(const char *title) {
  rp_html *h = calloc(1, sizeof *h);
  if (!h) return NULL;
  if (!title) title = "Report";
  h->title = malloc(strlen(title) + 1);
  if (!h->title) {
    free(h);
    return NULL;
  }
  strcpy(h->title, title);
  return h;
}

void rp_html_destroy(rp_html *h) {
  if (!h) return;
  free(h->title), free(h->cards.s), free(h->body.s), free(h);
}

int rp_html_heading(rp_html *h, int level, const char *text) {
  if (!h || !text) return -1;
  level = level < 1 ? 1 : level > 6 ? 6 : level;
  char tag[8];
  snprintf(tag, sizeof tag, "h%d>", level);
  hbuf t = {0};
  rp_text_put(&t, "<", 1), rp_text_puts(&t, tag), rp_text_put_escaped(&t, text), rp_text_put(&t, "</", 2), rp_text_puts(&t, tag),
      rp_text_put(&t, "\n", 1);
  return commit(&h->body, &t);
}

int rp_html_paragraph(rp_html *h, const char *text) {
  if (!h || !text) return -1;
  hbuf t = {0};
  rp_text_puts(&t, "<p>"), rp_text_put_escaped(&t, text), rp_text_puts(&t, "</p>\n");
  return commit(&h->body, &t);
}

int rp_html_raw(rp_html *h, const char *html) {
  if (!h || !html) return -1;
  hbuf t = {0};
  rp_text_puts(&t, html), rp_text_put(&t, "\n", 1);
  return commit(&h->body, &t);
}

int rp_html_svg(rp_html *h, const char *svg, const char *caption) {
  if (!h || !svg) return -1;
  hbuf t = {0};
  rp_text_puts(&t, "<figure>\n"), rp_text_puts(&t, svg), rp_text_put(&t, "\n", 1);
  if (caption && *caption)
    rp_text_puts(&t, "<figcaption>"), rp_text_put_escaped(&t, caption), rp_text_puts(&t, "</figcaption>\n");
  rp_text_puts(&t, "</figure>\n");
  return commit(&h->body, &t);
}

/* A number, optionally signed, with decimals, exponent or a trailing '%'. */
static int is_number(const char *s) {
  if (!s) return 0;
  while (*s == ' ') s++;
  if (*s == '+' || *s == '-') s++;
  int digits = 0;
  while ((*s >= '0' && *s <= '9') || *s == '.') digits += *s++ != '.';
  if (!digits) return 0;
  if (*s == 'e' || *s == 'E') {
    s++;
    if (*s == '+' || *s == '-') s++;
    if (!(*s >= '0' && *s <= '9')) return 0;
    while (*s >= '0' && *s <= '9') s++;
  }
  if (*s == '%') s++;
  while (*s == ' ') s++;
  return *s == '\0';
}

int rp_html_table(rp_html *h, const char *caption, int ncols, const char *const *header, int nrows,
                  const char *const *cells) {
  if (!h || ncols < 1 || nrows < 0 || (nrows > 0 && !cells)) return -1;
  char *num = calloc((size_t)ncols, 1); /* column holds only numbers: align right */
  if (!num) return -1;
  for (int c = 0; c < ncols; c++) {
    int any = 0, all = 1;
    for (int r = 0; r < nrows; r++) {
      const char *v = cells[(size_t)r * (size_t)ncols + (size_t)c];
      if (v && *v) any = 1, all = all && is_number(v);
    }
    num[c] = (char)(any && all);
  }
  hbuf t = {0};
  rp_text_puts(&t, "<div class=\"tbl\"><table>\n");
  if (caption && *caption) rp_text_puts(&t, "<caption>"), rp_text_put_escaped(&t, caption), rp_text_puts(&t, "</caption>\n");
  if (header) {
    rp_text_puts(&t, "<thead><tr>");
    for (int c = 0; c < ncols; c++)
      rp_text_puts(&t, num[c] ? "<th class=\"num\">" : "<th>"), rp_text_put_escaped(&t, header[c]), rp_text_puts(&t, "</th>");
    rp_text_puts(&t, "</tr></thead>\n");
  }
  rp_text_puts(&t, "<tbody>\n");
  for (int r = 0; r < nrows; r++) {
    rp_text_puts(&t, "<tr>");
    for (int c = 0; c < ncols; c++) {
      rp_text_puts(&t, num[c] ? "<td class=\"num\">" : "<td>");
      rp_text_put_escaped(&t, cells[(size_t)r * (size_t)ncols + (size_t)c]);
      rp_text_puts(&t, "</td>");
    }
    rp_text_puts(&t, "</tr>\n");
  }
  rp_text_puts(&t, "</tbody></table></div>\n");
  free(num);
  return commit(&h->body, &t);
}

int rp_html_keyvalue(rp_html *h, const char *key, const char *value) {
  if (!h || !key) return -1;
  hbuf t = {0};
  rp_text_puts(&t, "<div class=\"card\"><div class=\"k\">"), rp_text_put_escaped(&t, key);
  rp_text_puts(&t, "</div><div class=\"v\">"), rp_text_put_escaped(&t, value), rp_text_puts(&t, "</div></div>\n");
  return commit(&h->cards, &t);
}

static const char CSS[] =
    ":root{--fg:#1f2328;--muted:#5b6570;--line:#d9dee4;--bg:#f4f6f8;--accent:#0072B2}\n"
    "*{box-sizing:border-box}\n"
    "body{margin:0;background:var(--bg);color:var(--fg);font:15px/1.55 Inter,'Segoe UI',Roboto,"
    "'Helvetica Neue',Arial,'Liberation Sans','DejaVu Sans',sans-serif}\n"
    "main{max-width:1100px;margin:0 auto;padding:28px 28px 40px}\n"
    "header{border-bottom:3px solid var(--accent);margin:0 0 22px;padding:0 0 10px}\n"
    "h1{font-size:26px;line-height:1.25;margin:0;font-weight:650;letter-spacing:-.01em}\n"
    "h2{font-size:19px;margin:34px 0 12px;padding:0 0 6px;border-bottom:1px solid var(--line)}\n"
    "h3{font-size:16px;margin:24px 0 8px}h4,h5,h6{font-size:15px;margin:18px 0 6px}\n"
    "p{margin:8px 0 14px;max-width:85ch}\n"
    ".cards{display:grid;grid-template-columns:repeat(auto-fill,minmax(180px,1fr));gap:12px;"
    "margin:0 0 26px}\n"
    ".card{background:#fff;border:1px solid var(--line);border-left:4px solid var(--accent);"
    "border-radius:8px;padding:10px 14px}\n"
    ".card .k{font-size:12px;text-transform:uppercase;letter-spacing:.05em;color:var(--muted)}\n"
    ".card .v{font-size:20px;font-weight:600;font-variant-numeric:tabular-nums;"
    "overflow-wrap:anywhere}\n"
    "figure{margin:16px 0 26px;background:#fff;border:1px solid var(--line);border-radius:8px;"
    "padding:14px 14px 10px}\n"
    "figure svg{display:block;max-width:100%;height:auto;margin:0 auto}\n"
    "figcaption{color:var(--muted);font-size:13.5px;margin:8px 4px 0}\n"
    ".tbl{overflow-x:auto;margin:14px 0 26px}\n"
    "table{border-collapse:collapse;background:#fff;border:1px solid var(--line);font-size:14px}\n"
    "caption{text-align:left;color:var(--muted);font-size:13.5px;padding:0 0 6px}\n"
    "th,td{padding:6px 14px;border-bottom:1px solid #e8ecf0;text-align:left}\n"
    "th{background:#eaeff4;font-weight:600}\n"
    "tbody tr:nth-child(even){background:#f7f9fb}\n"
    ".num{text-align:right;font-variant-numeric:tabular-nums}\n"
    "footer{margin-top:36px;color:var(--muted);font-size:12.5px}\n"
    "@media print{body{background:#fff}figure,table{break-inside:avoid}}\n";

char *rp_html_string(const rp_html *h) {
  if (!h) return NULL;
  hbuf t = {0};
  rp_text_puts(&t,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
        "style-src 'unsafe-inline'; img-src data:\">\n<title>");
  rp_text_put_escaped(&t, h->title);
  rp_text_puts(&t, "</title>\n<style>\n"), rp_text_puts(&t, CSS),
      rp_text_puts(&t, "</style>\n</head>\n<body>\n<main>\n");
  rp_text_puts(&t, "<header><h1>"), rp_text_put_escaped(&t, h->title), rp_text_puts(&t, "</h1></header>\n");
  if (h->cards.len)
    rp_text_puts(&t, "<section class=\"cards\">\n"), rp_text_puts(&t, h->cards.s), rp_text_puts(&t, "</section>\n");
  if (h->body.len) rp_text_puts(&t, h->body.s);
  rp_text_puts(&t, "<footer>Generated by autobal.</footer>\n</main>\n</body>\n</html>\n");
  if (t.oom) {
    free(t.s);
    return NULL;
  }
  return t.s;
}

static void set_err(char *err, size_t errlen, const char *path, int e) {
  if (err && errlen) snprintf(err, errlen, "%s: %s", path ? path : "(null)", strerror(e));
}

/* One implementation of atomic writes serves the whole project. */
int rp_write_file_atomic(const char *path, const char *data, size_t len, char *err, size_t errlen) {
  ab_ctx ctx = {0};
  if (ab_file_write_atomic(&ctx, path, data, len) == AB_OK) return 0;
  if (err && errlen) snprintf(err, errlen, "%s", ctx.errmsg);
  return -1;
}

int rp_html_write(const rp_html *h, const char *path, char *err, size_t errlen) {
  char *s = rp_html_string(h);
  if (!s) {
    set_err(err, errlen, path, h ? ENOMEM : EINVAL);
    return -1;
  }
  int rc = rp_write_file_atomic(path, s, strlen(s), err, errlen);
  free(s);
  return rc;
}

int rp_html_design_warnings(rp_html *h, const ab_design *d) {
  int n = ab_design_n_warnings(d), rc = 0;
  if (n == 0) return 0;
  rc |= rp_html_heading(h, 2, "Warnings");
  for (int i = 0; i < n; i++) rc |= rp_html_paragraph(h, ab_design_warning(d, i));
  return rc;
}
