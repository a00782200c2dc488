/* The first vertex in lockstep (paths_packet: a camera packet's 16 paths shaded together, their
 * shadow and bounce rays traced as Embree packets) gives the bytes of one path at a time
 * (path_run for every path, rt_renderer.lockstep_off), and the x86-64-v3 copy of the render
 * kernels (rt_renderer.isa, src/raytrace/isa/rt_v3.h) the bytes of the baseline copy, where this
 * CPU has it (else that half is reported as skipped): an alpha-tested mob with holes, under the
 * default studio light with the shadow catcher, with a visible grey ground instead, under a
 * uniform sky with the background visible, with adaptive sampling, with partial packets (spp not
 * a multiple of 16), with more lights than RT_NEE_ALL (no lockstep at surfaces) and with alpha
 * blending (rays pass faces by their own seeds). Each image is checked to hold what the
 * comparison is about (covered pixels, shadow, light). */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "rt_fixture.h"
#include "rt_internal.h"

#define W 48
#define H 36

/* Renders the mob with o and the lights, lockstep on or off, with the kernels isa, into a fresh
 * array (W·H·4). */
static float *render(fx_mob *m, const rt_options *o, const scn_light *lights, int nl, bool off, int isa) {
  mr_diags d;
  mr_diags_init(&d);
  rt_renderer *r = rt_renderer_create(o, lights, nl, &d);
  CHECK(r != NULL);
  float *out = NULL;
  if (r) {
    r->lockstep_off = off;
    r->isa = isa;
    const anim_frame *fr = &m->frame;
    CHECK(rt_renderer_begin_frame(r, &fr, 1, 0, &d));
    rt_camera cam;
    CHECK(fx_auto_camera(r, 0, 0.1f, 25, 35, (float)W / H, &cam));
    rt_film f;
    CHECK(rt_film_init(&f, W, H, 0));
    CHECK(rt_renderer_render(r, &cam, &f, &d));
    out = malloc(sizeof(float) * 4 * W * H);
    memcpy(out, f.rgba, sizeof(float) * 4 * W * H);
    rt_film_fini(&f);
    rt_renderer_destroy(r);
  }
  CHECK_INT(d.n_errors, 0);
  mr_diags_fini(&d);
  return out;
}

/* Pixels with alpha in (lo, hi], and the largest RGB value. */
static int count_alpha(const float *img, float lo, float hi, float *max_rgb) {
  int n = 0;
  *max_rgb = 0;
  for (int i = 0; i < W * H; i++) {
    if (img[i * 4 + 3] > lo && img[i * 4 + 3] <= hi) n++;
    for (int c = 0; c < 3; c++)
      if (img[i * 4 + c] > *max_rgb) *max_rgb = img[i * 4 + c];
  }
  return n;
}

static int n_differ(const float *a, const float *b) {
  int diff = 0;
  for (int i = 0; i < W * H * 4; i++) diff += memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return diff;
}

static bool have_v3;

/* Lockstep on and off, and the baseline and x86-64-v3 kernels, byte for byte; returns the image
 * (lockstep on, baseline) for the content checks. */
static float *same(const char *what, fx_mob *m, const rt_options *o, const scn_light *lights, int nl) {
  float *a = render(m, o, lights, nl, false, RT_ISA_BASELINE), *b = render(m, o, lights, nl, true, RT_ISA_BASELINE);
  float *c = have_v3 ? render(m, o, lights, nl, false, RT_ISA_X86_64_V3) : NULL;
  if (!a || !b || (have_v3 && !c)) {
    free(b);
    free(c);
    return a;
  }
  int diff = n_differ(a, b), diff_v3 = c ? n_differ(a, c) : -1;
  float mx;
  printf("%s: %d of %d values differ lockstep off, %d with the x86-64-v3 kernels%s; alpha 1: %d px, "
         "alpha in (0.02, 0.99]: %d px\n", what, diff, W * H * 4, diff_v3 < 0 ? 0 : diff_v3,
         c ? "" : " (skipped: not on this CPU or build)", count_alpha(a, 0.99f, 1.0f, &mx),
         count_alpha(a, 0.02f, 0.99f, &mx));
  CHECK_INT(diff, 0);
  if (c) CHECK_INT(diff_v3, 0);
  free(b);
  free(c);
  return a;
}

