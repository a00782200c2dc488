/* Environment maps through img_read, importance-sampled: a white diffuse floor seen from
 * above under a non-uniform lat-long map (a bright patch, a gradient, a dark floor) must have
 * radiance E/π, with E = Σ L·cosθ·dω over the map's upper hemisphere computed here by direct
 * quadrature of the same pixels — checks the CDF, the pdf and the MIS weights together.
 * Also: the map's rotation turns it, and a single-channel map is read as grey. The map with
 * the hot patch is table-sampled, the smooth gradient without it cosine-sampled (env.cosine,
 * rt_light.c env_choose_sampling), and both give E/π; with more lights than next-event
 * estimation samples at once (RT_NEE_ALL), light selection by estimated contribution still
 * gives the exact sum (suns at several heights, one below the horizon, and the map). */
#include <stdio.h>

#include "check.h"
#include "img.h"
#include "rt_fixture.h"
#include "rt_internal.h"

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

/* render_floor_lights: the floor's mean luminance under lights[0] = the map plus n_suns suns;
 * *cosine: whether the map is cosine-sampled */
#define N_SUNS 5
static const float sun_el[N_SUNS] = {80, 50, 25, 8, -30}; /* degrees above the horizon */
static const float sun_e[N_SUNS] = {1.5f, 0.8f, 2.0f, 0.6f, 3.0f};

