/* cmd_keys.c -- `autobal keys`: the design-file schema, documented. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char *help =
    "usage: autobal keys [--markdown]\n\n"
    "Every key a design file may hold: type, default, meaning.\n";

static int on_option(void *user, int val, const char *arg) {
  (void)val, (void)arg;
  *(int *)user = 1;
  return CLI_OK;
}

int cmd_keys(int argc, char **argv) {
  int markdown = 0;
  static const struct option own[] = {{"markdown", no_argument, 0, 'm'}, {0, 0, 0, 0}};
  cli_spec spec = {"keys", help, 0, own, on_option, &markdown, 0, "no arguments"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc) return rc == CLI_HELP ? CLI_OK : rc;
  char def[64];
  if (markdown) puts("| key | type | default | meaning |\n|---|---|---|---|");
  for (int i = 0; i < ab_schema_count(); i++) {
    const char *name = ab_schema_name(i);
    if (strncmp(name, "balls.", 6) == 0 && name[6] != '0') continue; /* one ball shows the pattern */
    ab_schema_default(i, def, sizeof def);
    if (markdown) printf("| `%s` | %s | %s | %s |\n", name, ab_schema_type(i), def, ab_schema_doc(i));
    else printf("%-38s %-8s %-12s %s\n", name, ab_schema_type(i), def, ab_schema_doc(i));
  }
  return CLI_OK; /* write errors are caught when main closes stdout */
}