int main(void) {
  have_v3 = rt_isa_available(RT_ISA_X86_64_V3);
  fx_mob *m = calloc(1, sizeof *m);
  fx_holed_mob(m, 11, true);
  rt_options o;
  rt_options_defaults(&o);
  o.width = W, o.height = H, o.spp = 16, o.threads = 2;
  float mx;

  /* 1. the default studio light and the shadow catcher: surfaces and catcher samples in lockstep */
  float *img = same("studio + catcher, 16 spp", m, &o, NULL, 0);
  if (img) {
    CHECK(count_alpha(img, 0.99f, 1.0f, &mx) > 100);     /* the mob covers pixels */
    CHECK(count_alpha(img, 0.02f, 0.99f, &mx) > 20);     /* the catcher's shadow and the edges */
    CHECK(mx > 0.05f);                                   /* lit */
    free(img);
  }
  /* 2. partial packets (20 = 16 + 4) and two threads */
  o.spp = 20;
  free(same("studio + catcher, 20 spp", m, &o, NULL, 0));
  /* 3. a visible grey ground instead of the catcher: the ground as a bounce vertex */
  o.spp = 16, o.shadow_catcher = false;
  img = same("studio, visible ground", m, &o, NULL, 0);
  if (img) {
    CHECK(count_alpha(img, 0.99f, 1.0f, &mx) > W * H / 2); /* the ground covers the lower half */
    free(img);
  }
  /* 4. a uniform sky and a sun, the background visible (camera misses go to path_run) */
  scn_light uni[6];
  memset(uni, 0, sizeof uni);
  uni[0].kind = SCN_LIGHT_ENV, uni[0].env_map = "", uni[0].intensity = 0.9f;
  uni[0].color[0] = uni[0].color[1] = uni[0].color[2] = 1;
  for (int k = 1; k < 6; k++) {
    uni[k].kind = SCN_LIGHT_SUN, uni[k].intensity = 0.6f, uni[k].angle_deg = 9.0f;
    uni[k].color[0] = uni[k].color[1] = uni[k].color[2] = 1;
    uni[k].direction[0] = 0.3f * (float)(k - 3), uni[k].direction[1] = 0.8f, uni[k].direction[2] = 0.4f;
  }
  o.ground = false, o.background_visible = true;
  img = same("uniform sky + sun, background", m, &o, uni, 2);
  if (img) {
    CHECK(count_alpha(img, 0.99f, 1.0f, &mx) > 100);
    CHECK(img[3] == 0 && img[0] > 0.5f); /* a corner sees the sky, alpha 0 */
    free(img);
  }
  /* 5. adaptive sampling: packets of the pass schedule, two half accumulators */
  o.ground = true, o.shadow_catcher = true, o.background_visible = false, o.spp = 64, o.noise = 0.05f;
  free(same("studio + catcher, --noise 0.05", m, &o, NULL, 0));
  /* 6. six lights (> RT_NEE_ALL): one light chosen per vertex, surfaces not in lockstep */
  o.noise = 0, o.spp = 16, o.shadow_catcher = false;
  free(same("six lights", m, &o, uni, 6));
  /* 7. alpha blending: shadow and bounce rays pass a face by a hash of their own seed (the
   * filter reads it from the ray id), so the packets' seeds must be path_run's */
  o.shadow_catcher = true;
  m->mats[0].kind = ANIM_MAT_ALPHABLEND;
  for (int i = 0; i < 16 * 16; i += 3) m->tex[0].image.rgba[i * 4 + 3] = 0.5f;
  img = same("alpha blend, studio + catcher", m, &o, NULL, 0);
  if (img) {
    CHECK(count_alpha(img, 0.02f, 1.0f, &mx) > 300);
    free(img);
  }
  fx_free(m);
  free(m);
  return check_summary("raytrace.lockstep");
}
