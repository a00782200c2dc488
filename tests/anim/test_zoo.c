/* test_zoo — the project's own test zoo (scenes/packs/zoo) through scene + anim: every number
 * below is worked by hand from the zoo files' stated purposes (their header comments) and
 * bedrock-format.md, not read off the implementation. */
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
  scn_scene_entity pl;
} run;

static bool run_begin(run *r, const char *id, scn_override *q, int nq) {
  memset(r, 0, sizeof *r);
  r->pl.identifier = id;
  r->pl.name = id;
  r->pl.queries = q;
  r->pl.n_queries = nq;
  const scn_entity *e = scn_pack_entity(P, id);
  CHECK_MSG(e != NULL, "entity %s loads", id);
  if (!e) return false;
  anim_options o = {.placement = &r->pl, .fps = 20.0f};
  r->inst = anim_instance_create(P, e, &o, &D);
  mr_arena_init(&r->arena, 0);
  CHECK_MSG(r->inst != NULL, "instance of %s", id);
  return r->inst != NULL;
}
static bool run_frame(run *r, int frame) {
  mr_arena_reset(&r->arena);
  bool ok = anim_instance_frame(r->inst, frame, &r->arena, &r->fr, &D) && r->fr.n_layers >= 1;
  CHECK_MSG(ok, "frame %d evaluates", frame);
  return ok;
}
static const anim_layer *layer0(run *r) { return &r->fr.layers[0]; }
static int bone_index(run *r, const char *name) {
  int b = geo_model_find_bone(layer0(r)->geometry, name);
  CHECK_MSG(b >= 0, "bone %s exists", name);
  return b;
}
static const anim_bone *bone(run *r, const char *name) {
  int b = bone_index(r, name);
  static anim_bone zero;
  return b >= 0 ? &layer0(r)->bones[b] : &zero;
}
static void run_end(run *r) {
  anim_instance_destroy(r->inst);
  mr_arena_fini(&r->arena);
}

