/* test_rules — render-controller limits (tests/anim/data/rulepack): 70 material and 70
 * part_visibility rules all count (the 67th material rule and the 70th visibility rule decide
 * their bones, last match wins, §6), and a 5th texture slot is reported with its file and
 * JSON path instead of being dropped silently. */
#include <stdio.h>
#include <string.h>

#include "anim.h"
#include "check.h"

int main(void) {
  mr_diags D;
  mr_diags_init(&D);
  const char *dirs[1] = {MR_SOURCE_DIR "/tests/anim/data/rulepack"};
  scn_pack *P = scn_pack_open(dirs, 1, &D);
  CHECK(P != NULL);
  if (!P) return check_summary("anim.rules");
  CHECK_INT(D.n_errors, 0);
  const scn_entity *e = scn_pack_entity(P, "test:rules");
  CHECK(e != NULL);
  CHECK(e && e->n_render_controllers == 1 && e->render_controllers[0].rc);
  if (e && e->n_render_controllers == 1 && e->render_controllers[0].rc) {
    CHECK_INT(e->render_controllers[0].rc->n_materials, 70);
    CHECK_INT(e->render_controllers[0].rc->n_part_visibility, 70);
    CHECK_INT(e->render_controllers[0].rc->n_textures, 5);
  }
  int before = D.count;
  scn_scene_entity pl;
  memset(&pl, 0, sizeof pl);
  pl.identifier = pl.name = "test:rules";
  anim_options o = {.placement = &pl, .fps = 20.0f};
  anim_instance *in = e ? anim_instance_create(P, e, &o, &D) : NULL;
  CHECK(in != NULL);
  mr_arena a;
  mr_arena_init(&a, 0);
  anim_frame fr;
  if (in && anim_instance_frame(in, 0, &a, &fr, &D)) {
    CHECK_INT(fr.n_layers, 1);
    const anim_layer *L = &fr.layers[0];
    const geo_model *g = L->geometry;
    int body = geo_model_find_bone(g, "body"), late = geo_model_find_bone(g, "late"),
        hidden = geo_model_find_bone(g, "hidden");
    CHECK(body >= 0 && late >= 0 && hidden >= 0);
    if (body >= 0 && late >= 0 && hidden >= 0) {
      /* rule 0 "*" → default for all; rule 66 "late" → late (past the old limit of 64) */
      CHECK_STR(L->materials[L->bones[body].material].name, "entity_alphatest");
      CHECK_STR(L->materials[L->bones[late].material].name, "entity_emissive_alpha");
      CHECK_INT(L->materials[L->bones[late].material].kind, ANIM_MAT_EMISSIVE_ALPHA);
      /* visibility: only rule 69 "hidden" → 0 matches */
      CHECK(L->bones[body].visible);
      CHECK(L->bones[late].visible);
      CHECK(!L->bones[hidden].visible);
    }
    CHECK_INT(L->n_textures, ANIM_MAX_TEXTURES);
    int found = 0;
    for (int i = before; i < D.count; i++) {
      const char *m = D.items[i].message;
      if (D.items[i].code == ANIM_W_MISSING_ANIM && strstr(m, "rules.render_controllers.json") &&
          strstr(m, "render_controllers.controller.render.test_rules.textures") && strstr(m, "lists 5 textures") &&
          strstr(m, "at most 4"))
        found += D.items[i].json_path && strcmp(D.items[i].json_path, "render_controllers.controller.render.test_rules.textures") == 0 &&
                 D.items[i].file && strstr(D.items[i].file, "rules.render_controllers.json") != NULL;
    }
    CHECK_INT(found, 1);
    /* reported once per instance, not per frame */
    mr_arena_reset(&a);
    int count1 = D.count;
    CHECK(anim_instance_frame(in, 1, &a, &fr, &D));
    CHECK_INT(D.count, count1);
  }
  for (int i = before; i < D.count; i++) printf("%s\n", D.items[i].message);
  anim_instance_destroy(in);
  /* a per-argument query input that cannot be parsed is reported, not dropped silently */
  {
    scn_override bad[1] = {{"query.property('minecraft:unterminated'", 1.0f, NULL}};
    scn_scene_entity pb;
    memset(&pb, 0, sizeof pb);
    pb.identifier = pb.name = "test:rules";
    pb.queries = bad;
    pb.n_queries = 1;
    anim_options ob = {.placement = &pb, .fps = 20.0f};
    int b0 = D.count;
    anim_instance *ib = e ? anim_instance_create(P, e, &ob, &D) : NULL;
    CHECK(ib != NULL);
    int hits = 0;
    for (int i = b0; i < D.count; i++)
      hits += D.items[i].code == ANIM_W_MISSING_ANIM && strstr(D.items[i].message, "is ignored: no closing ')'") != NULL;
    CHECK_INT(hits, 1);
    anim_instance_destroy(ib);
  }
  mr_arena_fini(&a);
  scn_pack_close(P);
  mr_diags_fini(&D);
  return check_summary("anim.rules");
}
