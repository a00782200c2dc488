/* render_job — the job shared by `mobrender render`, `turntable` and `export` (implemented in
 * cmd_render.c): scene + overrides → packs → per-frame pose, BVH, render or OBJ export, write. */
#ifndef MR_RENDER_JOB_H
#define MR_RENDER_JOB_H

#include <stdio.h>

#include "cli.h"

/* Parses the options of command `cmd` ("render", "turntable" or "export"; `usage` prints its
 * --help text) and runs the job. Returns an MR_EXIT_* code; diagnostics go to ctx->diags. */
int rjob_main(cli_ctx *ctx, int argc, char **argv, const char *cmd, void (*usage)(FILE *));

#endif
