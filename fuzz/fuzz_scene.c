/* fuzz_scene — the scene-file reader (scn_scene_load, src/scene/scenefile.h) on arbitrary
 * bytes written to a temp file: packs, entities, camera, lights, render settings, outputs. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenefile.h"

static char dir[64], path[96];

static void cleanup(void) {
  unlink(path);
  rmdir(dir);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!dir[0]) {
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/mrfuzzXXXXXX", tmp && strlen(tmp) < 40 ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
      dir[0] = 0;
      return 0;
    }
    snprintf(path, sizeof path, "%s/scene.json", dir);
    atexit(cleanup);
  }
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(data, 1, size, f);
  fclose(f);
  mr_diags d;
  mr_diags_init(&d);
  d.strict = size > 0 && (data[size - 1] & 1);
  scn_scene s;
  scn_scene_defaults(&s);
  bool ok = scn_scene_load(&s, path, &d);
  if (!ok && d.n_errors == 0) abort(); /* contract: false after pushing errors */
  scn_scene_fini(&s);
  mr_diags_fini(&d);
  return 0;
}
