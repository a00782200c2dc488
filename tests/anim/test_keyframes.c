/* test_keyframes — §4.3/§4.4 worked examples: linear, pre/post, Catmull-Rom (with and without
 * the first neighbour), step, hold-first, key_frame_lerp_time, loop/hold/once timing,
 * start_delay and anim_time_update, through the real instance pipeline. */
#include "fixture.h"

static fx F;
static geo_model *G;

/* Rotation of bone 0 at fixed anim_time t (or at frame `frame` when t < 0). */
static float rot_at(const scn_animation *a, float t, int frame, float fps, int axis) {
  scn_entity *e = fx_entity(&F, "test:e", G);
  fx_animate(&F, e, fx_entity_anim(e, "a", a, NULL), NULL);
  scn_scene_entity pl;
  memset(&pl, 0, sizeof pl);
  pl.fixed_anim_time = t >= 0;
  pl.anim_time = t;
  fx_run r;
  CHECK(fx_run_begin(&F, &r, e, &pl, fps));
  const anim_bone *b = fx_frame_bone(&r, t >= 0 ? 0 : frame, 0, &F);
  float v = b ? b->local_rotation[axis] : NAN;
  fx_run_end(&r);
  return v;
}

int main(void) {
  fx_init(&F);
  G = fx_geo(&F, 1);
  fx_bone(&F, G, 0, "head", -1, 0, 24, 0);

  /* linear: 0 → 180 → 360 over 1 s, t = 0.25 → 90 */
  scn_animation *lin = fx_anim(&F, "animation.lin", SCN_LOOP_HOLD, 1.0f, 1);
  scn_keyframe *k = fx_keys(&F, lin, 0, "head", SCN_ROTATION, 3);
  fx_key3(&k[0], 0.0f, 0, 0, 0);
  fx_key3(&k[1], 0.5f, 0, 180, 0);
  fx_key3(&k[2], 1.0f, 0, 360, 0);
  CHECK_NEAR(rot_at(lin, 0.25f, 0, 20, 1), 90.0, 1e-4);
  CHECK_NEAR(rot_at(lin, 0.5f, 0, 20, 1), 180.0, 1e-4); /* exactly at a key: post */

  /* pre/post: 0:[80], 0.4:{pre 80, post 0}, 0.8:[−80]; t=0.2 → 80, t=0.6 → −40 */
  scn_animation *pp = fx_anim(&F, "animation.pp", SCN_LOOP_HOLD, 0.8f, 1);
  k = fx_keys(&F, pp, 0, "head", SCN_ROTATION, 3);
  fx_key3(&k[0], 0.0f, 80, 0, 0);
  fx_key3(&k[1], 0.4f, 80, 0, 0);
  k[1].post[0] = fx_num(0.0f);
  k[1].has_pre_post = true;
  fx_key3(&k[2], 0.8f, -80, 0, 0);
  CHECK_NEAR(rot_at(pp, 0.2f, 0, 20, 0), 80.0, 1e-4);
  CHECK_NEAR(rot_at(pp, 0.6f, 0, 20, 0), -40.0, 1e-4);
  CHECK_NEAR(rot_at(pp, 0.4f, 0, 20, 0), 0.0, 1e-4); /* post from the key time on */

  /* Catmull-Rom: x 0,10,30,20 at t 0..3, t=1.5 → 21.25; without the first key → 20.625 */
  scn_animation *cr = fx_anim(&F, "animation.cr", SCN_LOOP_HOLD, 3.0f, 1);
  k = fx_keys(&F, cr, 0, "head", SCN_ROTATION, 4);
  float xs[4] = {0, 10, 30, 20};
  for (int i = 0; i < 4; i++) {
    fx_key3(&k[i], (float)i, xs[i], 0, 0);
    k[i].lerp = SCN_LERP_CATMULLROM;
  }
  CHECK_NEAR(rot_at(cr, 1.5f, 0, 20, 0), 21.25, 1e-4);
  scn_animation *cr2 = fx_anim(&F, "animation.cr2", SCN_LOOP_HOLD, 3.0f, 1);
  k = fx_keys(&F, cr2, 0, "head", SCN_ROTATION, 3);
  for (int i = 0; i < 3; i++) {
    fx_key3(&k[i], (float)(i + 1), xs[i + 1], 0, 0);
    k[i].lerp = SCN_LERP_CATMULLROM;
  }
  CHECK_NEAR(rot_at(cr2, 1.5f, 0, 20, 0), 20.625, 1e-4);
  /* a split pre/post on `before` drops its neighbour: p0 = p1 → same as without a first key */
  cr->bones[0].channels[SCN_ROTATION].keys[1].has_pre_post = true;
  CHECK_NEAR(rot_at(cr, 1.5f, 0, 20, 0), 20.625, 1e-4);

  /* step holds before.post; before the first key: its pre */
  scn_animation *st = fx_anim(&F, "animation.st", SCN_LOOP_HOLD, 2.0f, 1);
  k = fx_keys(&F, st, 0, "head", SCN_ROTATION, 2);
  fx_key3(&k[0], 0.5f, 10, 0, 0);
  k[0].lerp = SCN_LERP_STEP;
  fx_key3(&k[1], 1.5f, 20, 0, 0);
  CHECK_NEAR(rot_at(st, 1.0f, 0, 20, 0), 10.0, 1e-5);
  CHECK_NEAR(rot_at(st, 0.1f, 0, 20, 0), 10.0, 1e-5);
  CHECK_NEAR(rot_at(st, 1.9f, 0, 20, 0), 20.0, 1e-5);

  /* key_frame_lerp_time inside key expressions */
  scn_animation *kl = fx_anim(&F, "animation.kl", SCN_LOOP_HOLD, 1.0f, 1);
  k = fx_keys(&F, kl, 0, "head", SCN_ROTATION, 2);
  fx_key_expr(&F, &k[0], 0.0f, "query.key_frame_lerp_time * 100", "0", "0");
  fx_key_expr(&F, &k[1], 1.0f, "query.key_frame_lerp_time * 100", "0", "0");
  CHECK_NEAR(rot_at(kl, 0.25f, 0, 20, 0), 25.0, 1e-4);

  /* §4.4: L = 2, anim_time 5.3 → loop samples 1.3, hold 2.0, once finished (no contribution) */
  scn_loop loops[3] = {SCN_LOOP_REPEAT, SCN_LOOP_HOLD, SCN_LOOP_ONCE};
  double expect[3] = {13.0, 20.0, 0.0};
  for (int m = 0; m < 3; m++) {
    scn_animation *lp = fx_anim(&F, "animation.lp", loops[m], 2.0f, 1);
    k = fx_keys(&F, lp, 0, "head", SCN_ROTATION, 2);
    fx_key3(&k[0], 0.0f, 0, 0, 0);
    fx_key3(&k[1], 2.0f, 20, 0, 0);
    CHECK_NEAR(rot_at(lp, 5.3f, 0, 20, 0), expect[m], 1e-3);
    /* simulated time: frame 106 at 20 fps = 5.3 s */
    CHECK_NEAR(rot_at(lp, -1, 106, 20, 0), expect[m], 1e-3);
    /* once, still inside the length: plays */
    CHECK_NEAR(rot_at(lp, -1, 20, 20, 0), 10.0, 1e-3);
  }
  /* a still by query.anim_time (§4.4 offline note) = the scene's fixed anim_time */
  {
    scn_entity *e = fx_entity(&F, "test:e", G);
    fx_animate(&F, e, fx_entity_anim(e, "a", lin, NULL), NULL);
    scn_override q[2] = {{"query.anim_time", 0.25f, NULL}, {"query.life_time", 9.0f, NULL}};
    scn_scene_entity pl;
    memset(&pl, 0, sizeof pl);
    pl.queries = q;
    pl.n_queries = 2;
    int w0 = F.diags.n_warnings;
    fx_run r;
    CHECK(fx_run_begin(&F, &r, e, &pl, 20));
    CHECK_NEAR(fx_frame_bone(&r, 17, 0, &F)->local_rotation[1], 90.0, 1e-4);
    CHECK_NEAR(r.fr.time, 17 * 0.05, 1e-5);  /* life_time cannot be set: warned, ignored */
    CHECK_INT(F.diags.n_warnings - w0, 1);
    fx_run_end(&r);
  }
  /* loop: t = L samples the end (BB), not the start */
  {
    scn_animation *lp = fx_anim(&F, "animation.lpend", SCN_LOOP_REPEAT, 2.0f, 1);
    k = fx_keys(&F, lp, 0, "head", SCN_ROTATION, 2);
    fx_key3(&k[0], 0.0f, 0, 0, 0);
    fx_key3(&k[1], 2.0f, 20, 0, 0);
    CHECK_NEAR(rot_at(lp, 2.0f, 0, 20, 0), 20.0, 1e-4);
  }

  /* start_delay 0.5 s: nothing before, then anim_time from 0 */
  {
    scn_animation *sd = fx_anim(&F, "animation.sd", SCN_LOOP_HOLD, 1.0f, 1);
    k = fx_keys(&F, sd, 0, "head", SCN_ROTATION, 2);
    fx_key3(&k[0], 0.0f, 5, 0, 0);
    fx_key3(&k[1], 1.0f, 15, 0, 0);
    sd->start_delay = fx_prog(&F, "0.5");
    CHECK_NEAR(rot_at(sd, -1, 5, 20, 0), 0.0, 1e-5);   /* t = 0.25: waiting → rest */
    CHECK_NEAR(rot_at(sd, -1, 10, 20, 0), 5.0, 1e-4);  /* t = 0.5: starts at anim_time 0 */
    CHECK_NEAR(rot_at(sd, -1, 15, 20, 0), 7.5, 1e-3);  /* anim_time 0.25 */
  }
  /* anim_time_update: twice as fast */
  {
    scn_animation *au = fx_anim(&F, "animation.au", SCN_LOOP_HOLD, 10.0f, 1);
    k = fx_keys(&F, au, 0, "head", SCN_ROTATION, 2);
    fx_key3(&k[0], 0.0f, 0, 0, 0);
    fx_key3(&k[1], 10.0f, 100, 0, 0);
    au->anim_time_update = fx_prog(&F, "query.anim_time + query.delta_time * 2");
    CHECK_NEAR(rot_at(au, -1, 10, 20, 0), 10.0, 1e-3); /* anim_time 1.0 at t = 0.5 */
  }
  /* loop_delay 0.5: a 1.5 s cycle holding the last pose during the delay [infer, §4.4] */
  {
    scn_animation *ld = fx_anim(&F, "animation.ld", SCN_LOOP_REPEAT, 1.0f, 1);
    k = fx_keys(&F, ld, 0, "head", SCN_ROTATION, 2);
    fx_key3(&k[0], 0.0f, 0, 0, 0);
    fx_key3(&k[1], 1.0f, 10, 0, 0);
    ld->loop_delay = fx_prog(&F, "0.5");
    CHECK_NEAR(rot_at(ld, -1, 10, 20, 0), 5.0, 1e-3);  /* 0.5 s */
    CHECK_NEAR(rot_at(ld, -1, 24, 20, 0), 10.0, 1e-3); /* 1.2 s: in the delay, last pose */
    CHECK_NEAR(rot_at(ld, -1, 32, 20, 0), 1.0, 1e-3);  /* 1.6 s: 0.1 s into the second cycle */
  }
  CHECK_INT(F.diags.n_errors, 0);
  fx_fini(&F);
  return check_summary("anim.keyframes");
}
