/* test_controller — §5: crossfade 25 at t = 1.05, blend via the shortest path, blend curve,
 * one transition per frame, state variables with remap_curve, on_entry, all_animations_finished
 * returning, nested controllers multiplying weights, state_time. */
#include "fixture.h"

static fx F;
static geo_model *G;

static scn_animation *const_anim(const char *id, int axis, const char *v, scn_loop loop, float len) {
  scn_animation *a = fx_anim(&F, id, loop, len, 1);
  scn_keyframe *k = fx_keys(&F, a, 0, "head", SCN_ROTATION, 1);
  const char *xyz[3] = {"0", "0", "0"};
  xyz[axis] = v;
  fx_key_expr(&F, k, 0.0f, xyz[0], xyz[1], xyz[2]);
  return a;
}

/* Two-state controller A → B on `cond`; A plays anim a, B plays anim b. */
static scn_entity *two_states(const char *cond, scn_animation *a, scn_animation *b, scn_controller **out) {
  scn_entity *e = fx_entity(&F, "t:ctrl", G);
  scn_controller *c = fx_ctrl(&F, "controller.animation.t", 2);
  c->states[0].name = "A";
  c->states[1].name = "B";
  const char *na[1] = {"a"}, *nb[1] = {"b"};
  fx_state_anims(&F, &c->states[0], 1, na, NULL);
  fx_state_anims(&F, &c->states[1], 1, nb, NULL);
  int tgt[1] = {1};
  const char *cs[1] = {cond};
  fx_state_transitions(&F, &c->states[0], 1, tgt, cs);
  fx_entity_anim(e, "a", a, NULL);
  fx_entity_anim(e, "b", b, NULL);
  fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);
  *out = c;
  return e;
}

