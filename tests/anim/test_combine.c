/* test_combine — §4.5: channels summed per axis with weights, `this` and the `X − this`
 * idiom, override_previous_animation, multiplicative scale, rest rotation from the geometry
 * (and bind_pose equal to it), blend_weight, missing bones, non-finite values replaced. */
#include "fixture.h"

static fx F;

static scn_animation *const_anim(const char *id, const char *bone, scn_channel_id ch, const char *x) {
  scn_animation *a = fx_anim(&F, id, SCN_LOOP_REPEAT, 0.0f, 1);
  scn_keyframe *k = fx_keys(&F, a, 0, bone, ch, 1);
  fx_key_expr(&F, k, 0.0f, x, ch == SCN_SCALE ? "1" : "0", ch == SCN_SCALE ? "1" : "0");
  return a;
}

/* Runs the entity at frame 0 and returns bone 0. */
static anim_bone run0(scn_entity *e) {
  fx_run r;
  anim_bone out;
  memset(&out, 0, sizeof out);
  CHECK(fx_run_begin(&F, &r, e, NULL, 20));
  const anim_bone *b = fx_frame_bone(&r, 0, 0, &F);
  CHECK(b != NULL);
  if (b) out = *b;
  fx_run_end(&r);
  return out;
}

int main(void) {
  fx_init(&F);
  geo_model *g = fx_geo(&F, 1);
  fx_bone(&F, g, 0, "head", -1, 0, 24, 0);

  /* additive rotation with a blend expression: 10 + 0.5·20 = 20 */
  {
    scn_entity *e = fx_entity(&F, "t:add", g);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "head", SCN_ROTATION, "10"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "b", const_anim("animation.b", "head", SCN_ROTATION, "20"), NULL), "0.5");
    anim_bone b = run0(e);
    CHECK_NEAR(b.local_rotation[0], 20.0, 1e-5);
  }
  /* X − this: 30, then "50 − this" → 50; at weight 0.5 → 30 + 0.5·20 = 40 */
  {
    scn_entity *e = fx_entity(&F, "t:this", g);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "head", SCN_ROTATION, "30"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "b", const_anim("animation.b", "head", SCN_ROTATION, "50 - this"), NULL), NULL);
    CHECK_NEAR(run0(e).local_rotation[0], 50.0, 1e-5);
    e->animate[1].blend = fx_prog(&F, "0.5");
    CHECK_NEAR(run0(e).local_rotation[0], 40.0, 1e-5);
  }
  /* positions add; scales multiply: 2 · (1 + 0.5·(3 − 1)) = 4 */
  {
    scn_entity *e = fx_entity(&F, "t:scale", g);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "head", SCN_SCALE, "2"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "b", const_anim("animation.b", "head", SCN_SCALE, "3"), NULL), "0.5");
    fx_animate(&F, e, fx_entity_anim(e, "c", const_anim("animation.c", "head", SCN_POSITION, "1.5"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "d", const_anim("animation.d", "head", SCN_POSITION, "2"), NULL), NULL);
    anim_bone b = run0(e);
    CHECK_NEAR(b.local_scale[0], 4.0, 1e-5);
    CHECK_NEAR(b.local_scale[1], 1.0, 1e-6);
    CHECK_NEAR(b.local_position[0], 3.5, 1e-5);
  }
  /* override_previous_animation: back to rest (geometry rotation 7) before adding 5 → 12 */
  {
    geo_model *g7 = fx_geo(&F, 1);
    fx_bone(&F, g7, 0, "head", -1, 0, 24, 0)->rotation[0] = 7.0f;
    scn_entity *e = fx_entity(&F, "t:ovr", g7);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "head", SCN_ROTATION, "30"), NULL), NULL);
    CHECK_NEAR(run0(e).local_rotation[0], 37.0, 1e-5); /* rest 7 + 30 */
    scn_animation *o = const_anim("animation.o", "head", SCN_ROTATION, "5");
    o->override_previous = true;
    fx_animate(&F, e, fx_entity_anim(e, "o", o, NULL), NULL);
    CHECK_NEAR(run0(e).local_rotation[0], 12.0, 1e-5);
    /* `this` sees the rest value: "0 − this" cancels it */
    scn_entity *e2 = fx_entity(&F, "t:rest", g7);
    fx_animate(&F, e2, fx_entity_anim(e2, "z", const_anim("animation.z", "head", SCN_ROTATION, "-this"), NULL), NULL);
    CHECK_NEAR(run0(e2).local_rotation[0], 0.0, 1e-6);
    /* bind_pose_rotation equal to rotation: rotation ignored (§3.3) */
    g7->bones[0].has_bind_pose = true;
    g7->bones[0].bind_pose_rotation[0] = 7.0f;
    CHECK_NEAR(run0(e).local_rotation[0], 5.0, 1e-5);
  }
  /* blend_weight of the animation multiplies; missing bones are ignored */
  {
    scn_entity *e = fx_entity(&F, "t:bw", g);
    scn_animation *a = const_anim("animation.a", "head", SCN_ROTATION, "40");
    a->blend_weight = fx_expr(&F, "0.25");
    fx_animate(&F, e, fx_entity_anim(e, "a", a, NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "m", const_anim("animation.m", "no_such_bone", SCN_ROTATION, "99"), NULL), NULL);
    CHECK_NEAR(run0(e).local_rotation[0], 10.0, 1e-5);
  }
  /* zero or negative weights contribute nothing */
  {
    scn_entity *e = fx_entity(&F, "t:neg", g);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "head", SCN_ROTATION, "40"), NULL), "-1");
    CHECK_NEAR(run0(e).local_rotation[0], 0.0, 1e-6);
  }
  /* a non-finite channel value: rest value, counted warning naming the bone */
  {
    scn_entity *e = fx_entity(&F, "t:nan", g);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "head", SCN_ROTATION, "10"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "n", const_anim("animation.n", "head", SCN_ROTATION, "math.sqrt(-1 - this)"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "s", const_anim("animation.s", "head", SCN_SCALE, "math.pow(10, 100 + this)"), NULL), NULL);
    int before = F.diags.n_warnings;
    anim_bone b = run0(e);
    CHECK_NEAR(b.local_rotation[0], 10.0, 1e-5);
    CHECK(isfinite(b.local_scale[0]) && b.local_scale[0] == 1.0f);
    for (int i = 0; i < 16; i++) CHECK(isfinite(b.world[i]));
    CHECK(F.diags.n_warnings > before);
    bool named = false;
    for (int i = 0; i < F.diags.count; i++)
      if (F.diags.items[i].code == ANIM_W_NONFINITE && strstr(F.diags.items[i].message, "'head'") &&
          strstr(F.diags.items[i].message, "math.sqrt"))
        named = true;
    CHECK_MSG(named, "non-finite warning names bone and expression");
  }
  /* geometry rest-data queries (§8): bone_origin / get_default_bone_pivot / bone_rotation */
  {
    geo_model *g2 = fx_geo(&F, 2);
    fx_bone(&F, g2, 0, "head", -1, 0, 24, 0);
    fx_bone(&F, g2, 1, "Tail", 0, 1, 10, 7)->rotation[2] = 15.0f;
    scn_entity *e = fx_entity(&F, "t:bq", g2);
    scn_animation *a = fx_anim(&F, "animation.bq", SCN_LOOP_REPEAT, 0.0f, 1);
    fx_key_expr(&F, fx_keys(&F, a, 0, "head", SCN_ROTATION, 1), 0.0f, "query.bone_origin('head').y",
                "query.get_default_bone_pivot('tail', 2)", "query.bone_rotation('tail').z");
    fx_animate(&F, e, fx_entity_anim(e, "bq", a, NULL), NULL);
    anim_bone b = run0(e);
    CHECK_NEAR(b.local_rotation[0], 24.0, 1e-5);
    CHECK_NEAR(b.local_rotation[1], 7.0, 1e-5);
    CHECK_NEAR(b.local_rotation[2], 15.0, 1e-5);
  }
  /* inputs per argument: query.property('ns:x') = 'warm', query.has_armor_slot(1) = 1 */
  {
    scn_entity *e = fx_entity(&F, "t:call", g);
    scn_animation *a = fx_anim(&F, "animation.call", SCN_LOOP_REPEAT, 0.0f, 1);
    fx_key_expr(&F, fx_keys(&F, a, 0, "head", SCN_ROTATION, 1), 0.0f,
                "query.property('test:climate') == 'warm' ? 30 : 5", "query.has_armor_slot(1) * 7 + query.has_armor_slot(2)",
                "query.property('test:other') == 'warm' ? 1 : 2");
    fx_animate(&F, e, fx_entity_anim(e, "c", a, NULL), NULL);
    scn_override q[2] = {{"query.property('test:climate')", 0.0f, "warm"}, {"query.has_armor_slot(1)", 1.0f, NULL}};
    scn_scene_entity pl;
    memset(&pl, 0, sizeof pl);
    pl.queries = q;
    pl.n_queries = 2;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, &pl, 20));
    const anim_bone *b = fx_frame_bone(&r, 0, 0, &F);
    CHECK(b && fabsf(b->local_rotation[0] - 30.0f) < 1e-5f);
    CHECK(b && fabsf(b->local_rotation[1] - 7.0f) < 1e-5f);
    CHECK(b && fabsf(b->local_rotation[2] - 2.0f) < 1e-5f);
    fx_run_end(&r);
  }
  /* an unknown query reads 0 and is one warning per expression, not one per frame */
  {
    scn_entity *e = fx_entity(&F, "t:unk", g);
    fx_animate(&F, e, fx_entity_anim(e, "u", const_anim("animation.u", "head", SCN_ROTATION, "query.no_such_thing + 3"), NULL), NULL);
    int before = F.diags.n_warnings;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, NULL, 20));
    for (int f = 0; f <= 30; f++) CHECK_NEAR(fx_frame_bone(&r, f, 0, &F)->local_rotation[0], 3.0, 1e-6);
    CHECK_INT(F.diags.n_warnings - before, 1);
    CHECK_INT(anim_instance_diag_warnings(r.inst), 1);
    CHECK(anim_instance_warning_events(r.inst) >= 31);
    CHECK(strstr(F.diags.items[F.diags.count - 1].message, "query.no_such_thing") != NULL);
    fx_run_end(&r);
  }
  CHECK_INT(F.diags.n_errors, 0);
  fx_fini(&F);
  return check_summary("anim.combine");
}
