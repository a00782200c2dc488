/* cli_args.c — option values shared by several commands (one parser per syntax), and the
 * message for an option getopt_long refused. */
#define _GNU_SOURCE
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "molang.h"

bool cli_parse_set(const char *arg, scn_override *o) {
  o->name = NULL;
  o->str = NULL;
  o->value = 0.0f;
  const char *eq = strchr(arg, '=');
  if (!eq || eq == arg) return false;
  char canon[256];
  if (mol_canonical_name(arg, (size_t)(eq - arg), canon, sizeof canon) < 0) return false;
  if (strncmp(canon, "query.", 6) != 0 && strncmp(canon, "variable.", 9) != 0) return false;
  const char *v = eq + 1;
  size_t n = strlen(v);
  if (n >= 2 && v[0] == '\'' && v[n - 1] == '\'') {
    o->name = strdup(canon);
    o->str = strndup(v + 1, n - 2);
    if (o->name && o->str) return true;
  } else {
    /* a finite number written as one: no blanks, no nan/inf, nothing that overflows a float */
    char *end;
    float x = strtof(v, &end);
    bool digits_first = v[0] == '-' || v[0] == '+' || v[0] == '.' || (v[0] >= '0' && v[0] <= '9');
    if (!digits_first || end == v || *end != '\0' || !isfinite(x)) return false;
    o->name = strdup(canon);
    o->value = x;
    if (o->name) return true;
  }
  free((char *)o->name);
  free((char *)o->str);
  o->name = o->str = NULL;
  return false;
}

int cli_option_error(cli_ctx *ctx, const char *cmd, int c, int argc, char **argv, const struct option *opts) {
  const char *a = optind > 0 && optind - 1 < argc ? argv[optind - 1] : "";
  bool long_opt = strncmp(a, "--", 2) == 0 && (c == ':' || optopt == 0 || strchr(a, '='));
  if (!long_opt) {
    if (c == ':') return cli_usage_error(ctx, cmd, "option '-%c' needs a value", optopt);
    return cli_usage_error(ctx, cmd, "unknown option '-%c'", optopt > ' ' && optopt < 127 ? optopt : '?');
  }
  int len = (int)strcspn(a + 2, "=");
  if (c == ':') return cli_usage_error(ctx, cmd, "option '%.*s' needs a value", len + 2, a);
  int exact = -1, prefix = 0;
  for (int i = 0; opts && opts[i].name; i++)
    if (strncmp(opts[i].name, a + 2, (size_t)len) == 0) {
      prefix++;
      if ((int)strlen(opts[i].name) == len) exact = i;
    }
  if (exact >= 0 && a[2 + len] == '=' && opts[exact].has_arg == no_argument)
    return cli_usage_error(ctx, cmd, "option '--%s' takes no value", opts[exact].name);
  if (exact < 0 && prefix > 1) return cli_usage_error(ctx, cmd, "option '%.*s' is ambiguous", len + 2, a);
  return cli_usage_error(ctx, cmd, "unknown option '%.*s'", len + 2, a);
}
