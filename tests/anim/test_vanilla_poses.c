/* test_vanilla_poses — hand-worked bone positions of vanilla mobs whose setup animations use
 * `X − this` on positions (the rule in docs/animation.md): the wolf standing and sitting, the
 * enderman (children of body) and the parrot; the iron golem, whose first render controller no
 * pack defines, drawn with its default layer. Skips (77) when the vanilla pack is absent. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "anim.h"
#include "check.h"

static scn_pack *P;
static mr_diags D;

typedef struct run {
  anim_instance *inst;
  mr_arena arena;
  anim_frame fr;
  scn_scene_entity pl;
} run;

static bool run_frame0v(run *r, const char *id, scn_override *q, int nq, scn_override *v, int nv) {
  memset(r, 0, sizeof *r);
  mr_arena_init(&r->arena, 0);
  r->pl.identifier = r->pl.name = id;
  r->pl.queries = q;
  r->pl.n_queries = nq;
  r->pl.variables = v;
  r->pl.n_variables = nv;
  const scn_entity *e = scn_pack_entity(P, id);
  CHECK_MSG(e != NULL, "entity %s", id);
  if (!e) return false;
  anim_options o = {&r->pl, 20.0f};
  r->inst = anim_instance_create(P, e, &o, &D);
  CHECK_MSG(r->inst != NULL, "instance of %s", id);
  if (!r->inst) return false;
  bool ok = anim_instance_frame(r->inst, 0, &r->arena, &r->fr, &D) && r->fr.n_layers >= 1;
  CHECK_MSG(ok, "%s frame 0", id);
  return ok;
}
static bool run_frame0(run *r, const char *id, scn_override *q, int nq) { return run_frame0v(r, id, q, nq, NULL, 0); }
static const char *ctrl_state(run *r, const char *ctrl) {
  for (int i = 0; i < r->fr.n_controllers; i++)
    if (r->fr.controllers[i].controller && strcmp(r->fr.controllers[i].controller, ctrl) == 0)
      return r->fr.controllers[i].state ? r->fr.controllers[i].state : "(none)";
  return "(absent)";
}
static void run_end(run *r) {
  anim_instance_destroy(r->inst);
  mr_arena_fini(&r->arena);
}
static const anim_bone *bone(run *r, const char *name) {
  static anim_bone zero;
  int b = geo_model_find_bone(r->fr.layers[0].geometry, name);
  CHECK_MSG(b >= 0, "bone %s", name);
  return b >= 0 ? &r->fr.layers[0].bones[b] : &zero;
}
static void pose_raw(const anim_bone *b, const float raw[3], float out[3]) {
  float p[3] = {-raw[0], raw[1], raw[2]};
  const float *m = b->world;
  float q[3];
  for (int i = 0; i < 3; i++) q[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
  out[0] = -q[0], out[1] = q[1], out[2] = q[2];
}
#define CHECK_POS(r, name, x, y, z)                               \
  do {                                                            \
    const anim_bone *bn_ = bone((r), (name));                      \
    CHECK_NEAR(bn_->local_position[0], (x), 1e-4);                 \
    CHECK_NEAR(bn_->local_position[1], (y), 1e-4);                 \
    CHECK_NEAR(bn_->local_position[2], (z), 1e-4);                 \
  } while (0)
#define CHECK_POINT(r, name, x, y, z, ex, ey, ez, eps)             \
  do {                                                            \
    float in_[3] = {(x), (y), (z)}, o_[3];                        \
    pose_raw(bone((r), (name)), in_, o_);                         \
    CHECK_NEAR(o_[0], (ex), (eps));                               \
    CHECK_NEAR(o_[1], (ey), (eps));                               \
    CHECK_NEAR(o_[2], (ez), (eps));                               \
  } while (0)

/* geometry.wolf (all bones roots, local = pivot − (0,24,0)); animation.wolf.setup sets the
 * Java setPos values: body (0,−14,2), legs (−2.5|0.5, −16, 7|−4), tail (−1,−12,8) = their rest
 * ⇒ Δ 0; upperbody (−1,−14,−3) vs rest (−1,−14,2) ⇒ Δz −5; body/upperbody rotation 90. */
