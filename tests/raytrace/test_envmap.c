/* Environment maps through img_read, importance-sampled: a white diffuse floor seen from
 * above under a non-uniform lat-long map (a bright patch, a gradient, a dark floor) must have
 * radiance E/π, with E = Σ L·cosθ·dω over the map's upper hemisphere computed here by direct
 * quadrature of the same pixels — checks the CDF, the pdf and the MIS weights together.
 * Also: the map's rotation turns it, and a single-channel map is read as grey. */
#include <stdio.h>

#include "check.h"
#include "img.h"
#include "rt_fixture.h"

#define EW 64
#define EH 32

static float map[EW * EH * 3];

static double expected_irradiance(void) {
  double e = 0;
  for (int y = 0; y < EH; y++) {
    double t0 = M_PI * y / EH, t1 = M_PI * (y + 1) / EH;
    /* ∫ cosθ sinθ dθ over the row = (sin²t1 − sin²t0)/2, zero weight below the horizon */
    if (t0 >= M_PI / 2) break;
    double w = (sin(t1) * sin(t1) - sin(t0) * sin(t0)) / 2 * (2 * M_PI / EW);
    for (int x = 0; x < EW; x++) e += w * (0.2126 * map[(y * EW + x) * 3] + 0.7152 * map[(y * EW + x) * 3 + 1] +
                                           0.0722 * map[(y * EW + x) * 3 + 2]);
  }
  return e;
}

static double render_floor(const char *path, float rot, mr_diags *d) {
  scn_light env;
  memset(&env, 0, sizeof env);
  env.kind = SCN_LIGHT_ENV;
  env.color[0] = env.color[1] = env.color[2] = 1;
  env.intensity = 1;
  env.env_map = path;
  env.env_rotation_deg = rot;
  rt_options o;
  rt_options_defaults(&o);
  o.width = o.height = 16;
  o.spp = 256;
  o.max_depth = 1;
  o.threads = 2;
  o.shadow_catcher = false;
  o.ground_albedo[0] = o.ground_albedo[1] = o.ground_albedo[2] = 1;
  rt_renderer *r = rt_renderer_create(&o, &env, 1, d);
  if (!r) return -1;
  CHECK(rt_renderer_begin_frame(r, NULL, 0, 0, d));
  rt_camera cam;
  fx_camera(&cam, 0, 0, 0, 0, -1, 0, 5, 1.0f);
  rt_film f;
  rt_film_init(&f, 16, 16, 0);
  CHECK(rt_renderer_render(r, &cam, &f, d));
  double s = 0;
  for (int i = 0; i < 256; i++) s += 0.2126 * f.rgba[i * 4] + 0.7152 * f.rgba[i * 4 + 1] + 0.0722 * f.rgba[i * 4 + 2];
  rt_film_fini(&f);
  rt_renderer_destroy(r);
  return s / 256;
}

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  for (int y = 0; y < EH; y++)
    for (int x = 0; x < EW; x++) {
      float *p = &map[(y * EW + x) * 3];
      float v = (y + 0.5f) / EH;
      float sky = v < 0.5f ? 0.3f + 0.7f * (0.5f - v) * 2 : 0.05f; /* bright zenith, dark floor */
      p[0] = sky * 0.8f, p[1] = sky, p[2] = sky * 1.2f;
      if (x >= 10 && x < 14 && y >= 6 && y < 9) p[0] = 40, p[1] = 36, p[2] = 30; /* a small hot patch */
    }
  static const char *const ch[] = {"R", "G", "B"};
  img_layer L = {.name = "", .nchannels = 3, .channel_names = ch, .data = map, .full_float = true};
  img_meta meta = {.software = "test"};
  char err[256];
  CHECK(img_write("env_test.exr", EW, EH, &L, 1, &meta, "zip", err, sizeof err));
  double E = expected_irradiance(), want = E / M_PI;
  double got = render_floor("env_test.exr", 0, &d);
  printf("floor radiance %.5f, expected %.5f (E = %.4f)\n", got, want, E);
  CHECK_NEAR(got, want, 0.01 * want);
  /* turning the map about the vertical axis leaves the floor's irradiance unchanged */
  double got_rot = render_floor("env_test.exr", 90, &d);
  CHECK_NEAR(got_rot, want, 0.01 * want);
  /* a grey single-channel map: E of the luminance-equal grey map */
  float grey[EW * EH];
  for (int i = 0; i < EW * EH; i++) grey[i] = 0.5f;
  static const char *const g1[] = {"Y"};
  img_layer G = {.name = "", .nchannels = 1, .channel_names = g1, .data = grey, .full_float = true};
  CHECK(img_write("env_grey.exr", EW, EH, &G, 1, &meta, "zip", err, sizeof err));
  double got_g = render_floor("env_grey.exr", 0, &d);
  CHECK_NEAR(got_g, 0.5, 0.005); /* uniform 0.5 sky: E = 0.5·π, radiance 0.5 */
  CHECK_INT(d.n_errors, 0);
  remove("env_test.exr");
  remove("env_grey.exr");
  mr_diags_fini(&d);
  return check_summary("raytrace.envmap");
}
