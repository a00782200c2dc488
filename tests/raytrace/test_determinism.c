/* Determinism: the same frame rendered with 1, 2 and 3 threads gives byte-identical films and
 * EXR files; frame 7 rendered alone (fresh renderer, fresh BVH) equals frame 7 of a sequence
 * 0..7 (refit BVH, warm buffers); a different seed changes the image (so the test can fail).
 * A 12-mob crowd (its meshes and entity scenes built on all threads) is byte-identical for 1, 2
 * and 3 threads too. */
#include <stdio.h>
#include <unistd.h>

#include "check.h"
#include "rt_fixture.h"

#define S 40

static void pose(fx_mob *m, int frame) {
  fx_frame(m, 1);
  m->mats[0].kind = ANIM_MAT_ALPHATEST;
  fx_bone_rot_x(m, 1, 10.0f * frame); /* the head nods a little more every frame */
}

static float *render_frames(fx_mob *m, int threads, unsigned seed, int first, int last, const char *exr) {
  mr_diags d;
  mr_diags_init(&d);
  rt_options o;
  rt_options_defaults(&o);
  o.width = o.height = S;
  o.spp = 8;
  o.threads = threads;
  o.seed = seed;
  o.aovs = RT_AOV_ALBEDO | RT_AOV_DEPTH;
  rt_renderer *r = rt_renderer_create(&o, NULL, 0, &d);
  rt_film film;
  rt_film_init(&film, S, S, o.aovs);
  float *out = NULL;
  for (int f = first; r && f <= last; f++) {
    pose(m, f);
    const anim_frame *fr = &m->frame;
    if (!rt_renderer_begin_frame(r, &fr, 1, f, &d)) break;
    if (f > first) CHECK(!rt_renderer_stats(r)->refit); /* default: rebuild (see rt_options.refit) */
    scn_camera cd;
    memset(&cd, 0, sizeof cd);
    cd.auto_frame = true, cd.turntable = true, cd.turntable_frames = 16, cd.fov_deg = 30, cd.elevation_deg = 20;
    float lo[3] = {-0.5f, 0, -0.5f}, hi[3] = {0.5f, 1, 0.5f};
    rt_camera cam;
    rt_camera_setup(&cd, f, lo, hi, 1.0f, &cam);
    if (!rt_renderer_render(r, &cam, &film, &d)) break;
    if (f == last) {
      out = malloc(sizeof(float) * 4 * S * S);
      memcpy(out, film.rgba, sizeof(float) * 4 * S * S);
      if (exr) CHECK(rt_film_write(&film, exr, f, f / 20.0f, 8, seed, NULL, "path", &d));
    }
  }
  CHECK_INT(d.n_errors, 0);
  rt_film_fini(&film);
  rt_renderer_destroy(r);
  mr_diags_fini(&d);
  return out;
}

static long file_bytes(const char *path, unsigned char **buf) {
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  *buf = malloc((size_t)n + 1);
  if (fread(*buf, 1, (size_t)n, f) != (size_t)n) n = -1;
  fclose(f);
  return n;
}