static void test_wolf(void) {
  run r;
  if (run_frame0(&r, "minecraft:wolf", NULL, 0)) {
    CHECK_POS(&r, "body", 0, 0, 0);
    CHECK_POS(&r, "leg0", 0, 0, 0);
    CHECK_POS(&r, "leg3", 0, 0, 0);
    CHECK_POS(&r, "tail", 0, 0, 0);
    CHECK_POS(&r, "upperBody", 0, 0, -5);
    CHECK_NEAR(bone(&r, "body")->local_rotation[0], 90.0, 1e-4);
    /* feet on the ground: leg0's cube corner (−2.5, 0, 6) stays put */
    CHECK_POINT(&r, "leg0", -2.5f, 0, 6, -2.5, 0, 6, 1e-4);
    /* body pivot (0,10,2), Rx(+90) maps (dx,dy,dz) → (dx, dz, −dy): the cube corner
     * (−3, 3, −1) (d = (−3,−7,−3)) lands at (−3, 10−3, 2+7) = (−3, 7, 9) */
    CHECK_POINT(&r, "body", -3, 3, -1, -3, 7, 9, 1e-4);
    run_end(&r);
  }
  /* sitting (one transition at frame 0): animation.wolf.sitting after setup: body (0,−18,0)
   * ⇒ Δ (0,−4,−2) rot 45; leg0 (−2.5,−22,2) ⇒ (0,−6,−5) rot 270; leg2 (−2.49,−17,−4) ⇒
   * (0.01,−1,0) rot 333; tail (−1,−21,6) ⇒ (0,−9,−2); upperbody (−1,−16,−3) ⇒ (0,−2,−5) rot 72 */
  scn_override sit[1] = {{"query.is_sitting", 1.0f, NULL}};
  if (run_frame0(&r, "minecraft:wolf", sit, 1)) {
    CHECK_POS(&r, "body", 0, -4, -2);
    CHECK_NEAR(bone(&r, "body")->local_rotation[0], 45.0, 1e-4);
    CHECK_POS(&r, "leg0", 0, -6, -5);
    CHECK_NEAR(bone(&r, "leg0")->local_rotation[0], 270.0, 1e-4);
    CHECK_POS(&r, "leg2", 0.01f, -1, 0);
    CHECK_NEAR(bone(&r, "leg2")->local_rotation[0], 333.0, 1e-4);
    CHECK_POS(&r, "tail", 0, -9, -2);
    CHECK_POS(&r, "upperBody", 0, -2, -5);
    CHECK_NEAR(bone(&r, "upperBody")->local_rotation[0], 72.0, 1e-4);
    run_end(&r);
  }
}

/* geometry.enderman.v1.8: body root (pivot 38 ⇒ local y 14), head child of body (24−38 = −14),
 * hat child of head (38−24 = 14), legs children of body (26−38 = −12), arms (5|−3, 36−38, 0).
 * animation.enderman.base_pose: body "11 − this" ⇒ Δy −3; head "−this" ⇒ +14; hat "−this" ⇒
 * −14; legs "−5 − this" ⇒ +7; arms "4 − this" / "−4 − this" ⇒ Δx −1 each. So the head (cube
 * bottom 24) sits on the body top (38 − 3 = 35) and the 30-long legs (cube bottom −4) reach
 * y = −4 − 3 + 7 = 0. */
static void test_enderman(void) {
  run r;
  if (!run_frame0(&r, "minecraft:enderman", NULL, 0)) return;
  CHECK_STR(r.fr.layers[0].geometry->identifier, "geometry.enderman.v1.8");
  CHECK_POS(&r, "body", 0, -3, 0);
  CHECK_POS(&r, "head", 0, 14, 0);
  CHECK_POS(&r, "hat", 0, -14, 0);
  CHECK_POS(&r, "leftLeg", 0, 7, 0);
  CHECK_POS(&r, "rightLeg", 0, 7, 0);
  CHECK_POS(&r, "leftArm", -1, 0, 0);
  CHECK_POS(&r, "rightArm", -1, 0, 0);
  CHECK_POINT(&r, "head", -4, 24, -4, -4, 35, -4, 1e-3);
  CHECK_POINT(&r, "leftLeg", 2, 26, 0, 2, 30, 0, 1e-3);
  /* the idle bob turns the legs by ~0.1°: 30 units off the pivot that moves the foot < 0.06 */
  CHECK_POINT(&r, "leftLeg", 2, -4, 0, 2, 0, 0, 0.06);
  run_end(&r);
}