int main(void) {
  fx_init(&F);
  G = fx_geo(&F, 1);
  fx_bone(&F, G, 0, "head", -1, 0, 24, 0);

  /* crossfade: A (x = 40) blend_transition 0.2, switch at t = 1.00 → 25 at 1.05, −20 from 1.20 */
  {
    scn_controller *c;
    scn_entity *e = two_states("query.life_time >= 1.0", const_anim("animation.a", 0, "40", SCN_LOOP_REPEAT, 0),
                               const_anim("animation.b", 0, "-20", SCN_LOOP_REPEAT, 0), &c);
    c->states[0].blend_time = 0.2f;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 19, 0, &F)->local_rotation[0], 40.0, 1e-4);
    CHECK_NEAR(fx_frame_bone(&r, 20, 0, &F)->local_rotation[0], 40.0, 1e-4); /* p = 0 at the switch */
    CHECK_STR(r.fr.controllers[0].state, "B");
    CHECK_NEAR(fx_frame_bone(&r, 21, 0, &F)->local_rotation[0], 25.0, 1e-4);
    CHECK_NEAR(r.fr.controllers[0].blend, 0.25, 1e-5);
    CHECK_NEAR(fx_frame_bone(&r, 24, 0, &F)->local_rotation[0], -20.0, 1e-4);
    CHECK_NEAR(fx_frame_bone(&r, 30, 0, &F)->local_rotation[0], -20.0, 1e-4);
    fx_run_end(&r);
    /* the same as a blend curve {0: 1, 0.2: 0} of the outgoing weight */
    c->states[0].blend_time = 0.0f;
    scn_curve_point *cp = MR_ARENA_NEW(&F.arena, scn_curve_point, 2);
    cp[0].x = 0.0f, cp[0].y = 1.0f, cp[1].x = 0.2f, cp[1].y = 0.0f;
    c->states[0].blend_curve = cp;
    c->states[0].n_blend_curve = 2;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 21, 0, &F)->local_rotation[0], 25.0, 1e-4);
    CHECK_NEAR(fx_frame_bone(&r, 24, 0, &F)->local_rotation[0], -20.0, 1e-4);
    fx_run_end(&r);
  }
  /* blend_via_shortest_path: 170 ↔ −170 at p = 0.5 → 180, not 0 */
  {
    scn_controller *c;
    scn_entity *e = two_states("query.life_time >= 1.0", const_anim("animation.a", 1, "170", SCN_LOOP_REPEAT, 0),
                               const_anim("animation.b", 1, "-170", SCN_LOOP_REPEAT, 0), &c);
    c->states[0].blend_time = 0.2f;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 22, 0, &F)->local_rotation[1], 0.0, 1e-3); /* plain: 0.5·170 − 0.5·170 */
    fx_run_end(&r);
    c->states[0].blend_via_shortest_path = true;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fabs(fx_frame_bone(&r, 22, 0, &F)->local_rotation[1]), 180.0, 1e-3);
    CHECK_NEAR(fx_frame_bone(&r, 24, 0, &F)->local_rotation[1], -170.0, 1e-3);
    fx_run_end(&r);
  }
  /* chained transitions (§5): a controller's first frame at frame 0 and a still settle up to 16
   * hops; later in a sequence one transition per frame */
  {
    /* S0 → S1 → … → S19; S_k plays animation a(k mod 15), rotation x = k mod 15 (the fixture
     * entity holds 16 animation entries) */
    enum { NS = 20, NA = 15 };
    scn_entity *e = fx_entity(&F, "t:hops", G);
    scn_controller *c = fx_ctrl(&F, "controller.animation.hops", NS);
    static char names[NS][8], an[NS][8], vals[NS][8];
    for (int s = 0; s < NS; s++) {
      snprintf(names[s], sizeof names[s], "S%d", s);
      c->states[s].name = names[s];
      if (s < NA) {
        snprintf(an[s], sizeof an[s], "a%d", s);
        snprintf(vals[s], sizeof vals[s], "%d", s);
        fx_entity_anim(e, an[s], const_anim(an[s], 0, vals[s], SCN_LOOP_REPEAT, 0), NULL);
      }
      const char *one_anim[1] = {an[s % NA]};
      fx_state_anims(&F, &c->states[s], 1, one_anim, NULL);
    }
    fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);
    int tgt[1];
    const char *one[1] = {"1"};
    /* (a) chain of 3 (S0→S1→S2→S3, S3 has no transition): frame 0 settles in S3 (x = 3) */
    for (int s = 0; s < 3; s++) {
      tgt[0] = s + 1;
      fx_state_transitions(&F, &c->states[s], 1, tgt, one);
    }
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 0, 0, &F)->local_rotation[0], 3.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "S3");
    CHECK_NEAR(r.fr.controllers[0].state_time, 0.0, 1e-6);
    fx_run_end(&r);
    /* (b) the hop limit: S0→…→S19 all true stops after 16 hops in S16 */
    for (int s = 0; s < NS - 1; s++) {
      tgt[0] = s + 1;
      fx_state_transitions(&F, &c->states[s], 1, tgt, one);
    }
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 0, 0, &F)->local_rotation[0], 1.0, 1e-6); /* 16 mod 15 */
    CHECK_STR(r.fr.controllers[0].state, "S16");
    /* after frame 0: one hop per frame (S17 at frame 1, S18 at frame 2) */
    CHECK_NEAR(fx_frame_bone(&r, 1, 0, &F)->local_rotation[0], 2.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "S17");
    CHECK_NEAR(fx_frame_bone(&r, 2, 0, &F)->local_rotation[0], 3.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "S18");
    fx_run_end(&r);
    /* (c) an oscillation S0 → S1 → S2 → S0 stops before revisiting S0: S2 */
    tgt[0] = 0;
    fx_state_transitions(&F, &c->states[2], 1, tgt, one);
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 0, 0, &F)->local_rotation[0], 2.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "S2");
    fx_run_end(&r);
    /* (d) gated on life_time ≥ 1 (S0→S1→S2→S3): in a sequence the chain starts at frame 20
     * and takes one hop per frame (S1, S2, S3 at frames 20, 21, 22); in a still (fixed
     * anim_time) frame 20 settles in S3 at once */
    const char *gate[1] = {"query.life_time >= 1.0"};
    for (int s = 0; s < 3; s++) {
      tgt[0] = s + 1;
      fx_state_transitions(&F, &c->states[s], 1, tgt, gate);
    }
    c->states[3].n_transitions = 0;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 19, 0, &F)->local_rotation[0], 0.0, 1e-6);
    CHECK_NEAR(fx_frame_bone(&r, 20, 0, &F)->local_rotation[0], 1.0, 1e-6);
    CHECK_NEAR(fx_frame_bone(&r, 21, 0, &F)->local_rotation[0], 2.0, 1e-6);
    CHECK_NEAR(fx_frame_bone(&r, 22, 0, &F)->local_rotation[0], 3.0, 1e-6);
    fx_run_end(&r);
    scn_scene_entity still;
    memset(&still, 0, sizeof still);
    still.fixed_anim_time = true;
    still.anim_time = 0.0f;
    CHECK(fx_run_begin(&F, &r, e, &still, 20));
    CHECK_NEAR(fx_frame_bone(&r, 19, 0, &F)->local_rotation[0], 0.0, 1e-6);
    CHECK_NEAR(fx_frame_bone(&r, 20, 0, &F)->local_rotation[0], 3.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "S3");
    fx_run_end(&r);
  }
  /* (e) settling reads all_animations_finished as 0: A (no animation, so "all finished" in a
   * sequence) → B on it stays in A at frame 0 and switches at frame 1 */
  {
    scn_entity *e = fx_entity(&F, "t:settle_finished", G);
    scn_controller *c = fx_ctrl(&F, "controller.animation.settle_finished", 2);
    c->states[0].name = "A";
    c->states[1].name = "B";
    const char *nb[1] = {"b"};
    fx_state_anims(&F, &c->states[1], 1, nb, NULL);
    int t1[1] = {1};
    const char *fin[1] = {"query.all_animations_finished"};
    fx_state_transitions(&F, &c->states[0], 1, t1, fin);
    fx_entity_anim(e, "b", const_anim("animation.fin_b", 0, "7", SCN_LOOP_REPEAT, 0), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 0, 0, &F)->local_rotation[0], 0.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "A");
    CHECK_NEAR(fx_frame_bone(&r, 1, 0, &F)->local_rotation[0], 7.0, 1e-6);
    CHECK_STR(r.fr.controllers[0].state, "B");
    fx_run_end(&r);
  }
  /* state variables with remap_curve {0: 0.2, 1: 0.7} driving a weight; clamped at the ends */
  {
    scn_entity *e = fx_entity(&F, "t:remap", G);
    scn_controller *c = fx_ctrl(&F, "controller.animation.remap", 1);
    c->states[0].name = "default";
    const char *an[1] = {"walk"}, *w[1] = {"variable.ground_speed_curve"};
    fx_state_anims(&F, &c->states[0], 1, an, w);
    scn_state_variable *v = MR_ARENA_NEW(&F.arena, scn_state_variable, 1);
    v->name = "variable.ground_speed_curve";
    v->var_id = mol_symtab_variable(F.syms, "variable.ground_speed_curve");
    v->input = fx_prog(&F, "query.ground_speed");
    v->curve = MR_ARENA_NEW(&F.arena, scn_curve_point, 2);
    v->curve[0].x = 0, v->curve[0].y = 0.2f, v->curve[1].x = 1, v->curve[1].y = 0.7f;
    v->n_curve = 2;
    c->states[0].variables = v;
    c->states[0].n_variables = 1;
    fx_entity_anim(e, "walk", const_anim("animation.walk", 0, "100", SCN_LOOP_REPEAT, 0), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);
    float speeds[3] = {0.5f, 2.0f, -1.0f};
    double expect[3] = {45.0, 70.0, 20.0};
    for (int i = 0; i < 3; i++) {
      scn_override q = {"query.ground_speed", speeds[i], NULL};
      scn_scene_entity pl;
      memset(&pl, 0, sizeof pl);
      pl.queries = &q;
      pl.n_queries = 1;
      fx_run r;
      CHECK(fx_run_begin(&F, &r, e, &pl, 20));
      CHECK_NEAR(fx_frame_bone(&r, 3, 0, &F)->local_rotation[0], expect[i], 1e-4);
      fx_run_end(&r);
    }
  }
  /* all_animations_finished returns to default; on_entry runs on every entry */
  {
    scn_entity *e = fx_entity(&F, "t:graze", G);
    scn_controller *c = fx_ctrl(&F, "controller.animation.graze", 2);
    c->states[0].name = "default";
    c->states[1].name = "grazing";
    const char *a0[1] = {"walk"}, *a1[1] = {"graze"};
    fx_state_anims(&F, &c->states[0], 1, a0, NULL);
    fx_state_anims(&F, &c->states[1], 1, a1, NULL);
    int t0[1] = {1}, t1[1] = {0};
    const char *c0[1] = {"query.is_grazing"}, *c1[1] = {"query.all_animations_finished"};
    fx_state_transitions(&F, &c->states[0], 1, t0, c0);
    fx_state_transitions(&F, &c->states[1], 1, t1, c1);
    const mol_program **oe = MR_ARENA_NEW(&F.arena, const mol_program *, 1);
    oe[0] = fx_prog(&F, "variable.entries = (variable.entries ?? 0) + 1");
    c->states[1].on_entry = oe;
    c->states[1].n_on_entry = 1;
    fx_entity_anim(e, "walk", const_anim("animation.walk", 0, "5", SCN_LOOP_REPEAT, 0), NULL);
    fx_entity_anim(e, "graze", const_anim("animation.graze", 0, "variable.entries * 10", SCN_LOOP_ONCE, 1.0f), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);
    scn_override q = {"query.is_grazing", 1.0f, NULL};
    scn_scene_entity pl;
    memset(&pl, 0, sizeof pl);
    pl.queries = &q;
    pl.n_queries = 1;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, &pl, 20));
    CHECK_NEAR(fx_frame_bone(&r, 0, 0, &F)->local_rotation[0], 10.0, 1e-5);
    CHECK_STR(r.fr.controllers[0].state, "grazing");
    fx_frame_bone(&r, 20, 0, &F);
    CHECK_STR(r.fr.controllers[0].state, "grazing"); /* anim_time 1.0 = L: finished this frame */
    CHECK_NEAR(r.fr.controllers[0].state_time, 1.0, 1e-5);
    CHECK_NEAR(fx_frame_bone(&r, 21, 0, &F)->local_rotation[0], 5.0, 1e-5);
    CHECK_STR(r.fr.controllers[0].state, "default");
    CHECK_NEAR(fx_frame_bone(&r, 22, 0, &F)->local_rotation[0], 20.0, 1e-5); /* second entry */
    CHECK_STR(r.fr.controllers[0].state, "grazing");
    fx_run_end(&r);
  }
  /* any_animation_finished: the shorter of two once-animations ends the state */
  {
    scn_entity *e = fx_entity(&F, "t:any", G);
    scn_controller *c = fx_ctrl(&F, "controller.animation.any", 2);
    c->states[0].name = "play";
    c->states[1].name = "done";
    const char *a0[2] = {"short", "long"};
    fx_state_anims(&F, &c->states[0], 2, a0, NULL);
    int t0[1] = {1};
    const char *c0[1] = {"query.any_animation_finished"};
    fx_state_transitions(&F, &c->states[0], 1, t0, c0);
    fx_entity_anim(e, "short", const_anim("animation.short", 0, "1", SCN_LOOP_ONCE, 0.5f), NULL);
    fx_entity_anim(e, "long", const_anim("animation.long", 1, "1", SCN_LOOP_ONCE, 2.0f), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "ctrl", NULL, c), NULL);
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    fx_frame_bone(&r, 10, 0, &F);
    CHECK_STR(r.fr.controllers[0].state, "play"); /* short finishes at 0.5 s = frame 10 */
    fx_frame_bone(&r, 11, 0, &F);
    CHECK_STR(r.fr.controllers[0].state, "done");
    fx_run_end(&r);
    c->states[0].transitions[0].condition = fx_prog(&F, "query.all_animations_finished");
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    fx_frame_bone(&r, 11, 0, &F);
    CHECK_STR(r.fr.controllers[0].state, "play");
    fx_frame_bone(&r, 41, 0, &F);
    CHECK_STR(r.fr.controllers[0].state, "done");
    fx_run_end(&r);
  }
  /* nested controllers multiply weights: root 0.5 × inner state entry 0.5 × 40 = 10 */
  {
    scn_entity *e = fx_entity(&F, "t:nest", G);
    scn_controller *inner = fx_ctrl(&F, "controller.animation.inner", 1);
    inner->states[0].name = "default";
    const char *ia[1] = {"x"}, *iw[1] = {"0.5"};
    fx_state_anims(&F, &inner->states[0], 1, ia, iw);
    scn_controller *outer = fx_ctrl(&F, "controller.animation.outer", 1);
    outer->states[0].name = "default";
    const char *oa[1] = {"inner"}, *ow[1] = {"0.5"};
    fx_state_anims(&F, &outer->states[0], 1, oa, ow);
    fx_entity_anim(e, "x", const_anim("animation.x", 0, "40", SCN_LOOP_REPEAT, 0), NULL);
    fx_entity_anim(e, "inner", NULL, inner);
    fx_animate(&F, e, fx_entity_anim(e, "outer", NULL, outer), NULL);
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 0, 0, &F)->local_rotation[0], 10.0, 1e-5);
    CHECK_INT(r.fr.n_controllers, 2);
    fx_run_end(&r);
  }
  /* on_exit runs before the switch; timeline statements fire when playback passes their time,
   * once per loop */
  {
    scn_controller *c;
    scn_animation *tl = const_anim("animation.tl", 0, "(variable.hit ?? 0) * 10 + (variable.exits ?? 0) * 1000",
                                   SCN_LOOP_REPEAT, 1.0f);
    scn_timeline_entry *te = MR_ARENA_NEW(&F.arena, scn_timeline_entry, 1);
    te->time = 0.5f;
    te->stmts = MR_ARENA_NEW(&F.arena, const mol_program *, 1);
    te->stmts[0] = fx_prog(&F, "variable.hit = (variable.hit ?? 0) + 1;");
    te->n_stmts = 1;
    tl->timeline = te;
    tl->n_timeline = 1;
    scn_entity *e = two_states("1", const_anim("animation.a", 0, "0", SCN_LOOP_REPEAT, 0), tl, &c);
    const mol_program **ox = MR_ARENA_NEW(&F.arena, const mol_program *, 1);
    ox[0] = fx_prog(&F, "variable.exits = (variable.exits ?? 0) + 1;");
    c->states[0].on_exit = ox;
    c->states[0].n_on_exit = 1;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    CHECK_NEAR(fx_frame_bone(&r, 5, 0, &F)->local_rotation[0], 1000.0, 1e-3);
    CHECK_NEAR(fx_frame_bone(&r, 10, 0, &F)->local_rotation[0], 1010.0, 1e-3);
    CHECK_NEAR(fx_frame_bone(&r, 29, 0, &F)->local_rotation[0], 1010.0, 1e-3);
    CHECK_NEAR(fx_frame_bone(&r, 30, 0, &F)->local_rotation[0], 1020.0, 1e-3);
    CHECK_NEAR(fx_frame_bone(&r, 10, 0, &F)->local_rotation[0], 1010.0, 1e-3); /* backwards: same */
    fx_run_end(&r);
  }
  CHECK_INT(F.diags.n_errors, 0);
  fx_fini(&F);
  return check_summary("anim.controller");
}
