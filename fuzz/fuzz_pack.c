/* fuzz_pack — a one-file resource pack built from the input in a temp folder, then
 * scn_pack_open + scn_pack_close (src/scene/pack.h). The first byte chooses where the rest
 * goes: entity/, attachables/, models/, animations/, animation_controllers/,
 * render_controllers/ or manifest.json; textures are never decoded here (fuzz_texture is). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "pack.h"

static const char *const kinds[] = {"entity/x.entity.json", "attachables/x.json", "models/entity/x.geo.json",
                                    "animations/x.animation.json", "animation_controllers/x.json",
                                    "render_controllers/x.json", "manifest.json"};
#define N_KINDS ((int)(sizeof kinds / sizeof *kinds))

static char root[64];

static void cleanup(void) {
  char path[256];
  for (int k = 0; k < N_KINDS; k++) {
    snprintf(path, sizeof path, "%s/%s", root, kinds[k]);
    unlink(path);
  }
  static const char *const dirs[] = {"models/entity", "entity", "attachables", "models", "animations",
                                     "animation_controllers", "render_controllers"};
  for (size_t i = 0; i < sizeof dirs / sizeof *dirs; i++) {
    snprintf(path, sizeof path, "%s/%s", root, dirs[i]);
    rmdir(path);
  }
  rmdir(root);
}

/* Creates the folder tree once per process (removed at exit). */
static int setup(void) {
  if (root[0]) return 1;
  const char *tmp = getenv("TMPDIR");
  snprintf(root, sizeof root, "%s/mrfuzzXXXXXX", tmp && strlen(tmp) < 40 ? tmp : "/tmp");
  if (!mkdtemp(root)) {
    root[0] = 0;
    return 0;
  }
  atexit(cleanup);
  static const char *const dirs[] = {"entity", "attachables", "models", "models/entity", "animations",
                                     "animation_controllers", "render_controllers"};
  char path[256];
  for (size_t i = 0; i < sizeof dirs / sizeof *dirs; i++) {
    snprintf(path, sizeof path, "%s/%s", root, dirs[i]);
    mkdir(path, 0700);
  }
  return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1 || !setup()) return 0;
  int kind = data[0] % N_KINDS;
  char path[256];
  snprintf(path, sizeof path, "%s/%s", root, kinds[kind]);
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(data + 1, 1, size - 1, f);
  fclose(f);

  mr_diags d;
  mr_diags_init(&d);
  d.strict = (data[0] / N_KINDS) & 1;
  const char *dirs[] = {root};
  scn_pack *p = scn_pack_open(dirs, 1, &d);
  if (p) {
    /* Walk what was loaded, as `mobrender info` would. */
    for (int i = 0; i < scn_pack_entity_count(p); i++) (void)scn_pack_entity_at(p, i);
    for (int i = 0; i < scn_pack_geometry_count(p); i++) (void)scn_pack_geometry_at(p, i);
    for (int i = 0; i < scn_pack_animation_count(p); i++) (void)scn_pack_animation_at(p, i);
    for (int i = 0; i < scn_pack_controller_count(p); i++) (void)scn_pack_controller_at(p, i);
    for (int i = 0; i < scn_pack_render_controller_count(p); i++) (void)scn_pack_render_controller_at(p, i);
    int v[3];
    scn_pack_engine_version(p, v);
    scn_pack_close(p);
  }
  mr_diags_fini(&d);
  unlink(path);
  return 0;
}
