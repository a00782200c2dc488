/* test_diag_concerns.c — scn_pack_diag_concerns on the fixture tests/cli/data/unused_pack (9
 * warnings, 1 error): which of scn_pack_open's diagnostics concern test:used (its entity file,
 * its geometry's parent in a shared legacy file, a top-level key of its animation file, its
 * animation and render controller objects), test:clean (none), both (the union), and a
 * manifest-level record (every entity). */
#include <string.h>

#include "check.h"
#include "pack.h"

#define FX MR_SOURCE_DIR "/tests/cli/data/unused_pack"

/* The record whose message contains `needle`. */
static const mr_diag *find(const mr_diags *d, const char *needle) {
  for (int i = 0; i < d->count; i++)
    if (strstr(d->items[i].message, needle)) return &d->items[i];
  return NULL;
}

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  const char *dirs[1] = {FX};
  scn_pack *p = scn_pack_open(dirs, 1, &d);
  CHECK(p != NULL);
  if (!p) return check_summary("scene.diag_concerns");
  CHECK_INT(d.n_warnings, 9);
  CHECK_INT(d.n_errors, 1);
  const scn_entity *used = scn_pack_entity(p, "test:used"), *clean = scn_pack_entity(p, "test:clean");
  CHECK(used && clean);
  if (!used || !clean) return check_summary("scene.diag_concerns");
  /* the objects say where they came from, in the names diagnostics use */
  CHECK_STR(used->source, FX "/entity/used.entity.json");
  const geo_model *g = used->geometries[0].model;
  CHECK(g != NULL);
  if (g) {
    CHECK_STR(g->source, FX "/models/legacy.json");
    CHECK_STR(g->json_path, "geometry.used:geometry.base");
    CHECK_STR(g->parent, "geometry.base");
  }
  CHECK_STR(used->anims[0].anim->json_path, "animations.animation.used.idle");
  CHECK_STR(used->render_controllers[0].rc->json_path, "render_controllers.controller.render.used");

  static const struct {
    const char *needle;
    bool used, clean;
  } cases[] = {
      {"\"zzz\"", true, false},          /* geometry.base: the parent of test:used's geometry */
      {"\"yyy\"", false, false},         /* geometry.lonely, same file */
      {"\"oops\"", true, false},         /* top level of test:used's animation file */
      {"\"wobble\"", true, false},       /* animation.used.idle */
      {"\"wibble\"", false, false},      /* animation.unused.x, same file */
      {"\"zork\"", true, false},         /* controller.render.used */
      {"\"zonk\"", false, false},        /* controller.render.unused, same file */
      {"geometry.other", false, false},  /* next to geometry.clean in shared.geo.json */
      {"geometry.missing", false, false}, /* test:other's entity file */
      {"expected a key", false, false},  /* broken.animation.json: no object loads from it */
  };
  const scn_entity *one[1], *both[2] = {used, clean};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const mr_diag *x = find(&d, cases[i].needle);
    CHECK_MSG(x != NULL, "no diagnostic with %s", cases[i].needle);
    if (!x) continue;
    one[0] = used;
    CHECK_MSG(scn_pack_diag_concerns(p, one, 1, x) == cases[i].used, "%s: test:used", cases[i].needle);
    one[0] = clean;
    CHECK_MSG(scn_pack_diag_concerns(p, one, 1, x) == cases[i].clean, "%s: test:clean", cases[i].needle);
    CHECK_MSG(scn_pack_diag_concerns(p, both, 2, x) == (cases[i].used || cases[i].clean), "%s: both", cases[i].needle);
  }
  /* outside the definition folders, or without a file: concerns everyone */
  mr_diag m = {MR_WARNING, 3015, FX "/manifest.json", 2, 3, "header.version", NULL, "x"};
  one[0] = clean;
  CHECK(scn_pack_diag_concerns(p, one, 1, &m));
  m.file = NULL;
  CHECK(scn_pack_diag_concerns(p, one, 1, &m));
  m.file = FX "/entity/other.entity.json";
  CHECK(!scn_pack_diag_concerns(p, one, 1, &m));
  m.file = "/elsewhere/entity/other.entity.json"; /* not a file of this stack's folders */
  CHECK(scn_pack_diag_concerns(p, one, 1, &m));
  scn_pack_close(p);
  mr_diags_fini(&d);
  return check_summary("scene.diag_concerns");
}
