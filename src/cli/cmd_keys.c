/* cmd_keys.c -- `autobal keys`: the design-file schema, documented. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

int cmd_keys(int argc, char **argv) {
  int markdown = argc > 1 && strcmp(argv[1], "--markdown") == 0;
  if (argc > 1 && strcmp(argv[1], "--help") == 0) {
    puts("usage: autobal keys [--markdown]\n\nEvery key a design file may hold: type, default, meaning.");
    return CLI_OK;
  }
  char def[64];
  if (markdown) puts("| key | type | default | meaning |\n|---|---|---|---|");
  for (int i = 0; i < ab_schema_count(); i++) {
    const char *name = ab_schema_name(i);
    if (strncmp(name, "balls.", 6) == 0 && name[6] != '0') continue; /* one ball shows the pattern */
    ab_schema_default(i, def, sizeof def);
    if (markdown) printf("| `%s` | %s | %s | %s |\n", name, ab_schema_type(i), def, ab_schema_doc(i));
    else printf("%-38s %-8s %-12s %s\n", name, ab_schema_type(i), def, ab_schema_doc(i));
  }
  return CLI_OK;
}