int main(void) {
  fx_mob *m = calloc(1, sizeof *m);
  fx_init(m, 64, 64);
  fx_coord_texture(&m->tex[0], 64, 64, 0.5f);
  for (int i = 0; i < 64 * 64; i += 7) m->tex[0].image.rgba[i * 4 + 3] = 0; /* holes: filters run */
  fx_bone(m, "body", 0, 0, 0);
  fx_box(m, -4, 0, -4, 8, 8, 8, 0, 0, false);
  fx_bone(m, "head", 0, 8, -4);
  fx_box(m, -3, 8, -8, 6, 6, 6, 0, 16, true);
  char exr[3][64];
  float *img[3];
  for (int t = 0; t < 3; t++) {
    snprintf(exr[t], sizeof exr[t], "determinism_t%d.exr", t + 1);
    img[t] = render_frames(m, t + 1, 1, 3, 3, exr[t]);
  }
  CHECK(img[0] && img[1] && img[2]);
  if (img[0] && img[1] && img[2]) {
    CHECK(memcmp(img[0], img[1], sizeof(float) * 4 * S * S) == 0);
    CHECK(memcmp(img[0], img[2], sizeof(float) * 4 * S * S) == 0);
  }
  unsigned char *b[3] = {0};
  long n[3];
  for (int t = 0; t < 3; t++) n[t] = file_bytes(exr[t], &b[t]);
  CHECK(n[0] > 0 && n[0] == n[1] && n[0] == n[2]);
  if (n[0] > 0 && n[0] == n[1] && n[0] == n[2]) {
    CHECK(memcmp(b[0], b[1], (size_t)n[0]) == 0);
    CHECK(memcmp(b[0], b[2], (size_t)n[0]) == 0);
  }
  for (int t = 0; t < 3; t++) free(b[t]), remove(exr[t]), free(img[t]);

  float *alone = render_frames(m, 2, 1, 7, 7, NULL);
  float *seq = render_frames(m, 2, 1, 0, 7, NULL);
  float *other = render_frames(m, 2, 2, 7, 7, NULL);
  CHECK(alone && seq && other);
  if (alone && seq) CHECK(memcmp(alone, seq, sizeof(float) * 4 * S * S) == 0);
  if (alone && other) CHECK(memcmp(alone, other, sizeof(float) * 4 * S * S) != 0);
  free(alone), free(seq), free(other);

  /* empty-space skipping of camera rays (no ground, invisible background) changes nothing:
   * the same frame with a visible background (which turns the skipping off) under a sun the
   * camera does not see is identical */
  {
    mr_diags d;
    mr_diags_init(&d);
    scn_light sun;
    memset(&sun, 0, sizeof sun);
    sun.kind = SCN_LIGHT_SUN, sun.intensity = 2, sun.angle_deg = 5;
    sun.color[0] = sun.color[1] = sun.color[2] = 1;
    sun.direction[0] = -0.3f, sun.direction[1] = 1, sun.direction[2] = 0.2f;
    float *img2[2] = {0};
    for (int k = 0; k < 2; k++) {
      rt_options o;
      rt_options_defaults(&o);
      o.width = 64, o.height = 48, o.spp = 4, o.ground = false, o.background_visible = k == 1, o.threads = 2;
      rt_renderer *r = rt_renderer_create(&o, &sun, 1, &d);
      pose(m, 2);
      const anim_frame *fr = &m->frame;
      rt_film film;
      rt_film_init(&film, 64, 48, 0);
      rt_camera cam;
      if (r && rt_renderer_begin_frame(r, &fr, 1, 2, &d) && fx_auto_camera(r, 2, 0.3f, 20, 35, 64.0f / 48.0f, &cam)) {
        if (rt_renderer_render(r, &cam, &film, &d)) {
          img2[k] = malloc(sizeof(float) * 4 * 64 * 48);
          memcpy(img2[k], film.rgba, sizeof(float) * 4 * 64 * 48);
        }
        if (k == 0) CHECK(rt_renderer_stats(r)->camera_rays < 64u * 48u * 4u); /* some pixels were skipped */
      }
      rt_film_fini(&film);
      rt_renderer_destroy(r);
    }
    CHECK(img2[0] && img2[1]);
    if (img2[0] && img2[1]) CHECK(memcmp(img2[0], img2[1], sizeof(float) * 4 * 64 * 48) == 0);
    free(img2[0]), free(img2[1]);
    CHECK_INT(d.n_errors, 0);
    mr_diags_fini(&d);
  }
  /* a crowd: 12 copies, each posed and placed differently, rebuilt in parallel */
  {
    enum { NC = 12 };
    fx_mob *crowd = calloc(NC, sizeof *crowd);
    const anim_frame *cf[NC];
    for (int i = 0; i < NC; i++) {
      fx_init(&crowd[i], 64, 64);
      fx_coord_texture(&crowd[i].tex[0], 64, 64, 0.5f);
      for (int k = 0; k < 64 * 64; k += 7) crowd[i].tex[0].image.rgba[k * 4 + 3] = 0;
      fx_bone(&crowd[i], "body", 0, 0, 0);
      fx_box(&crowd[i], -4, 0, -4, 8, 8, 8, 0, 0, false);
      fx_bone(&crowd[i], "head", 0, 8, -4);
      fx_box(&crowd[i], -3, 8, -8, 6, 6, 6, 0, 16, true);
      pose(&crowd[i], i);
      fx_place(&crowd[i], (float)(i % 4) * 1.2f - 1.8f, 0, (float)(i / 4) * 1.2f - 1.2f, (float)(i * 41 % 360));
      cf[i] = &crowd[i].frame;
    }
    float *ci[3] = {0};
    mr_diags d;
    mr_diags_init(&d);
    for (int t = 0; t < 3; t++) {
      rt_options o;
      rt_options_defaults(&o);
      o.width = o.height = S, o.spp = 4, o.threads = t + 1;
      rt_renderer *r = rt_renderer_create(&o, NULL, 0, &d);
      rt_film film;
      rt_film_init(&film, S, S, 0);
      rt_camera cam;
      for (int f = 0; r && f < 2; f++) /* the second frame rebuilds warm slots */
        if (rt_renderer_begin_frame(r, cf, NC, f, &d) && fx_auto_camera(r, 0, 0.05f, 35, 20, 1.0f, &cam)) {
          if (f == 1 && rt_renderer_render(r, &cam, &film, &d)) {
            CHECK_INT(rt_renderer_stats(r)->n_entities, NC);
            ci[t] = malloc(sizeof(float) * 4 * S * S);
            memcpy(ci[t], film.rgba, sizeof(float) * 4 * S * S);
          }
        }
      rt_film_fini(&film);
      rt_renderer_destroy(r);
    }
    CHECK(ci[0] && ci[1] && ci[2]);
    if (ci[0] && ci[1] && ci[2]) {
      CHECK(memcmp(ci[0], ci[1], sizeof(float) * 4 * S * S) == 0);
      CHECK(memcmp(ci[0], ci[2], sizeof(float) * 4 * S * S) == 0);
      double cov = 0;
      for (int k = 0; k < S * S; k++) cov += ci[0][k * 4 + 3];
      CHECK(cov > 0.05 * S * S); /* the crowd is in the picture */
    }
    for (int t = 0; t < 3; t++) free(ci[t]);
    for (int i = 0; i < NC; i++) fx_free(&crowd[i]);
    free(crowd);
    CHECK_INT(d.n_errors, 0);
    mr_diags_fini(&d);
  }
  fx_free(m);
  free(m);
  return check_summary("raytrace.determinism");
}