static bool last_rows_only; /* env.rows_only of the last render_floor_lights map */
static void check_row_lookup(const rt_env *e, const char *what);
static double render_floor_lights(const char *path, float rot, int n_suns, bool *cosine, mr_diags *d) {
  scn_light lights[1 + N_SUNS];
  memset(lights, 0, sizeof lights);
  scn_light *env = &lights[0];
  env->kind = SCN_LIGHT_ENV;
  env->color[0] = env->color[1] = env->color[2] = 1;
  env->intensity = 1;
  env->env_map = path;
  env->env_rotation_deg = rot;
  for (int i = 0; i < n_suns; i++) {
    scn_light *l = &lights[1 + i];
    float el = sun_el[i] * (float)(M_PI / 180), az = 0.7f * (float)i;
    l->kind = SCN_LIGHT_SUN, l->intensity = sun_e[i], l->angle_deg = 0.5f;
    l->color[0] = l->color[1] = l->color[2] = 1;
    l->direction[0] = cosf(el) * sinf(az), l->direction[1] = sinf(el), l->direction[2] = cosf(el) * cosf(az);
  }
  rt_options o;
  rt_options_defaults(&o);
  o.width = o.height = 16;
  o.spp = 256;
  o.max_depth = 1;
  o.threads = 2;
  o.shadow_catcher = false;
  o.ground_albedo[0] = o.ground_albedo[1] = o.ground_albedo[2] = 1;
  rt_renderer *r = rt_renderer_create(&o, lights, 1 + n_suns, d);
  if (!r) return -1;
  if (cosine) *cosine = r->lights[0].env.cosine;
  last_rows_only = r->lights[0].env.rows_only;
  if (last_rows_only) check_row_lookup(&r->lights[0].env, path);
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

static double render_floor(const char *path, float rot, mr_diags *d) {
  return render_floor_lights(path, rot, 0, NULL, d);
}

/* The row lookup of maps constant along rows (env.rows_only: the studio sky, uniform skies) finds
 * the row floor(acos(cosθ)·h/π) of the full lookup — checked in double precision for 200 000
 * directions, a mismatch allowed only within 1e-6 of a row boundary — and gives that row's value. */
static void check_row_lookup(const rt_env *e, const char *what) {
  int bad = 0, near = 0;
  uint32_t h = 12345u;
  for (int i = 0; i < 200000; i++) {
    h = rt_hash(h + (uint32_t)i);
    float cy = i < 1000 ? -1.0f + 2.0f * (float)i / 999.0f : (float)(h >> 8) * (2.0f / 16777216.0f) - 1.0f;
    float st = sqrtf(fmaxf(0.0f, 1.0f - cy * cy)), phi = (float)(h & 0xffff) * (6.2831853f / 65536.0f);
    v3 dir = v3_make(st * sinf(phi), cy, -st * cosf(phi));
    double fy = acos((double)cy) / M_PI * e->h;
    int want = fy < e->h ? (int)fy : e->h - 1;
    v3 got = rt_env_eval(e, dir);
    const float *c = &e->rgb[(size_t)want * e->w * 3];
    if (got.x != c[0] || got.y != c[1] || got.z != c[2]) {
      double frac = fy - floor(fy);
      if (frac < 1e-5 || frac > 1 - 1e-5) near++;
      else bad++;
    }
  }
  printf("%s: row lookup: %d of 200000 directions in another row (%d at a boundary)\n", what, bad, near);
  CHECK_INT(bad, 0);
}

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  { /* the default studio sky is constant along rows: its lookups read the row alone */
    rt_options o;
    rt_options_defaults(&o);
    o.width = o.height = 8;
    rt_renderer *r = rt_renderer_create(&o, NULL, 0, &d);
    CHECK(r != NULL);
    if (r) {
      rt_env_set_rotation(&r->lights[0].env, 37.0f);
      CHECK(r->lights[0].env.rows_only);
      check_row_lookup(&r->lights[0].env, "studio sky");
      rt_renderer_destroy(r);
    }
  }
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
  bool cosine = true;
  double got = render_floor_lights("env_test.exr", 0, 0, &cosine, &d);
  printf("floor radiance %.5f, expected %.5f (E = %.4f)\n", got, want, E);
  CHECK_NEAR(got, want, 0.01 * want);
  CHECK(!cosine); /* the hot patch holds most of the light: the table samples it */
  CHECK(!last_rows_only); /* and it is not constant along its rows */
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
  /* the smooth gradient alone (no patch): cosine-sampled, still E/π */
  for (int y = 0; y < EH; y++)
    for (int x = 10; x < 14; x++)
      if (y >= 6 && y < 9) {
        float *p = &map[(y * EW + x) * 3];
        float sky = 0.3f + 0.7f * (0.5f - (y + 0.5f) / EH) * 2;
        p[0] = sky * 0.8f, p[1] = sky, p[2] = sky * 1.2f;
      }
  CHECK(img_write("env_smooth.exr", EW, EH, &L, 1, &meta, "zip", err, sizeof err));
  double E_s = expected_irradiance(), want_s = E_s / M_PI;
  cosine = false;
  double got_s = render_floor_lights("env_smooth.exr", 30, 0, &cosine, &d);
  printf("smooth map: floor radiance %.5f, expected %.5f\n", got_s, want_s);
  CHECK(cosine);
  CHECK(last_rows_only); /* the gradient without the patch: read by row (check_row_lookup ran) */
  CHECK_NEAR(got_s, want_s, 0.01 * want_s);
  /* the same map and five suns (one below the horizon): six lights, more than RT_NEE_ALL, so one
   * light per vertex, chosen by estimated contribution; the floor gets E_map + Σ E_sun·sin(el) */
  CHECK(1 + N_SUNS > RT_NEE_ALL);
  double E_all = E_s;
  for (int i = 0; i < N_SUNS; i++)
    if (sun_el[i] > 0) E_all += sun_e[i] * sin(sun_el[i] * M_PI / 180) * (1 + cos(0.25 * M_PI / 180)) / 2;
  double got_all = render_floor_lights("env_smooth.exr", 30, N_SUNS, NULL, &d);
  printf("map + %d suns: floor radiance %.5f, expected %.5f\n", N_SUNS, got_all, E_all / M_PI);
  CHECK_NEAR(got_all, E_all / M_PI, 0.01 * E_all / M_PI);
  /* ... and with four lights, each sampled at every vertex */
  double E_4 = E_s;
  for (int i = 0; i < 3; i++) E_4 += sun_e[i] * sin(sun_el[i] * M_PI / 180) * (1 + cos(0.25 * M_PI / 180)) / 2;
  double got_4 = render_floor_lights("env_smooth.exr", 30, 3, NULL, &d);
  printf("map + 3 suns: floor radiance %.5f, expected %.5f\n", got_4, E_4 / M_PI);
  CHECK_NEAR(got_4, E_4 / M_PI, 0.01 * E_4 / M_PI);
  remove("env_smooth.exr");
  CHECK_INT(d.n_errors, 0);
  remove("env_test.exr");
  remove("env_grey.exr");
  mr_diags_fini(&d);
  return check_summary("raytrace.envmap");
}