/* geometry.parrot: leg0 pivot (1.5,1,−0.5) child of body (0,7.5,−3) ⇒ local y −6.5;
 * animation.parrot.base "−6.0 − this" ⇒ Δy +0.5, z −0.5 (plain) ⇒ pivot at (1.5, 1.5, −1);
 * wing0 local x 1.5, "1.5 − this" ⇒ Δx 0 (the wing stays on the body). */
static void test_parrot(void) {
  run r;
  if (!run_frame0(&r, "minecraft:parrot", NULL, 0)) return;
  CHECK_POS(&r, "leg0", 0, 0.5f, -0.5f);
  CHECK_POS(&r, "wing0", 0, 0, 0);
  CHECK_POINT(&r, "leg0", 1.5f, 1, -0.5f, 1.5, 1.5, -1, 1e-4);
  run_end(&r);
}

/* variable.attack_time starts at 0 (§8), so controller.animation.humanoid.attack (enderman)
 * (`attack_time >= 0` → attacking) is in `attacking` at rest; at attack_time 0 that is the rest
 * pose: animation.humanoid.attack.rotations gives rightarm x = sin(1 − (1 − 0)³·180) = sin(−179°)
 * = −0.017452 and body y = sin(0)·11.46 − this = 0. With attack_time −1 it stays in `default`. */
static void test_attack_default(void) {
  run r;
  float with_attack = 0.0f, without = 0.0f;
  if (run_frame0(&r, "minecraft:enderman", NULL, 0)) {
    CHECK_STR(ctrl_state(&r, "controller.animation.humanoid.attack"), "attacking");
    with_attack = bone(&r, "rightArm")->local_rotation[0];
    CHECK_NEAR(bone(&r, "body")->local_rotation[1], 0.0, 1e-5);
    run_end(&r);
  }
  scn_override idle[1] = {{"variable.attack_time", -1.0f, NULL}};
  if (run_frame0v(&r, "minecraft:enderman", NULL, 0, idle, 1)) {
    CHECK_STR(ctrl_state(&r, "controller.animation.humanoid.attack"), "default");
    without = bone(&r, "rightArm")->local_rotation[0];
    run_end(&r);
  }
  CHECK_NEAR(with_attack - without, -0.017452, 1e-4);
}

static void test_missing_rc(void) {
  /* a render controller that no pack defines (controller.render.iron_golem in this pack):
   * its layer is the entity's default one, so the golem is not drawn as its cracks alone */
  run g;
  if (run_frame0(&g, "minecraft:iron_golem", NULL, 0)) {
    CHECK_INT(g.fr.n_layers, 2);
    const anim_layer *L0 = &g.fr.layers[0];
    CHECK(L0->rc == NULL);
    CHECK(L0->geometry && strcmp(L0->geometry->identifier, "geometry.irongolem") == 0);
    CHECK_INT(L0->n_textures, 1);
    const char *ref = L0->n_textures == 1 && L0->textures[0] ? L0->textures[0]->ref : "";
    CHECK_MSG(strcmp(ref, "textures/entity/iron_golem") == 0, "default texture %s", ref);
    CHECK(g.fr.layers[1].rc != NULL && strstr(g.fr.layers[1].rc->identifier, "cracks") != NULL);
  }
  run_end(&g);
}

int main(void) {
  const char *dir = MR_SHARED_DIR "/vanilla/resource_pack";
  struct stat st;
  if (stat(dir, &st) != 0) CHECK_SKIP("no vanilla pack at %s", dir);
  mr_diags_init(&D);
  P = scn_pack_open(&dir, 1, &D);
  CHECK(P != NULL);
  if (P) {
    test_wolf();
    test_enderman();
    test_parrot();
    test_attack_default();
    test_missing_rc();
    scn_pack_close(P);
  }
  mr_diags_fini(&D);
  return check_summary("anim.vanilla_poses");
}
