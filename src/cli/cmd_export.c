/* cmd_export.c — `mobrender export SCENE.json --frame N -o posed.obj`: the posed mesh of one
 * frame as OBJ + MTL + one PNG per texture layer, in world blocks, for other renderers. */
#include <stdio.h>

#include "render_job.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: mobrender export SCENE.json --frame N -o FILE.obj [--pack DIR --entity ID] [--set ...]\n"
          "\n"
          "Writes the frame's posed geometry (every visible cube face, UVs after uv_anim) as\n"
          "Wavefront OBJ with an MTL and the textures as PNG next to it, in world blocks.\n"
          "\n"
          "options:\n"
          "  --frame N           the frame to pose (default 0)\n"
          "  -o FILE.obj         output (FILE.mtl and FILE_e<entity>_l<layer>.png beside it)\n"
          "  --pack DIR --entity ID --animation NAME --set query.x=V   as for `mobrender render`\n"
          "  --help              this text\n"
          "\n"
          "exit codes: 0 written, 2 usage, 3 bad input (scene, entity, a name not ending in .obj,\n"
          "an unwritable folder; nothing is written), 4 internal or I/O error\n"
          "documentation: docs/rendering.md\n");
}

int cmd_export(cli_ctx *ctx, int argc, char **argv) { return rjob_main(ctx, argc, argv, "export", usage); }
