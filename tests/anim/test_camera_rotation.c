/* test_camera_rotation — query.camera_rotation(0 / 1) comes from anim_options.camera_rotation
 * for the frame being evaluated, and in the game's convention: vanilla's camera-facing sprites
 * (animation.actor.billboard: body rotation [camera_rotation(0), camera_rotation(1), 0]) then
 * turn their one face toward the camera for any pitch and yaw. A per-argument input still wins.
 * Skips (77) when the vanilla pack is absent. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "anim.h"
#include "check.h"

#define DEG (3.14159265358979f / 180.0f)

typedef struct cam {
  float pitch0, yaw0, yaw_step; /* rotation of frame f: pitch0, yaw0 + f·yaw_step */
  int calls, last_frame;
} cam;

static void cam_rot(void *user, int frame, float rot[2]) {
  cam *c = user;
  c->calls++;
  c->last_frame = frame;
  rot[0] = c->pitch0;
  rot[1] = c->yaw0 + (float)frame * c->yaw_step;
}

/* The outward world normal of the fireball's one face (south: raw +Z, B-space +Z) and the
 * direction the game's camera looks for (pitch, yaw): (−sin y cos p, −sin p, cos y cos p). */
static float facing(const anim_frame *f, float pitch, float yaw) {
  const anim_layer *L = &f->layers[0];
  int b = geo_model_find_bone(L->geometry, "body");
  CHECK(b >= 0);
  if (b < 0) return 0;
  const float *w = L->bones[b].world, *e = f->entity_to_world;
  float nb[3] = {w[8], w[9], w[10]}; /* world[] · (0, 0, 1, 0) */
  float n[3];
  for (int i = 0; i < 3; i++) n[i] = e[i] * nb[0] + e[4 + i] * nb[1] + e[8 + i] * nb[2];
  float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  float d[3] = {-sinf(yaw * DEG) * cosf(pitch * DEG), -sinf(pitch * DEG), cosf(yaw * DEG) * cosf(pitch * DEG)};
  return -(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / l; /* 1 = the face looks straight at the camera */
}

int main(void) {
  const char *dir = MR_SHARED_DIR "/vanilla/resource_pack";
  struct stat st;
  if (stat(dir, &st) != 0) CHECK_SKIP("no vanilla pack at %s", dir);
  mr_diags d;
  mr_diags_init(&d);
  scn_pack *P = scn_pack_open(&dir, 1, &d);
  CHECK(P != NULL);
  const scn_entity *E = P ? scn_pack_entity(P, "minecraft:fireball") : NULL;
  CHECK(E != NULL);
  if (!E) goto end;

  /* 1. for several camera rotations, the sprite faces the camera, frame by frame */
  {
    const float pitches[] = {0, 20, -35, 60}, yaws[] = {0, 90, -120, 200};
    for (int i = 0; i < 4; i++) {
      cam c = {pitches[i], yaws[i], 15.0f, 0, -1};
      scn_scene_entity pl;
      memset(&pl, 0, sizeof pl);
      pl.identifier = pl.name = "minecraft:fireball";
      anim_options o = {.placement = &pl, .fps = 20.0f, .camera_rotation = cam_rot, .camera_user = &c};
      anim_instance *I = anim_instance_create(P, E, &o, &d);
      CHECK(I != NULL);
      if (!I) continue;
      mr_arena a;
      mr_arena_init(&a, 0);
      for (int f = 0; f <= 6; f += 3) {
        anim_frame fr;
        mr_arena_reset(&a);
        CHECK(anim_instance_frame(I, f, &a, &fr, &d) && fr.n_layers >= 1);
        if (fr.n_layers < 1) continue;
        float yaw = c.yaw0 + (float)f * c.yaw_step, dot = facing(&fr, c.pitch0, yaw);
        CHECK_MSG(dot > 0.9999f, "pitch %g yaw %g frame %d: face · toward-camera = %g", c.pitch0, yaw, f, dot);
        CHECK_MSG(c.last_frame == f, "camera asked for frame %d while evaluating %d", c.last_frame, f);
      }
      CHECK(c.calls > 0);
      mr_arena_fini(&a);
      anim_instance_destroy(I);
    }
  }

  /* 2. no callback: rotation 0, the face looks toward −Z (a camera at yaw 0 sees it) */
  {
    scn_scene_entity pl;
    memset(&pl, 0, sizeof pl);
    pl.identifier = pl.name = "minecraft:fireball";
    anim_options o = {.placement = &pl, .fps = 20.0f};
    anim_instance *I = anim_instance_create(P, E, &o, &d);
    mr_arena a;
    mr_arena_init(&a, 0);
    anim_frame fr;
    CHECK(I && anim_instance_frame(I, 0, &a, &fr, &d) && fr.n_layers >= 1);
    if (I && fr.n_layers >= 1) CHECK_NEAR(facing(&fr, 0, 0), 1.0, 1e-5);
    mr_arena_fini(&a);
    anim_instance_destroy(I);
  }

  /* 3. a per-argument input wins over the camera: query.camera_rotation(1) = 90 */
  {
    cam c = {0, 30, 0, 0, -1};
    scn_override q = {.name = "query.camera_rotation(1)", .value = 90};
    scn_scene_entity pl;
    memset(&pl, 0, sizeof pl);
    pl.identifier = pl.name = "minecraft:fireball";
    pl.queries = &q;
    pl.n_queries = 1;
    anim_options o = {.placement = &pl, .fps = 20.0f, .camera_rotation = cam_rot, .camera_user = &c};
    anim_instance *I = anim_instance_create(P, E, &o, &d);
    mr_arena a;
    mr_arena_init(&a, 0);
    anim_frame fr;
    CHECK(I && anim_instance_frame(I, 0, &a, &fr, &d) && fr.n_layers >= 1);
    if (I && fr.n_layers >= 1) {
      float dot = facing(&fr, 0, 90);
      CHECK_MSG(dot > 0.9999f, "set yaw 90: face · toward-camera = %g", dot);
    }
    mr_arena_fini(&a);
    anim_instance_destroy(I);
  }
end:
  if (P) scn_pack_close(P);
  mr_diags_fini(&d);
  return check_summary("anim.camera_rotation");
}
