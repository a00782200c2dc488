/* cli_args.c — option values shared by several commands (one parser per syntax). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "molang.h"

bool cli_parse_set(const char *arg, scn_override *o) {
  const char *eq = strchr(arg, '=');
  if (!eq || eq == arg) return false;
  char canon[256];
  if (mol_canonical_name(arg, (size_t)(eq - arg), canon, sizeof canon) < 0) return false;
  if (strncmp(canon, "query.", 6) != 0 && strncmp(canon, "variable.", 9) != 0) return false;
  o->name = strdup(canon);
  const char *v = eq + 1;
  size_t n = strlen(v);
  if (n >= 2 && v[0] == '\'' && v[n - 1] == '\'') {
    o->str = strndup(v + 1, n - 2);
    o->value = 0.0f;
    return o->name && o->str;
  }
  char *end;
  o->value = strtof(v, &end);
  o->str = NULL;
  return o->name && end != v && *end == '\0';
}
