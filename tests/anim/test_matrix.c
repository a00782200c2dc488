/* test_matrix — §3.5/§3.8 through the real bone matrices: the nose rotations, the body → arm
 * chain (hand point), the position and scale examples, model scale, relative_to entity,
 * entity placement, and the raw row-major conversion used by `mobrender pose --json`. */
#include "fixture.h"

static fx F;

static void xform(const float m[16], const float p[3], float out[3]) {
  for (int r = 0; r < 3; r++) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
}
/* World point in raw coordinates of a raw model point through bone `bi` of layer 0. */
static void raw_through(const anim_frame *fr, int bi, float x, float y, float z, float out[3]) {
  float raw[3] = {x, y, z}, b[3], w[3];
  geo_point_to_b(raw, b);
  xform(fr->layers[0].bones[bi].world, b, w);
  geo_point_to_b(w, out); /* the flip is its own inverse */
}

static scn_animation *const_anim(const char *id, const char *bone, scn_channel_id ch, float x, float y, float z) {
  scn_animation *a = fx_anim(&F, id, SCN_LOOP_REPEAT, 0.0f, 1);
  fx_key3(fx_keys(&F, a, 0, bone, ch, 1), 0.0f, x, y, z);
  return a;
}

static void frame0(scn_entity *e, const scn_scene_entity *pl, fx_run *r) {
  CHECK(fx_run_begin(&F, r, e, pl, 20));
  CHECK(fx_frame_bone(r, 0, 0, &F) != NULL);
}

