/* The shadow catcher's alpha against closed forms: a 2×2-block opaque plate whose underside is
 * 1 block above the ground, lit by a uniform sky, darkens the ground point below its centre by
 * the fraction of cosine-weighted sky it hides — the view factor of a parallel square,
 * 4 · (1/2π)·2·(1/√2)·atan(1/√2) = 0.5541 — and a point 2 blocks outside it by the view factor
 * of an offset rectangle; under a sun straight above, the ground below the plate is fully
 * shadowed and the point outside not at all. Cameras look from under the plate at those
 * points (orthographic, a few millimetres across), so every sample is a ground sample. */
#include <stdio.h>

#include "check.h"
#include "rt_fixture.h"

/* View factor from a ground point to a parallel a × b rectangle, height c, one corner above it. */
static double vf_corner(double a, double b, double c) {
  double A = a / c, B = b / c;
  return (A / sqrt(1 + A * A) * atan(B / sqrt(1 + A * A)) + B / sqrt(1 + B * B) * atan(A / sqrt(1 + B * B))) /
         (2 * M_PI);
}

static uint64_t last_shadow_rays, last_samples; /* of the last catcher_alpha render */

static uint64_t last_camera_rays; /* of the last catcher_alpha render: rays Embree traced */
static float cam_dir[3] = {-0.6f, -0.3f, -0.2f}, cam_dist = 0.7f, cam_h = 0.004f; /* catcher_alpha's view */

