/* test_determinism — frame N alone equals frame N of a sequence, bit for bit, and random
 * access (backwards through checkpoints) gives the same bytes; with random start delays,
 * anim_time_update, accumulated variables, controller switches and crossfades. */
#include "fixture.h"

static fx F;

#define NFRAMES 150
static float seq[NFRAMES][3][16 + 9];

static void snap(const anim_frame *fr, float out[3][25]) {
  for (int b = 0; b < 3; b++) {
    const anim_bone *x = &fr->layers[0].bones[b];
    memcpy(out[b], x->world, sizeof x->world);
    memcpy(out[b] + 16, x->local_rotation, 12);
    memcpy(out[b] + 19, x->local_position, 12);
    memcpy(out[b] + 22, x->local_scale, 12);
  }
}

int main(void) {
  fx_init(&F);
  geo_model *g = fx_geo(&F, 3);
  fx_bone(&F, g, 0, "body", -1, 0, 12, 0);
  fx_bone(&F, g, 1, "head", 0, 0, 20, -4);
  fx_bone(&F, g, 2, "leg", 0, 2, 6, 0);
  scn_entity *e = fx_entity(&F, "t:det", g);
  const mol_program **pre = MR_ARENA_NEW(&F.arena, const mol_program *, 1);
  pre[0] = fx_prog(&F, "variable.acc = (variable.acc ?? 0) + math.random(0, 1) * query.delta_time;");
  e->pre_animation = pre;
  e->n_pre_animation = 1;

  scn_animation *walk = fx_anim(&F, "animation.walk", SCN_LOOP_REPEAT, 0.0f, 1);
  fx_key_expr(&F, fx_keys(&F, walk, 0, "leg", SCN_ROTATION, 1), 0, "math.cos(query.anim_time * 38.17) * 80", "0", "0");
  walk->anim_time_update = fx_prog(&F, "query.anim_time + query.delta_time * (1 + variable.acc)");
  scn_animation *nod = fx_anim(&F, "animation.nod", SCN_LOOP_REPEAT, 0.7f, 1);
  scn_keyframe *k = fx_keys(&F, nod, 0, "head", SCN_ROTATION, 3);
  fx_key3(&k[0], 0, 0, 0, 0);
  fx_key3(&k[1], 0.35f, 25, 10, 0);
  fx_key3(&k[2], 0.7f, 0, 0, 0);
  for (int i = 0; i < 3; i++) k[i].lerp = SCN_LERP_CATMULLROM;
  nod->start_delay = fx_prog(&F, "math.random(0, 0.8)");
  scn_animation *bob = fx_anim(&F, "animation.bob", SCN_LOOP_ONCE, 0.5f, 1);
  k = fx_keys(&F, bob, 0, "body", SCN_POSITION, 2);
  fx_key3(&k[0], 0, 0, 0, 0);
  fx_key3(&k[1], 0.5f, 0, 3, 0);

  scn_controller *c = fx_ctrl(&F, "controller.animation.det", 2);
  c->states[0].name = "idle";
  c->states[1].name = "bob";
  const char *a0[1] = {"nod"}, *a1[1] = {"bob"};
  fx_state_anims(&F, &c->states[0], 1, a0, NULL);
  fx_state_anims(&F, &c->states[1], 1, a1, NULL);
  int t0[1] = {1}, t1[1] = {0};
  const char *c0[1] = {"math.mod(query.life_time, 1.3) > 1.0"}, *c1[1] = {"query.all_animations_finished"};
  fx_state_transitions(&F, &c->states[0], 1, t0, c0);
  fx_state_transitions(&F, &c->states[1], 1, t1, c1);
  c->states[0].blend_time = 0.15f;
  c->states[1].blend_time = 0.1f;
  fx_entity_anim(e, "nod", nod, NULL);
  fx_entity_anim(e, "bob", bob, NULL);
  fx_animate(&F, e, fx_entity_anim(e, "walk", walk, NULL), "0.5 + 0.5 * math.sin(query.life_time * 90)");
  fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);

  scn_scene_entity pl;
  memset(&pl, 0, sizeof pl);
  pl.seed = 1234;

  fx_run r;
  CHECK(fx_run_begin(&F, &r, e, &pl, 24));
  for (int f = 0; f < NFRAMES; f++) {
    CHECK(fx_frame_bone(&r, f, 0, &F) != NULL);
    snap(&r.fr, seq[f]);
  }
  fx_run_end(&r);

  int frames[] = {0, 1, 37, 64, 65, 96, 149, 3, 128, 31, 32, 33};
  int mismatches = 0;
  for (size_t i = 0; i < sizeof frames / sizeof frames[0]; i++) {
    int f = frames[i];
    fx_run one;
    CHECK(fx_run_begin(&F, &one, e, &pl, 24));
    fx_frame_bone(&one, f, 0, &F);
    float s[3][25];
    snap(&one.fr, s);
    if (memcmp(s, seq[f], sizeof s) != 0) mismatches++, fprintf(stderr, "frame %d alone differs\n", f);
    fx_run_end(&one);
  }
  CHECK_INT(mismatches, 0);
  /* one instance, random access in this order (backwards through checkpoints) */
  fx_run ra;
  CHECK(fx_run_begin(&F, &ra, e, &pl, 24));
  mismatches = 0;
  for (size_t i = 0; i < sizeof frames / sizeof frames[0]; i++) {
    int f = frames[i];
    fx_frame_bone(&ra, f, 0, &F);
    float s[3][25];
    snap(&ra.fr, s);
    if (memcmp(s, seq[f], sizeof s) != 0) mismatches++, fprintf(stderr, "frame %d (random access) differs\n", f);
  }
  CHECK_INT(mismatches, 0);
  fx_run_end(&ra);
  /* long random access: checkpoints are thinned past their cap (the interval doubles); the
   * bytes must not change */
  {
    int far[] = {2000, 10, 1500, 700, 1999, 0, 1234, 1235, 40};
    int nf = (int)(sizeof far / sizeof far[0]);
    static float want[9][3][25];
    fx_run sq;
    CHECK(fx_run_begin(&F, &sq, e, &pl, 24));
    for (int f = 0; f <= 2000; f++) {
      fx_frame_bone(&sq, f, 0, &F);
      for (int i = 0; i < nf; i++)
        if (far[i] == f) snap(&sq.fr, want[i]);
    }
    fx_run_end(&sq);
    fx_run jr;
    CHECK(fx_run_begin(&F, &jr, e, &pl, 24));
    int bad = 0;
    for (int rep = 0; rep < 2; rep++)
      for (int i = 0; i < nf; i++) {
        fx_frame_bone(&jr, far[i], 0, &F);
        float s[3][25];
        snap(&jr.fr, s);
        if (memcmp(s, want[i], sizeof s) != 0) bad++, fprintf(stderr, "frame %d (long jumps) differs\n", far[i]);
      }
    CHECK_INT(bad, 0);
    CHECK(jr.inst->n_checkpoints <= 24);
    CHECK(jr.inst->checkpoint_interval > 32); /* thinned */
    fx_run_end(&jr);
  }
  /* the sequence really moves (the test could not pass with a constant pose) */
  CHECK(memcmp(seq[10], seq[70], sizeof seq[10]) != 0);
  CHECK(F.diags.n_errors == 0);
  fx_fini(&F);
  return check_summary("anim.determinism");
}