/* A raw model point through a bone's B-space world matrix, back to raw. */
static void pose_raw(const anim_bone *b, const float raw[3], float out[3]) {
  float p[3] = {-raw[0], raw[1], raw[2]};
  const float *m = b->world; /* column-major */
  float q[3];
  for (int i = 0; i < 3; i++) q[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
  out[0] = -q[0], out[1] = q[1], out[2] = q[2];
}

#define CHECK_POINT(b, x, y, z, ex, ey, ez)                 \
  do {                                                      \
    float in_[3] = {(x), (y), (z)}, o_[3];                  \
    pose_raw((b), in_, o_);                                 \
    CHECK_NEAR(o_[0], (ex), 1e-3);                          \
    CHECK_NEAR(o_[1], (ey), 1e-3);                          \
    CHECK_NEAR(o_[2], (ez), 1e-3);                          \
  } while (0)

/* axis_rig.geo.json: the tip centres of the ±45° arms (worked in its header comment). */
static void test_axis_rig(void) {
  run r;
  if (!run_begin(&r, "mobrender:axis_rig", NULL, 0)) return;
  if (run_frame(&r, 0)) {
    CHECK_POINT(bone(&r, "rx_pos"), -9, 13, 0, -9, 9.778f, -7.778f);  /* +rx: tip to the front (−Z) */
    CHECK_POINT(bone(&r, "ry_pos"), 0, 4, -11, -7.778f, 4, -7.778f);  /* +ry: front to the right (−X) */
    CHECK_POINT(bone(&r, "rz_pos"), 5, 13, 0, 12.778f, 9.778f, 0);    /* +rz: left side down */
    CHECK_POINT(bone(&r, "rz_neg"), 9, 13, 0, 9 - 7.778f, 9.778f, 0);
    CHECK_POINT(bone(&r, "slider"), 0, 3, 4, 0, 3, 4);
  }
  /* t = 0.5 s (frame 10): slider at +2 along raw x, pulse scaled 1.5× about (0,15,0) */
  if (run_frame(&r, 10)) {
    CHECK_POINT(bone(&r, "slider"), 0, 3, 4, 2, 3, 4);
    CHECK_NEAR(bone(&r, "pulse")->local_scale[1], 1.5, 1e-4);
    CHECK_POINT(bone(&r, "pulse"), 0, 16, 0, 0, 16.5f, 0);
  }
  /* Placement (§3.5): yaw 0 maps raw (x, y, z) to world (x, y, −z)/16. */
  const float *w = r.fr.entity_to_world; /* column-major, takes B points */
  CHECK_NEAR(w[0], -1.0 / 16, 1e-6);      /* x_B = −x_raw, so world x = x_raw/16 = −x_B/16 */
  CHECK_NEAR(w[5], 1.0 / 16, 1e-6);
  CHECK_NEAR(w[10], -1.0 / 16, 1e-6);
  run_end(&r);
}

/* metronome.animation.json: the expected z angle of each arm (its header table). */
static void test_metronome(void) {
  run r;
  if (!run_begin(&r, "mobrender:metronome", NULL, 0)) return;
  struct { int frame; const char *bone; float z; } cases[] = {
      {10, "linear", 0},     {20, "linear", 30},     {5, "linear", -15},
      {10, "step", -30},     {30, "step", 30},
      {10, "prepost", 0},    {30, "prepost", 0},     {38, "prepost", 24},
      {10, "hold", 20},      {30, "hold", 40},       {45, "hold", 40},
      {10, "once", 20},      {30, "once", 0},
      {5, "fast", 0},        {10, "fast", 30},
      {10, "half", 30},      {10, "override", 10},   {10, "absolute", 45},
      {20, "catmullrom", 30}, {0, "catmullrom", -30},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    if (!run_frame(&r, cases[i].frame)) continue;
    float z = bone(&r, cases[i].bone)->local_rotation[2];
    CHECK_MSG(fabsf(z - cases[i].z) < 1e-3f, "metronome %s at frame %d: z = %g, expected %g", cases[i].bone,
              cases[i].frame, z, cases[i].z);
  }
  /* the timeline sets variable.side = 1 at 0.0 and −1 at 1.0 of the 2 s loop: beat x = 2·side */
  if (run_frame(&r, 10)) CHECK_NEAR(bone(&r, "beat")->local_position[0], 2, 1e-4);
  if (run_frame(&r, 30)) CHECK_NEAR(bone(&r, "beat")->local_position[0], -2, 1e-4);
  if (run_frame(&r, 50)) CHECK_NEAR(bone(&r, "beat")->local_position[0], 2, 1e-4);
  run_end(&r);
}

/* signal.animation_controllers.json: states and the cross-fade over time at 20 fps. */
static void test_signal(void) {
  run r;
  if (!run_begin(&r, "mobrender:signal", NULL, 0)) return;
  if (run_frame(&r, 10)) {
    CHECK_INT(r.fr.n_controllers, 1);
    CHECK_STR(r.fr.controllers[0].state, "down");
    CHECK_NEAR(bone(&r, "flag")->local_rotation[2], -75, 1e-3);
  }
  /* t = 1.0: life_time >= 1 fires down → up; down's blend_transition 0.5 fades the flag up */
  if (run_frame(&r, 20)) CHECK_STR(r.fr.controllers[0].state, "up");
  if (run_frame(&r, 25)) { /* 0.25 s into the 0.5 s fade: 0.5·(−75) + 0.5·0 */
    CHECK_NEAR(bone(&r, "flag")->local_rotation[2], -37.5, 1e-3);
    CHECK_NEAR(r.fr.controllers[0].blend, 0.5, 1e-4);
  }
  if (run_frame(&r, 30)) { /* fade over; lamp_glow = remap(state_time 0.5) = 1 → scale 2 */
    CHECK_NEAR(bone(&r, "flag")->local_rotation[2], 0, 1e-3);
    CHECK_NEAR(bone(&r, "lamp")->local_scale[0], 2, 1e-3);
  }
  /* t = 2.0: variable.cycles = floor(2/2) = 1 → wave; the wave peaks at 25° after 0.5 s */
  if (run_frame(&r, 40)) CHECK_STR(r.fr.controllers[0].state, "wave");
  if (run_frame(&r, 50)) CHECK_NEAR(bone(&r, "flag")->local_rotation[2], 25, 1e-3);
  /* the one-shot wave ends at t = 3.0; all_animations_finished → down at the next evaluation */
  if (run_frame(&r, 62)) CHECK_STR(r.fr.controllers[0].state, "down");
  run_end(&r);
}

static int material_kind(run *r, const char *bone_name) {
  const anim_bone *b = bone(r, bone_name);
  const anim_layer *l = layer0(r);
  CHECK(b->material >= 0 && b->material < l->n_materials);
  return b->material >= 0 && b->material < l->n_materials ? (int)l->materials[b->material].kind : -1;
}

/* crate: the render controller's geometry array by query.variant, with inheritance (§3.2). */
static void test_crate(void) {
  const char *want[] = {"geometry.mobrender.crate", "geometry.mobrender.crate.open", "geometry.mobrender.crate.empty",
                        "geometry.mobrender.crate"};
  for (int v = 0; v < 4; v++) {
    scn_override q = {"query.variant", (float)v, NULL};
    run r;
    if (!run_begin(&r, "mobrender:crate", &q, 1)) continue;
    if (run_frame(&r, 0)) {
      const geo_model *g = layer0(&r)->geometry;
      CHECK_MSG(g && strcmp(g->identifier, want[v]) == 0, "variant %d picks %s (got %s)", v, want[v],
                g ? g->identifier : "none");
      if (g) {
        int base = geo_model_find_bone(g, "base"), lid = geo_model_find_bone(g, "lid");
        CHECK(base >= 0 && lid >= 0);
        if (base >= 0 && lid >= 0) {
          CHECK_INT(g->bones[base].n_cubes, v == 1 ? 2 : 1);  /* open: the coin is appended */
          const geo_cube *c = &g->cubes[g->bones[base].first_cube];
          CHECK_NEAR(c->size[1], v == 2 ? 2 : 6, 1e-6);        /* empty: reset replaced the base */
          CHECK_NEAR(g->bones[lid].rotation[0], v == 1 ? -60 : 0, 1e-6);
          CHECK_NEAR(bone(&r, "lid")->local_rotation[0], v == 1 ? -60 : 0, 1e-4);
          CHECK(!bone(&r, "hinge")->visible);                  /* neverRender */
          CHECK(bone(&r, "lid")->visible);
        }
      }
      /* material array by variant, the latch always default (the later rule wins) */
      CHECK_INT(material_kind(&r, "base"), v == 1 ? ANIM_MAT_ALPHATEST : ANIM_MAT_OPAQUE);
      CHECK_INT(material_kind(&r, "latch"), ANIM_MAT_OPAQUE);
      /* the bob (legacy animation_controllers root list) moves the base: at t=0 sin(0) = 0 */
      CHECK_NEAR(bone(&r, "base")->local_position[1], 0, 1e-4);
    }
    if (run_frame(&r, 20)) CHECK_NEAR(bone(&r, "base")->local_position[1], 1.5, 1e-3); /* |sin 90°|·1.5 */
    run_end(&r);
  }
}

/* lantern: materials by wildcard (last match wins, case-insensitive), visibility, colours. */
static void test_lantern(void) {
  run r;
  if (run_begin(&r, "mobrender:lantern", NULL, 0) && run_frame(&r, 0)) {
    CHECK_INT(material_kind(&r, "top"), ANIM_MAT_ALPHATEST);
    CHECK_INT(material_kind(&r, "cage"), ANIM_MAT_ALPHATEST);
    CHECK_INT(material_kind(&r, "glass_pane"), ANIM_MAT_ALPHABLEND);
    CHECK_INT(material_kind(&r, "flame"), ANIM_MAT_EMISSIVE);
    CHECK_INT(material_kind(&r, "band"), ANIM_MAT_CHANGE_COLOR);
    CHECK(bone(&r, "handle")->visible);
    const anim_layer *l = layer0(&r);
    CHECK(l->n_textures == 1 && l->textures[0] && strcmp(l->textures[0]->ref, "textures/entity/lantern_iron") == 0);
    CHECK_NEAR(l->color[0], 0.25, 1e-6);
    CHECK_NEAR(l->color[1], 0.6, 1e-6);
    CHECK_NEAR(l->color[2], 1.0, 1e-6);
    CHECK_NEAR(l->overlay[3], 0.0, 1e-6);
  }
  if (r.inst) run_end(&r);
  scn_override q[3] = {{"query.variant", 1, NULL}, {"query.is_sheared", 1, NULL}, {"query.hurt_time", 5, NULL}};
  if (run_begin(&r, "mobrender:lantern", q, 3) && run_frame(&r, 0)) {
    CHECK(!bone(&r, "handle")->visible);
    CHECK(bone(&r, "top")->visible);
    const anim_layer *l = layer0(&r);
    CHECK(l->n_textures == 1 && l->textures[0] && strcmp(l->textures[0]->ref, "textures/entity/lantern_copper") == 0);
    CHECK_NEAR(l->overlay[0], 1.0, 1e-6);
    CHECK_NEAR(l->overlay[3], 0.5, 1e-6);
  }
  if (r.inst) run_end(&r);
}

/* uv_probe: neverRender hides the bone's own cubes, its child stays visible. */
static void test_uv_probe(void) {
  run r;
  if (run_begin(&r, "mobrender:uv_probe", NULL, 0) && run_frame(&r, 0)) {
    CHECK(!bone(&r, "hidden")->visible);
    CHECK(bone(&r, "shown")->visible);
    CHECK_NEAR(bone(&r, "rest")->local_rotation[1], 30, 1e-6);
  }
  if (r.inst) run_end(&r);
}

int main(void) {
  mr_diags_init(&D);
  const char *dirs[1] = {MR_SOURCE_DIR "/scenes/packs/zoo"};
  P = scn_pack_open(dirs, 1, &D);
  CHECK(P != NULL);
  if (!P) return check_summary("anim.zoo");
  for (int i = 0; i < D.count; i++)
    if (D.items[i].level >= MR_WARNING) fprintf(stderr, "load: %s: %s\n", D.items[i].file, D.items[i].message);
  CHECK_INT(D.n_errors, 0);
  CHECK_INT(D.n_warnings, 0);
  test_axis_rig();
  test_metronome();
  test_signal();
  test_crate();
  test_lantern();
  test_uv_probe();
  for (int i = 0; i < D.count; i++)
    if (D.items[i].level >= MR_WARNING) fprintf(stderr, "run: %s\n", D.items[i].message);
  scn_pack_close(P);
  mr_diags_fini(&D);
  return check_summary("anim.zoo");
}
