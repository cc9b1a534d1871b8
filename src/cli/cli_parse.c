/* cli_parse.c -- one option parser for every subcommand: the common
 * options (--set, --json, --report, --threads, --help) live in one table
 * here, each command adds its own; lists, counts and numbers; the clock. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* getopt_long values of the common options: above any char a command uses. */
enum { OPT_SET = 1000, OPT_JSON, OPT_REPORT, OPT_THREADS, OPT_HELP };

static const struct common_option {
  unsigned flag;
  struct option opt;
} common_options[] = {
    {CLI_OPT_SET, {"set", required_argument, 0, OPT_SET}},
    {CLI_OPT_JSON, {"json", no_argument, 0, OPT_JSON}},
    {CLI_OPT_REPORT, {"report", required_argument, 0, OPT_REPORT}},
    {CLI_OPT_THREADS, {"threads", required_argument, 0, OPT_THREADS}},
    {0, {"help", no_argument, 0, OPT_HELP}}, /* every command */
};
#define N_COMMON (sizeof common_options / sizeof common_options[0])
#define MAX_OWN 32
#define MAX_THREADS 4096

/* The common options of s followed by its own, into table (ends {0}). */
static void build_table(const cli_spec *s, struct option *table) {
  int k = 0;
  for (size_t i = 0; i < N_COMMON; i++)
    if (!common_options[i].flag || (s->common & common_options[i].flag)) table[k++] = common_options[i].opt;
  for (int i = 0; s->own && s->own[i].name && i < MAX_OWN; i++) table[k++] = s->own[i];
  table[k] = (struct option){0, 0, 0, 0};
}

static int common_option(const cli_spec *s, int val, const char *arg, cli_common *c) {
  switch (val) {
  case OPT_SET: return cli_add_set(&c->sets, arg, s->cmd);
  case OPT_JSON: c->json = 1; return CLI_OK;
  case OPT_REPORT: c->report = arg; return CLI_OK;
  case OPT_THREADS: return cli_parse_count(s->cmd, "--threads", arg, 1, MAX_THREADS, &c->n_threads);
  default: fputs(s->help, stdout); return CLI_HELP;
  }
}

int cli_parse(const cli_spec *s, int argc, char **argv, cli_common *c, int *first) {
  struct option table[N_COMMON + MAX_OWN + 1];
  build_table(s, table);
  memset(c, 0, sizeof *c);
  optind = 1;
  opterr = 0; /* our own message below names the command */
  int val;
  while ((val = getopt_long(argc, argv, "", table, NULL)) != -1) {
    int rc;
    if (val == '?') /* getopt_long's two failures: an unknown option, a missing argument */
      return cli_usage(s->cmd, "unknown option, or option without its argument: '%s'",
                       argv[optind - 1] ? argv[optind - 1] : "");
    if (val >= OPT_SET) rc = common_option(s, val, optarg, c);
    else rc = s->on_option ? s->on_option(s->user, val, optarg) : CLI_USAGE;
    if (rc) return rc;
  }
  if (argc - optind != s->n_operands) return cli_usage(s->cmd, "expected %s", s->operands);
  *first = optind;
  return CLI_OK;
}

/* ---- values ---------------------------------------------------------------------- */

int cli_add_set(cli_sets *s, const char *assignment, const char *cmd) {
  if (s->n == CLI_MAX_SETS) return cli_usage(cmd, "at most %d --set options", CLI_MAX_SETS);
  s->item[s->n++] = assignment;
  return CLI_OK;
}

int cli_number(const char *cmd, const char *option, const char *text, double *out) {
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !isfinite(v))
    return cli_usage(cmd, "%s: '%s' is not a number", option, text);
  *out = v;
  return CLI_OK;
}

int cli_geometry_tol(const char *cmd, const char *text, double *out) {
  if (cli_number(cmd, "--geometry-tol", text, out) != CLI_OK) return CLI_USAGE;
  return *out >= 0 && *out < 0.5 ? CLI_OK : cli_usage(cmd, "--geometry-tol must be in [0, 0.5)");
}

int cli_parse_count(const char *cmd, const char *option, const char *text, int lo, int hi, int *out) {
  double v = NAN;
  if (cli_number(cmd, option, text, &v) != CLI_OK) return CLI_USAGE;
  if (!(v >= lo && v <= hi && v == floor(v)))
    return cli_usage(cmd, "%s: '%s' is not a whole number in %d..%d", option, text, lo, hi);
  *out = (int)v;
  return CLI_OK;
}

int cli_parse_list(const char *cmd, const char *option, const char *text, int max, double *v, int *n) {
  char buf[512];
  if (snprintf(buf, sizeof buf, "%s", text) >= (int)sizeof buf)
    return cli_usage(cmd, "%s: list too long", option);
  *n = 0;
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    if (*n == max) return cli_usage(cmd, "%s: at most %d values", option, max);
    if (cli_number(cmd, option, tok, &v[*n]) != CLI_OK) return CLI_USAGE;
    if (!(v[*n] > 0)) return cli_usage(cmd, "%s: %s is not positive", option, tok);
    (*n)++;
  }
  return *n ? CLI_OK : cli_usage(cmd, "%s: no value", option);
}

int cli_parse_names(const char *cmd, const char *option, char *buf, int max, const char **names, int *n) {
  *n = 0;
  for (char *save = NULL, *k = strtok_r(buf, ",", &save); k; k = strtok_r(NULL, ",", &save)) {
    while (*k == ' ') k++;
    size_t len = strlen(k);
    while (len && k[len - 1] == ' ') k[--len] = '\0';
    if (!*k) continue;
    if (*n == max) return cli_usage(cmd, "%s: at most %d names", option, max);
    names[(*n)++] = k;
  }
  return *n ? CLI_OK : cli_usage(cmd, "%s: no name given", option);
}

