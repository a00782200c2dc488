/* test_this_position — `this` in a position channel (docs/animation.md, "Channels and bones"):
 * it sees the bone's local position (pivot − parent pivot; a root's pivot − (0, 24, 0)) plus
 * the offsets accumulated so far, so `X − this` sets the absolute local position X while the
 * offset Δ of §3.8 stays value − this. All numbers worked by hand below. */
#include "fixture.h"

static fx F;
static geo_model *G;

static scn_animation *pos_anim(const char *id, const char *bone, const char *x, const char *y, const char *z) {
  scn_animation *a = fx_anim(&F, id, SCN_LOOP_REPEAT, 0.0f, 1);
  scn_keyframe *k = fx_keys(&F, a, 0, bone, SCN_POSITION, 1);
  fx_key_expr(&F, k, 0.0f, x, y, z);
  return a;
}

/* Frame 0 of the entity: both bones. */
static void run0(scn_entity *e, anim_bone out[2]) {
  fx_run r;
  memset(out, 0, 2 * sizeof *out);
  CHECK(fx_run_begin(&F, &r, e, NULL, 20));
  const anim_bone *b = fx_frame_bone(&r, 0, 0, &F);
  CHECK(b != NULL);
  if (b) out[0] = b[0], out[1] = b[1];
  fx_run_end(&r);
}

/* A raw model point through a B-space world matrix, back to raw. */
static void pose_raw(const anim_bone *b, const float raw[3], float out[3]) {
  float p[3] = {-raw[0], raw[1], raw[2]};
  const float *m = b->world;
  float q[3];
  for (int i = 0; i < 3; i++) q[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
  out[0] = -q[0], out[1] = q[1], out[2] = q[2];
}

int main(void) {
  fx_init(&F);
  G = fx_geo(&F, 2);
  fx_bone(&F, G, 0, "root", -1, 2, 10, -3);  /* local position (2, 10 − 24, −3) = (2, −14, −3) */
  fx_bone(&F, G, 1, "child", 0, 3, 14, -1);  /* local position (3−2, 14−10, −1+3) = (1, 4, 2) */

  /* root: ["-this", "-16 - this", "5 - this"] → value (−2, −16+14, 5+3) = (−2, −2, 8) = Δ;
   * its pivot (2, 10, −3) moves to (0, 8, 5); the child follows by the same Δ */
  {
    scn_entity *e = fx_entity(&F, "t:abs", G);
    fx_animate(&F, e, fx_entity_anim(e, "a", pos_anim("animation.abs", "root", "-this", "-16 - this", "5 - this"), NULL),
               NULL);
    anim_bone b[2];
    run0(e, b);
    CHECK_NEAR(b[0].local_position[0], -2.0, 1e-5);
    CHECK_NEAR(b[0].local_position[1], -2.0, 1e-5);
    CHECK_NEAR(b[0].local_position[2], 8.0, 1e-5);
    float o[3], piv[3] = {2, 10, -3}, cpiv[3] = {3, 14, -1};
    pose_raw(&b[0], piv, o);
    CHECK_NEAR(o[0], 0.0, 1e-4);
    CHECK_NEAR(o[1], 8.0, 1e-4);
    CHECK_NEAR(o[2], 5.0, 1e-4);
    pose_raw(&b[1], cpiv, o);
    CHECK_NEAR(o[0], 1.0, 1e-4);
    CHECK_NEAR(o[1], 12.0, 1e-4);
    CHECK_NEAR(o[2], 7.0, 1e-4);
  }
  /* child: ["this", "this", "this"] reads its local position (1, 4, 2), relative to the parent */
  {
    scn_entity *e = fx_entity(&F, "t:read", G);
    fx_animate(&F, e, fx_entity_anim(e, "a", pos_anim("animation.read", "child", "this", "this", "this"), NULL), NULL);
    anim_bone b[2];
    run0(e, b);
    CHECK_NEAR(b[1].local_position[0], 1.0, 1e-5);
    CHECK_NEAR(b[1].local_position[1], 4.0, 1e-5);
    CHECK_NEAR(b[1].local_position[2], 2.0, 1e-5);
    CHECK_NEAR(b[0].local_position[1], 0.0, 1e-6); /* untouched bone keeps Δ = 0 */
  }
  /* earlier animations count: +1 on x, then "-this" sees 2 + 1 = 3 → Δ = 1 − 3 = −2 (the pivot
   * at model x 0); at weight 0.5: 1 + 0.5·(−3) = −0.5 */
  {
    scn_entity *e = fx_entity(&F, "t:chain", G);
    fx_animate(&F, e, fx_entity_anim(e, "a", pos_anim("animation.one", "root", "1", "0", "0"), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "b", pos_anim("animation.zero", "root", "-this", "0", "0"), NULL), NULL);
    anim_bone b[2];
    run0(e, b);
    CHECK_NEAR(b[0].local_position[0], -2.0, 1e-5);
    e->animate[1].blend = fx_prog(&F, "0.5");
    run0(e, b);
    CHECK_NEAR(b[0].local_position[0], -0.5, 1e-5);
  }
  /* plain numbers stay additive offsets (no `this`): (1.5, −1, 0) */
  {
    scn_entity *e = fx_entity(&F, "t:plain", G);
    fx_animate(&F, e, fx_entity_anim(e, "a", pos_anim("animation.plain", "child", "1.5", "-1", "0"), NULL), NULL);
    anim_bone b[2];
    run0(e, b);
    CHECK_NEAR(b[1].local_position[0], 1.5, 1e-6);
    CHECK_NEAR(b[1].local_position[1], -1.0, 1e-6);
  }
  fx_fini(&F);
  return check_summary("anim.this_position");
}
