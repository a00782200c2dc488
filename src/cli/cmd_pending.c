/* cmd_pending.c — weak placeholders for commands whose modules are being written this
 * session. A real cmd_<name>.c overrides each one; this file is deleted once all exist. */
#include "cli.h"

static int pending(const char *name) {
  fprintf(stderr, "mobrender %s: this command is not available in this build yet\n", name);
  return MR_EXIT_INTERNAL;
}
#define PENDING(name) \
  __attribute__((weak)) int cmd_##name(cli_ctx *ctx, int argc, char **argv) { (void)ctx; (void)argc; (void)argv; return pending(#name); }
PENDING(render)
PENDING(turntable)
PENDING(diff)
PENDING(info)
PENDING(eval)
PENDING(pose)
PENDING(export)
