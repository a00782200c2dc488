/* Zero-thickness cubes (planes) in the game look, seen from both sides: the two coincident
 * faces of a box-UV plane are one-sided, so each side shows its own texels; a plane with one
 * face (per-face UV, as vanilla's arrow, fireball and experience orb) shows it from both
 * sides unless its material culls back faces (§9), in which case it vanishes from behind. */
#include <stdio.h>

#include "check.h"
#include "rt_fixture.h"

#define W 32
static rt_film film;

static bool render(fx_mob *m, const rt_camera *cam, mr_diags *d) {
  rt_options o;
  rt_options_defaults(&o);
  o.width = o.height = W;
  o.look = RT_LOOK_GAME;
  o.threads = 2;
  o.aovs = RT_AOV_ALBEDO;
  return fx_render(m, &o, cam, &film, d);
}

/* Alpha and texel column (of the 64-wide coordinate texture) at the image centre. */
static void centre(float *alpha, int *tx) {
  size_t i = (size_t)(W / 2) * W + W / 2;
  *alpha = film.rgba[i * 4 + 3];
  *tx = (int)floorf(film.albedo[i * 3] * 64.0f);
}

/* A plane 8×8 pixels in the raw XY plane (size z = 0): raw x −4..4, y 0..8, z = 0. Box UV at
 * (0, 0) with d = 0 puts north on texels x 0..7 and south on x 8..15 (§3.7). North faces raw
 * −Z = world +Z (§3.5: world z = −raw z / 16). */
static void plane(fx_mob *m, bool south, anim_material_kind kind, bool cull) {
  fx_free(m); /* the previous case's texture (m starts zeroed) */
  fx_init(m, 64, 64);
  fx_coord_texture(&m->tex[0], 64, 64, 0.25f);
  fx_bone(m, "plane", 0, 0, 0);
  geo_cube *c = fx_box(m, -4, 0, 0, 8, 8, 0, 0, 0, false);
  c->faces[GEO_SOUTH].present = south;
  fx_frame(m, 1);
  m->mats[0].kind = kind;
  m->mats[0].cull_back = cull;
}

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  fx_mob *m = calloc(1, sizeof *m);
  rt_camera front, back;
  fx_camera(&front, 0, 0.25f, 0, 0, 0, -1, 5, 1.0f); /* from world +Z: sees the north face */
  fx_camera(&back, 0, 0.25f, 0, 0, 0, 1, 5, 1.0f);   /* from world −Z: sees the south side */
  float a;
  int tx;

  /* 1. both coincident faces: each side shows its own face */
  plane(m, true, ANIM_MAT_ALPHATEST, false);
  CHECK(render(m, &front, &d));
  centre(&a, &tx);
  CHECK_MSG(a == 1.0f && tx >= 0 && tx < 8, "two faces, front: alpha %g texel x %d (north: 0..7)", a, tx);
  CHECK(render(m, &back, &d));
  centre(&a, &tx);
  CHECK_MSG(a == 1.0f && tx >= 8 && tx < 16, "two faces, back: alpha %g texel x %d (south: 8..15)", a, tx);

  /* 2. one face, a material that does not cull (entity_alphatest): seen from both sides */
  plane(m, false, ANIM_MAT_ALPHATEST, false);
  CHECK(render(m, &front, &d));
  centre(&a, &tx);
  CHECK_MSG(a == 1.0f && tx >= 0 && tx < 8, "one face, front: alpha %g texel x %d", a, tx);
  CHECK(render(m, &back, &d));
  centre(&a, &tx);
  CHECK_MSG(a == 1.0f && tx >= 0 && tx < 8, "one face, back (no culling): alpha %g texel x %d (north: 0..7)", a, tx);

  /* 3. one face, a culling material (entity): visible from the front only */
  plane(m, false, ANIM_MAT_OPAQUE, true);
  CHECK(render(m, &front, &d));
  centre(&a, &tx);
  CHECK_MSG(a == 1.0f && tx >= 0 && tx < 8, "one culled face, front: alpha %g texel x %d", a, tx);
  CHECK(render(m, &back, &d));
  centre(&a, &tx);
  CHECK_MSG(a == 0.0f, "one culled face, back: alpha %g (expected 0: culled)", a);

  CHECK(d.n_errors == 0);
  rt_film_fini(&film);
  fx_free(m);
  free(m);
  mr_diags_fini(&d);
  return check_summary("raytrace.planes");
}