int main(void) {
  fx_init(&F);
  float p[3];

  /* §3.5: nose (0,24,−4) about pivot (0,24,0): rx = +30 → (0, 22, −3.464); ry = +45 → (−2.828, 24, −2.828) */
  {
    geo_model *g = fx_geo(&F, 1);
    fx_bone(&F, g, 0, "head", -1, 0, 24, 0)->rotation[0] = 30.0f;
    fx_run r;
    frame0(fx_entity(&F, "t:nose", g), NULL, &r);
    raw_through(&r.fr, 0, 0, 24, -4, p);
    CHECK_NEAR(p[0], 0.0, 1e-4);
    CHECK_NEAR(p[1], 22.0, 1e-4);
    CHECK_NEAR(p[2], -3.4641, 1e-3);
    fx_run_end(&r);
    g->bones[0].rotation[0] = 0.0f;
    g->bones[0].rotation[1] = 45.0f;
    frame0(fx_entity(&F, "t:nose", g), NULL, &r);
    raw_through(&r.fr, 0, 0, 24, -4, p);
    CHECK_NEAR(p[0], -2.8284, 1e-3);
    CHECK_NEAR(p[1], 24.0, 1e-4);
    CHECK_NEAR(p[2], -2.8284, 1e-3);
    fx_run_end(&r);
  }
  /* §3.8 chain: body (0,24,0) rot (0,30,0); rightArm (−5,22,0) rot (−90,0,0); hand (−6,12,0)
   * → raw (−10.196, 22, −5.660), B (10.196, 22, −5.660). Rotations given as animation
   * channels (summed onto rest 0) to go through the accumulation path. */
  {
    geo_model *g = fx_geo(&F, 3);
    fx_bone(&F, g, 0, "body", -1, 0, 24, 0);
    fx_bone(&F, g, 1, "rightArm", 0, -5, 22, 0);
    fx_bone(&F, g, 2, "head", 0, 0, 24, 0);
    scn_entity *e = fx_entity(&F, "t:chain", g);
    fx_animate(&F, e, fx_entity_anim(e, "b", const_anim("animation.b", "body", SCN_ROTATION, 0, 30, 0), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "a", const_anim("animation.a", "rightarm", SCN_ROTATION, -90, 0, 0), NULL), NULL);
    fx_animate(&F, e, fx_entity_anim(e, "h", const_anim("animation.h", "head", SCN_POSITION, 1, 0, 0), NULL), NULL);
    fx_run r;
    frame0(e, NULL, &r);
    raw_through(&r.fr, 1, -6, 12, 0, p);
    CHECK_NEAR(p[0], -10.196, 1e-3);
    CHECK_NEAR(p[1], 22.0, 1e-4);
    CHECK_NEAR(p[2], -5.660, 1e-3);
    float hb[3] = {6, 12, 0}, w[3];
    xform(r.fr.layers[0].bones[1].world, hb, w);
    CHECK_NEAR(w[0], 10.196, 1e-3);
    CHECK_NEAR(w[2], -5.660, 1e-3);
    /* position example: head's animated (1,0,0) moves its pivot to (0.866, 24, −0.5) */
    raw_through(&r.fr, 2, 0, 24, 0, p);
    CHECK_NEAR(p[0], 0.8660, 1e-3);
    CHECK_NEAR(p[1], 24.0, 1e-4);
    CHECK_NEAR(p[2], -0.5, 1e-3);
    /* raw row-major matrices as printed by `pose --json` act on raw points directly */
    float rows[16], raw[3] = {-6, 12, 0};
    anim_matrix_b_to_raw_rows(r.fr.layers[0].bones[1].world, rows);
    float q[3];
    for (int i = 0; i < 3; i++) q[i] = rows[i * 4] * raw[0] + rows[i * 4 + 1] * raw[1] + rows[i * 4 + 2] * raw[2] + rows[i * 4 + 3];
    CHECK_NEAR(q[0], -10.196, 1e-3);
    CHECK_NEAR(q[2], -5.660, 1e-3);
    fx_run_end(&r);

    /* relative_to entity: the head's rotation ignores the body's (still follows its pivot) */
    scn_animation *look = const_anim("animation.look", "head", SCN_ROTATION, 0, 0, 0);
    look->bones[0].rotation_relative_to_entity = true;
    fx_animate(&F, e, fx_entity_anim(e, "l", look, NULL), NULL);
    frame0(e, NULL, &r);
    const float *m = r.fr.layers[0].bones[2].world;
    CHECK_NEAR(m[0], 1.0, 1e-5);
    CHECK_NEAR(m[5], 1.0, 1e-5);
    CHECK_NEAR(m[10], 1.0, 1e-5);
    CHECK_NEAR(m[8], 0.0, 1e-5);
    raw_through(&r.fr, 2, 0, 24, 0, p);
    CHECK_NEAR(p[0], 0.8660, 1e-3); /* pivot still carried by the body */
    raw_through(&r.fr, 2, 0, 24, -4, p); /* nose points straight forward */
    CHECK_NEAR(p[0], 0.8660, 1e-3);
    CHECK_NEAR(p[2], -4.5, 1e-3);
    fx_run_end(&r);
  }
  /* scale example: head scale 2 about (0,24,0) maps (0,28,−4) to (0,32,−8); model scale 2 about the feet */
  {
    geo_model *g = fx_geo(&F, 1);
    fx_bone(&F, g, 0, "head", -1, 0, 24, 0);
    scn_entity *e = fx_entity(&F, "t:scale", g);
    fx_animate(&F, e, fx_entity_anim(e, "s", const_anim("animation.s", "head", SCN_SCALE, 2, 2, 2), NULL), NULL);
    fx_run r;
    frame0(e, NULL, &r);
    raw_through(&r.fr, 0, 0, 28, -4, p);
    CHECK_NEAR(p[1], 32.0, 1e-4);
    CHECK_NEAR(p[2], -8.0, 1e-4);
    fx_run_end(&r);
    e->scale = fx_prog(&F, "2");
    frame0(e, NULL, &r);
    raw_through(&r.fr, 0, 0, 28, -4, p);
    CHECK_NEAR(p[1], 64.0, 1e-4);
    CHECK_NEAR(p[2], -16.0, 1e-4);
    CHECK_NEAR(r.fr.layers[0].model_scale[0], 2.0, 1e-6);
    fx_run_end(&r);
  }
  /* placement: world = pos + Ry(180° − yaw)·p_B/16; yaw 0 maps raw (x,y,z) to (x,y,−z)/16 */
  {
    geo_model *g = fx_geo(&F, 1);
    fx_bone(&F, g, 0, "root", -1, 0, 0, 0);
    scn_scene_entity pl;
    memset(&pl, 0, sizeof pl);
    pl.position[0] = 1, pl.position[1] = 2, pl.position[2] = 3;
    fx_run r;
    frame0(fx_entity(&F, "t:place", g), &pl, &r);
    float raw[3] = {16, 32, 48}, b[3], w[3];
    geo_point_to_b(raw, b);
    xform(r.fr.entity_to_world, b, w);
    CHECK_NEAR(w[0], 2.0, 1e-5);
    CHECK_NEAR(w[1], 4.0, 1e-5);
    CHECK_NEAR(w[2], 0.0, 1e-5);
    fx_run_end(&r);
    /* yaw 90 faces −X (west): the entity's front (raw −z) points to −X */
    pl.yaw = 90.0f;
    pl.position[0] = pl.position[1] = pl.position[2] = 0;
    frame0(fx_entity(&F, "t:place", g), &pl, &r);
    float front[3] = {0, 0, -16};
    geo_point_to_b(front, b);
    xform(r.fr.entity_to_world, b, w);
    CHECK_NEAR(w[0], -1.0, 1e-5);
    CHECK_NEAR(w[2], 0.0, 1e-5);
    fx_run_end(&r);
  }
  CHECK_INT(F.diags.n_errors, 0);
  fx_fini(&F);
  return check_summary("anim.matrix");
}
