/* test_fixtures — the 1.12 documentation's examples as a loaded fixture pack
 * (tests/anim/data/seedpack): the pig with setup, walk on modified_move_speed (driven by
 * modified_distance_moved), look_at_target (relative to the entity) and baby_transform on
 * is_baby; the sheep grazing controller returning on all_animations_finished; the tiger's
 * pre_animation `variable.foo = math.sin(query.life_time)` gating walk. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "anim.h"
#include "check.h"

static scn_pack *P;
static mr_diags D;

typedef struct run {
  anim_instance *inst;
  mr_arena arena;
  anim_frame fr;
  const geo_model *g;
} run;

static bool run_begin(run *r, const char *id, scn_override *q, int nq) {
  static scn_scene_entity pl;
  memset(&pl, 0, sizeof pl);
  pl.identifier = id;
  pl.name = id;
  pl.queries = q;
  pl.n_queries = nq;
  const scn_entity *e = scn_pack_entity(P, id);
  CHECK_MSG(e != NULL, "entity %s loads", id);
  if (!e) return false;
  anim_options o = {&pl, 20.0f};
  r->inst = anim_instance_create(P, e, &o, &D);
  mr_arena_init(&r->arena, 0);
  return r->inst != NULL;
}
static const anim_bone *bone(run *r, int frame, const char *name) {
  mr_arena_reset(&r->arena);
  if (!anim_instance_frame(r->inst, frame, &r->arena, &r->fr, &D) || r->fr.n_layers < 1) return NULL;
  r->g = r->fr.layers[0].geometry;
  int b = geo_model_find_bone(r->g, name);
  return b >= 0 ? &r->fr.layers[0].bones[b] : NULL;
}
static void run_end(run *r) {
  anim_instance_destroy(r->inst);
  mr_arena_fini(&r->arena);
}
#define BONE(r, f, n) (bone((r), (f), (n)) ? bone((r), (f), (n)) : &zero)
static anim_bone zero;

int main(void) {
  mr_diags_init(&D);
  const char *dirs[1] = {MR_SOURCE_DIR "/tests/anim/data/seedpack"};
  P = scn_pack_open(dirs, 1, &D);
  CHECK(P != NULL);
  if (!P) return check_summary("anim.fixtures");
  for (int i = 0; i < D.count; i++) fprintf(stderr, "load: %s\n", D.items[i].message);
  CHECK_INT(D.n_errors, 0);
  int load_warnings = D.n_warnings;
  run r;

  /* pig, default queries: setup turns the body 90°, legs still, head level, no baby scale */
  if (run_begin(&r, "test:pig", NULL, 0)) {
    CHECK_NEAR(BONE(&r, 0, "body")->local_rotation[0], 90.0, 1e-5);
    CHECK_NEAR(BONE(&r, 0, "leg0")->local_rotation[0], 0.0, 1e-6);
    CHECK_NEAR(BONE(&r, 30, "head")->local_scale[0], 1.0, 1e-6);
    CHECK_STR(r.fr.layers[0].materials[r.fr.layers[0].bones[0].material].name, "pig");
    /* look_at_target is relative to the entity: a level head although the body is turned 90° */
    const float *m = BONE(&r, 5, "head")->world;
    CHECK_NEAR(m[0], 1.0, 1e-5);
    CHECK_NEAR(m[5], 1.0, 1e-5);
    CHECK_NEAR(m[10], 1.0, 1e-5);
    run_end(&r);
  }
  /* pig walking: modified_distance_moved = speed·T drives anim_time; at T = 0.5 s
   * leg0 = cos(0.5·38.17°)·80 = 75.604, leg1 = −75.604 */
  scn_override walk[1] = {{"query.modified_move_speed", 1.0f, NULL}};
  if (run_begin(&r, "test:pig", walk, 1)) {
    CHECK_NEAR(BONE(&r, 10, "leg0")->local_rotation[0], 75.604, 2e-3);
    CHECK_NEAR(BONE(&r, 10, "leg1")->local_rotation[0], -75.604, 2e-3);
    CHECK_NEAR(BONE(&r, 10, "leg3")->local_rotation[0], 75.604, 2e-3);
    run_end(&r);
  }
  /* half speed: weight 0.5 and half the distance: 0.5·cos(0.25·38.17°)·80 = 39.447 */
  scn_override half[1] = {{"query.modified_move_speed", 0.5f, NULL}};
  if (run_begin(&r, "test:pig", half, 1)) {
    CHECK_NEAR(BONE(&r, 10, "leg0")->local_rotation[0], 39.447, 2e-3);
    run_end(&r);
  }
  /* look_at_target follows the target queries */
  scn_override look[2] = {{"query.target_x_rotation", 30.0f, NULL}, {"query.target_y_rotation", 20.0f, NULL}};
  if (run_begin(&r, "test:pig", look, 2)) {
    const anim_bone *h = BONE(&r, 3, "head");
    CHECK_NEAR(h->local_rotation[0], 30.0, 1e-5);
    CHECK_NEAR(h->local_rotation[1], 20.0, 1e-5);
    run_end(&r);
  }
  /* baby_transform on is_baby: head scale 2, moved (0,4,4) */
  scn_override baby[1] = {{"query.is_baby", 1.0f, NULL}};
  if (run_begin(&r, "test:pig", baby, 1)) {
    const anim_bone *h = BONE(&r, 3, "head");
    CHECK_NEAR(h->local_scale[0], 2.0, 1e-5);
    CHECK_NEAR(h->local_position[1], 4.0, 1e-5);
    CHECK_NEAR(h->local_position[2], 4.0, 1e-5);
    run_end(&r);
  }
  /* sheep: is_grazing → grazing (head down 60 at 0.5 s); finished at 2.0 s; back to default at
   * the next frame; grazing again the frame after */
  scn_override graze[1] = {{"query.is_grazing", 1.0f, NULL}};
  if (run_begin(&r, "test:sheep", graze, 1)) {
    BONE(&r, 0, "head");
    CHECK(r.fr.n_controllers == 1 && r.fr.controllers[0].state && strcmp(r.fr.controllers[0].state, "grazing") == 0);
    CHECK_NEAR(BONE(&r, 10, "head")->local_rotation[0], 60.0, 1e-4);
    CHECK_NEAR(BONE(&r, 35, "head")->local_rotation[0], 30.0, 1e-3); /* 1.75 s: halfway down the last key */
    BONE(&r, 40, "head");
    CHECK_STR(r.fr.controllers[0].state, "grazing");
    CHECK_NEAR(BONE(&r, 41, "head")->local_rotation[0], 0.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "default");
    BONE(&r, 42, "head");
    CHECK_STR(r.fr.controllers[0].state, "grazing");
    run_end(&r);
  }
  if (run_begin(&r, "test:sheep", NULL, 0)) { /* not grazing: stays in default */
    BONE(&r, 60, "head");
    CHECK_STR(r.fr.controllers[0].state, "default");
    CHECK_STR(r.fr.layers[0].materials[0].name, "sheep");
    CHECK_INT(r.fr.layers[0].materials[0].kind, ANIM_MAT_CHANGE_COLOR);
    run_end(&r);
  }
  /* tiger: foo = sin(life_time°): 0 at t = 0 (walk off), > 0 at 1 s (walk on), < 0 at 190 s */
  if (run_begin(&r, "custom:tiger", NULL, 0)) {
    CHECK_NEAR(BONE(&r, 0, "body")->local_rotation[0], 10.0, 1e-5);
    CHECK_NEAR(BONE(&r, 0, "leg0")->local_rotation[0], 0.0, 1e-6);
    CHECK_NEAR(BONE(&r, 20, "leg0")->local_rotation[0], 30.0, 1e-5);
    CHECK_NEAR(BONE(&r, 3800, "leg0")->local_rotation[0], 0.0, 1e-6);
    CHECK_NEAR(BONE(&r, 3800, "body")->local_rotation[0], 10.0, 1e-5);
    run_end(&r);
  }
  for (int i = 0; i < D.count; i++)
    if (D.items[i].level >= MR_WARNING) fprintf(stderr, "diag: %s\n", D.items[i].message);
  CHECK_INT(D.n_errors, 0);
  CHECK_INT(D.n_warnings - load_warnings, 0); /* the fixtures animate without a single warning */
  scn_pack_close(P);
  mr_diags_fini(&D);
  return check_summary("anim.fixtures");
}