/* Mean alpha of a 4×4 film looking at ground point (gx, 0, 0) from under the plate. */
static double catcher_alpha(const scn_light *lights, int n, float gx, mr_diags *d) {
  fx_mob *m = calloc(1, sizeof *m);
  fx_init(m, 16, 16);
  fx_solid_texture(&m->tex[0], 16, 16, 0.5f, 0.5f, 0.5f, 1.0f);
  fx_bone(m, "plate", 0, 16, 0);
  fx_box(m, -16, 16, -16, 32, 0.5f, 32, 0, 0, false); /* x, z in [−1, 1] blocks, underside at y = 1 */
  fx_frame(m, 1);
  m->mats[0].kind = ANIM_MAT_OPAQUE;
  rt_options o;
  rt_options_defaults(&o);
  o.width = o.height = 4;
  o.spp = 1024;
  o.threads = 2;
  o.seed = 11;
  rt_renderer *r = rt_renderer_create(&o, lights, n, d);
  double a = -1;
  if (r) {
    const anim_frame *fr = &m->frame;
    CHECK(rt_renderer_begin_frame(r, &fr, 1, 0, d));
    rt_camera cam;
    /* from (gx + 0.6, 0.3, 0.2) down to the point: the view ray stays under the plate */
    fx_camera(&cam, gx, 0, 0, cam_dir[0], cam_dir[1], cam_dir[2], cam_dist, cam_h);
    rt_film f;
    rt_film_init(&f, 4, 4, 0);
    CHECK(rt_renderer_render(r, &cam, &f, d));
    last_shadow_rays = rt_renderer_stats(r)->shadow_rays, last_samples = rt_renderer_stats(r)->samples;
    last_camera_rays = rt_renderer_stats(r)->camera_rays;
    a = 0;
    for (int i = 0; i < 16; i++) a += f.rgba[i * 4 + 3];
    a /= 16;
    rt_film_fini(&f);
    rt_renderer_destroy(r);
  }
  fx_free(m);
  free(m);
  return a;
}

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  scn_light sky;
  memset(&sky, 0, sizeof sky);
  sky.kind = SCN_LIGHT_ENV;
  sky.color[0] = sky.color[1] = sky.color[2] = 1;
  sky.intensity = 1;
  sky.env_map = ""; /* uniform */
  scn_light sun;
  memset(&sun, 0, sizeof sun);
  sun.kind = SCN_LIGHT_SUN;
  sun.color[0] = sun.color[1] = sun.color[2] = 1;
  sun.intensity = 3;
  sun.direction[1] = 1;
  sun.angle_deg = 2;

  double centre = 4 * vf_corner(1, 1, 1);
  /* a point 2 blocks out along +x: the plate spans x ∈ [−3, −1] relative to it, z ∈ [−1, 1] */
  double outside = 2 * (vf_corner(3, 1, 1) - vf_corner(1, 1, 1));
  double a = catcher_alpha(&sky, 1, 0, &d);
  printf("uniform sky, below the centre: alpha %.4f, view factor %.4f\n", a, centre);
  CHECK_NEAR(a, centre, 0.02);
  a = catcher_alpha(&sky, 1, 2, &d);
  printf("uniform sky, 2 blocks outside: alpha %.4f, view factor %.4f\n", a, outside);
  CHECK_NEAR(a, outside, 0.015);
  a = catcher_alpha(&sun, 1, 0, &d);
  printf("sun overhead, below the plate: alpha %.4f (expected 1)\n", a);
  CHECK_NEAR(a, 1.0, 1e-3);
  a = catcher_alpha(&sun, 1, 2, &d);
  printf("sun overhead, 2 blocks outside: alpha %.4f (expected 0)\n", a);
  CHECK_NEAR(a, 0.0, 1e-6);
  /* both lights: the blocked share of the total irradiance (sky π·1, sun 3 at normal incidence) */
  scn_light both[2] = {sky, sun};
  a = catcher_alpha(both, 2, 0, &d);
  double mix = (M_PI * centre + 3.0) / (M_PI + 3.0);
  printf("sky + sun, below the centre: alpha %.4f, expected %.4f\n", a, mix);
  CHECK_NEAR(a, mix, 0.02);
  /* a low sun from +x: the plate (1 block up, 1/32 thick) casts its shadow on x ∈ [−2.43, −0.43]
   * (−1 − 1/tan 35° … 1 − 1/tan 35°). Ground point x = −2.2 lies outside the casters' bounding
   * sphere (centre (0, 1.02, 0), radius 1.41, distance 2.42), so the test that skips sun shadow
   * rays which cannot come near the casters must keep these: alpha 1 */
  scn_light low = sun;
  low.direction[0] = cosf(35.0f * (float)(M_PI / 180)), low.direction[1] = sinf(35.0f * (float)(M_PI / 180));
  a = catcher_alpha(&low, 1, -2.2f, &d);
  printf("sun 35 degrees up from +x, on the shadow outside the bounding sphere: alpha %.4f (expected 1), %llu shadow rays for %llu samples\n",
         a, (unsigned long long)last_shadow_rays, (unsigned long long)last_samples);
  CHECK_NEAR(a, 1.0, 1e-3);
  CHECK(last_shadow_rays == last_samples); /* one sun ray per ground sample */
  /* ... and on the lit side, 3 blocks out along +x: nothing in the sun's direction can block, alpha
   * exactly 0 without a single shadow ray */
  a = catcher_alpha(&low, 1, 3.0f, &d);
  printf("the same sun, 3 blocks out on the lit side: alpha %.4f (expected 0), %llu shadow rays\n", a,
         (unsigned long long)last_shadow_rays);
  CHECK_NEAR(a, 0.0, 1e-9);
  CHECK(last_samples > 0);
  CHECK(last_shadow_rays == 0);
  /* seen from straight above, 2 blocks up, 0.5 blocks across: ground x ∈ [−1.95, −1.45] is outside
   * the plate's projection, so every camera ray of the frame meets the ground plane without Embree
   * (none traced); the shadow there is whole (alpha 1), as the traced rays gave it */
  cam_dir[0] = 0, cam_dir[1] = -1, cam_dir[2] = 0, cam_dist = 2, cam_h = 0.5f;
  a = catcher_alpha(&low, 1, -1.7f, &d);
  printf("the same sun, the shadow seen from above beside the plate: alpha %.4f (expected 1), %llu camera rays traced\n", a,
         (unsigned long long)last_camera_rays);
  CHECK_NEAR(a, 1.0, 1e-3);
  CHECK(last_camera_rays == 0);
  /* ... and a wider view, ground x ∈ [−3.2, −1.2] in four columns: the three that may see the plate
   * (its projection plus the filter's margin) trace their rays, the first meets the ground directly;
   * the shadow edge at x = −2.43 crosses the second, so about (0 + 0.46 + 1 + 1) / 4 of it is dark */
  cam_h = 2;
  a = catcher_alpha(&low, 1, -2.2f, &d);
  printf("a wider view: alpha %.4f (expected about 0.6), %llu of %llu camera rays traced\n", a,
         (unsigned long long)last_camera_rays, (unsigned long long)last_samples);
  CHECK_NEAR(a, 0.6, 0.1);
  CHECK(last_camera_rays > 0 && last_camera_rays < last_samples);
  CHECK(d.n_errors == 0);
  mr_diags_fini(&d);
  return check_summary("raytrace.catcher");
}
