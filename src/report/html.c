/* html.c -- self-contained HTML report pages and atomic file replacement.
 *
 * A page is two growing text buffers: the summary cards and the body, each
 * holding finished, escaped HTML; rp_html_string wraps them in the fixed
 * head (inline CSS, CSP that blocks all fetches).  A failed call leaves both
 * buffers as they were: blocks are formatted into a scratch buffer first.
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fsync, fchmod, O_DIRECTORY */

#include "html.h"

#include "core/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct {
  char *s;
  size_t len, cap;
  int oom; /* sticky: once set, nothing more is appended */
} hbuf;

struct rp_html {
  char *title;
  hbuf cards, body;
};

static void put(hbuf *b, const char *s, size_t n) {
  if (b->oom) return;
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + n + 1) cap *= 2;
    char *t = realloc(b->s, cap);
    if (!t) {
      b->oom = 1;
      return;
    }
    b->s = t;
    b->cap = cap;
  }
  memcpy(b->s + b->len, s, n);
  b->len += n;
  b->s[b->len] = '\0';
}

static void puts_(hbuf *b, const char *s) {
  if (s) put(b, s, strlen(s));
}

/* Escaped text; control characters other than tab/newline are dropped
 * because HTML parsers treat them as errors. */
static void put_esc(hbuf *b, const char *s) {
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '&')
      put(b, "&amp;", 5);
    else if (c == '<')
      put(b, "&lt;", 4);
    else if (c == '>')
      put(b, "&gt;", 4);
    else if (c == '"')
      put(b, "&quot;", 6);
    else if (c == '\'')
      put(b, "&#39;", 5);
    else if (c >= 0x20 || c == '\t' || c == '\n')
      put(b, s, 1);
  }
}

/* Appends the scratch buffer to dst, or reports failure leaving dst as is. */
static int commit(hbuf *dst, hbuf *tmp) {
  int ok = !tmp->oom;
  if (ok && tmp->len) {
    put(dst, tmp->s, tmp->len);
    ok = !dst->oom;
    if (!ok) dst->oom = 0; /* put() appends nothing when it fails */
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
  put(&t, "<", 1), puts_(&t, tag), put_esc(&t, text), put(&t, "</", 2), puts_(&t, tag),
      put(&t, "\n", 1);
  return commit(&h->body, &t);
}

int rp_html_paragraph(rp_html *h, const char *text) {
  if (!h || !text) return -1;
  hbuf t = {0};
  puts_(&t, "<p>"), put_esc(&t, text), puts_(&t, "</p>\n");
  return commit(&h->body, &t);
}

int rp_html_raw(rp_html *h, const char *html) {
  if (!h || !html) return -1;
  hbuf t = {0};
  puts_(&t, html), put(&t, "\n", 1);
  return commit(&h->body, &t);
}

int rp_html_svg(rp_html *h, const char *svg, const char *caption) {
  if (!h || !svg) return -1;
  hbuf t = {0};
  puts_(&t, "<figure>\n"), puts_(&t, svg), put(&t, "\n", 1);
  if (caption && *caption)
    puts_(&t, "<figcaption>"), put_esc(&t, caption), puts_(&t, "</figcaption>\n");
  puts_(&t, "</figure>\n");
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
  puts_(&t, "<div class=\"tbl\"><table>\n");
  if (caption && *caption) puts_(&t, "<caption>"), put_esc(&t, caption), puts_(&t, "</caption>\n");
  if (header) {
    puts_(&t, "<thead><tr>");
    for (int c = 0; c < ncols; c++)
      puts_(&t, num[c] ? "<th class=\"num\">" : "<th>"), put_esc(&t, header[c]), puts_(&t, "</th>");
    puts_(&t, "</tr></thead>\n");
  }
  puts_(&t, "<tbody>\n");
  for (int r = 0; r < nrows; r++) {
    puts_(&t, "<tr>");
    for (int c = 0; c < ncols; c++) {
      puts_(&t, num[c] ? "<td class=\"num\">" : "<td>");
      put_esc(&t, cells[(size_t)r * (size_t)ncols + (size_t)c]);
      puts_(&t, "</td>");
    }
    puts_(&t, "</tr>\n");
  }
  puts_(&t, "</tbody></table></div>\n");
  free(num);
  return commit(&h->body, &t);
}

int rp_html_keyvalue(rp_html *h, const char *key, const char *value) {
  if (!h || !key) return -1;
  hbuf t = {0};
  puts_(&t, "<div class=\"card\"><div class=\"k\">"), put_esc(&t, key);
  puts_(&t, "</div><div class=\"v\">"), put_esc(&t, value), puts_(&t, "</div></div>\n");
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
  puts_(&t,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
        "style-src 'unsafe-inline'; img-src data:\">\n<title>");
  put_esc(&t, h->title);
  puts_(&t, "</title>\n<style>\n"), puts_(&t, CSS),
      puts_(&t, "</style>\n</head>\n<body>\n<main>\n");
  puts_(&t, "<header><h1>"), put_esc(&t, h->title), puts_(&t, "</h1></header>\n");
  if (h->cards.len)
    puts_(&t, "<section class=\"cards\">\n"), puts_(&t, h->cards.s), puts_(&t, "</section>\n");
  if (h->body.len) puts_(&t, h->body.s);
  puts_(&t, "<footer>Generated by autobal.</footer>\n</main>\n</body>\n</html>\n");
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
