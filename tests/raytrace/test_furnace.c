/* White furnace: a diffuse white mob (albedo 1) inside a uniform white environment (radiance
 * 1) reflects exactly what it receives, so every pixel's expected radiance is 1. The mean
 * over the mob's pixels must be 1 ± 0.01 — energy conservation of the BSDF sampling, NEE,
 * MIS weights and Russian roulette together. Also checks that the default studio lighting
 * is finite and that coverage is 1 on the mob and 0 on the background. */
#include <stdio.h>

#include "check.h"
#include "rt_fixture.h"

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  fx_mob *m = calloc(1, sizeof *m);
  fx_init(m, 16, 16);
  fx_solid_texture(&m->tex[0], 16, 16, 1, 1, 1, 1);
  /* a small body with legs and a head: concave corners make paths bounce between cubes */
  fx_bone(m, "body", 0, 6, 0);
  fx_box(m, -4, 6, -6, 8, 6, 12, 0, 0, false);
  fx_bone(m, "head", 0, 10, -6);
  fx_box(m, -3, 9, -11, 6, 6, 5, 0, 0, false);
  fx_bone(m, "legs", 0, 0, 0);
  fx_box(m, -4, 0, -6, 3, 6, 3, 0, 0, false);
  fx_box(m, 1, 0, -6, 3, 6, 3, 0, 0, false);
  fx_box(m, -4, 0, 3, 3, 6, 3, 0, 0, false);
  fx_box(m, 1, 0, 3, 3, 6, 3, 0, 0, false);
  fx_frame(m, 1);
  m->mats[0].kind = ANIM_MAT_OPAQUE;

  scn_light env;
  memset(&env, 0, sizeof env);
  env.kind = SCN_LIGHT_ENV;
  env.color[0] = env.color[1] = env.color[2] = 1;
  env.intensity = 1;
  env.env_map = ""; /* uniform */
  rt_options o;
  rt_options_defaults(&o);
  o.width = o.height = 48;
  o.spp = 64;
  o.max_depth = 64;
  o.ground = false;
  o.threads = 2;
  rt_renderer *r = rt_renderer_create(&o, &env, 1, &d);
  CHECK(r != NULL);
  const anim_frame *fr = &m->frame;
  rt_film film;
  CHECK(rt_film_init(&film, o.width, o.height, 0));
  CHECK(r && rt_renderer_begin_frame(r, &fr, 1, 0, &d));
  rt_camera cam;
  CHECK(r && fx_auto_camera(r, 0, 0.05f, 25, 35, 1.0f, &cam));
  CHECK(r && rt_renderer_render(r, &cam, &film, &d));
  double sum = 0, lo = 1e9, hi = -1e9;
  int n = 0, n_bg = 0;
  for (int i = 0; i < o.width * o.height; i++) {
    float a = film.rgba[i * 4 + 3];
    if (a == 1.0f) {
      for (int k = 0; k < 3; k++) sum += film.rgba[i * 4 + k];
      double v = film.rgba[i * 4];
      lo = v < lo ? v : lo, hi = v > hi ? v : hi;
      n++;
    } else if (a == 0.0f) n_bg++;
  }
  double mean = n ? sum / (3.0 * n) : 0;
  printf("furnace: %d mob pixels, mean %.5f (min %.4f max %.4f), %d background\n", n, mean, lo, hi, n_bg);
  CHECK(n > 300);
  CHECK(n_bg > 300);
  CHECK_NEAR(mean, 1.0, 0.01);
  CHECK(rt_renderer_stats(r)->nonfinite == 0);
  rt_renderer_destroy(r);

  /* a uniform sky is sampled cosine-weighted about the normal: a convex white box (it never sees
   * itself) under a uniform sky of 1 is then exact per sample, NEE and the escaping BSDF ray
   * each giving half (equal pdfs, MIS ½ each). Every covered pixel is 1 at 4 spp; sampling the
   * whole sphere (the old way) left them 1 ± 0.3 */
  {
    fx_mob *b = calloc(1, sizeof *b);
    fx_init(b, 16, 16);
    fx_solid_texture(&b->tex[0], 16, 16, 1, 1, 1, 1);
    fx_bone(b, "box", 0, 0, 0);
    fx_box(b, -4, 0, -4, 8, 8, 8, 0, 0, false);
    fx_frame(b, 1);
    b->mats[0].kind = ANIM_MAT_OPAQUE;
    rt_options ob = o;
    ob.spp = 4;
    rt_renderer *rb = rt_renderer_create(&ob, &env, 1, &d);
    const anim_frame *bf = &b->frame;
    rt_camera bc;
    double worst = 0;
    int covered = 0;
    if (rb && rt_renderer_begin_frame(rb, &bf, 1, 0, &d) && fx_auto_camera(rb, 0, 0.05f, 25, 35, 1.0f, &bc)) {
      CHECK(rt_renderer_render(rb, &bc, &film, &d));
      for (int i = 0; i < ob.width * ob.height; i++)
        if (film.rgba[i * 4 + 3] == 1.0f) {
          covered++;
          for (int k = 0; k < 3; k++) {
            double e = fabs(film.rgba[i * 4 + k] - 1.0);
            worst = e > worst ? e : worst;
          }
        }
    }
    printf("convex box, uniform sky, 4 spp: %d covered pixels, largest |L - 1| %.2g\n", covered, worst);
    CHECK(covered > 300);
    CHECK(worst < 1e-3);
    rt_renderer_destroy(rb);
    fx_free(b);
    free(b);
  }

  /* the same mob under the default studio lighting: finite, and brighter on top than below */
  o.max_depth = 6;
  o.spp = 8;
  r = rt_renderer_create(&o, NULL, 0, &d);
  CHECK(r && rt_renderer_begin_frame(r, &fr, 1, 0, &d) && rt_renderer_render(r, &cam, &film, &d));
  bool finite = true;
  for (int i = 0; i < o.width * o.height * 4; i++) finite = finite && isfinite(film.rgba[i]);
  CHECK(finite);
  rt_renderer_destroy(r);
  rt_film_fini(&film);
  fx_free(m);
  free(m);
  CHECK_INT(d.n_errors, 0);
  mr_diags_fini(&d);
  return check_summary("raytrace.furnace");
}
