/* Additive layers (charged creeper armour, beams) in the path look: an opaque cube inside a
 * bigger additive shell. The camera ray crosses the shell's front and back faces without a
 * bounce, so a pixel over the cube is fully covered (alpha 1) and lit as if the shell were not
 * there plus the shell's light; a pixel where the ray crosses only the shell stays uncovered
 * (alpha 0) and holds just the shell's light (2 crossings × texel · light multiplier), not the
 * sky; and its PNG pixel is a glow (alpha from the light), not a blown-out white. (Before:
 * coverage came only from the first hit, and a ray leaving through the shell collected the
 * sky as if it had bounced, so the charged creeper rendered as a white ghost.) */
#include <stdio.h>
#include <unistd.h>

#include "check.h"
#include "img.h"
#include "rt_fixture.h"

#define W 48

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  /* two layers of one entity: layer 0 the cube (opaque grey), layer 1 the shell (additive) */
  fx_mob *m = calloc(1, sizeof *m);
  fx_init(m, 16, 16);
  fx_solid_texture(&m->tex[0], 16, 16, 0.5f, 0.5f, 0.5f, 1.0f);
  fx_bone(m, "cube", 0, 0, 0);
  fx_box(m, -4, 4, -4, 8, 8, 8, 0, 0, false); /* 0.5 blocks, y 0.25 .. 0.75 */
  fx_frame(m, 1);
  m->mats[0].kind = ANIM_MAT_OPAQUE;
  fx_mob *sh = calloc(1, sizeof *sh);
  fx_init(sh, 16, 16);
  fx_solid_texture(&sh->tex[0], 16, 16, 0.2f, 0.4f, 0.8f, 1.0f);
  fx_bone(sh, "shell", 0, 0, 0);
  fx_box(sh, -12, 0, -8, 24, 16, 16, 0, 0, false); /* 1.5 × 1 × 1 blocks: beyond the cube in x and z */
  fx_frame(sh, 1);
  sh->mats[0].kind = ANIM_MAT_ADDITIVE;
  sh->layer.light_multiplier = 0.5f;
  anim_layer layers[2] = {m->layer, sh->layer};
  anim_frame fr = m->frame;
  fr.layers = layers, fr.n_layers = 2;

  rt_options o;
  rt_options_defaults(&o);
  o.width = W, o.height = W, o.spp = 16, o.threads = 2, o.ground = false;
  rt_renderer *r = rt_renderer_create(&o, NULL, 0, &d);
  CHECK(r != NULL);
  rt_film f;
  rt_film_init(&f, W, W, 0);
  const anim_frame *fp = &fr;
  if (r && rt_renderer_begin_frame(r, &fp, 1, 0, &d)) {
    rt_camera cam; /* orthographic, looking along −z at the centre, 2 blocks across */
    fx_camera(&cam, 0, 0.5f, 0, 0, 0, -1, 5, 2.0f);
    CHECK(rt_renderer_render(r, &cam, &f, &d));
    /* centre pixel: over the cube */
    const float *c = &f.rgba[((W / 2) * W + W / 2) * 4];
    printf("over the cube: rgba %.3f %.3f %.3f %.3f\n", c[0], c[1], c[2], c[3]);
    CHECK_NEAR(c[3], 1.0, 1e-6);
    /* the grey cube lit, plus the shell's front face once: + (0.1, 0.2, 0.4); bounce rays from
     * the cube cross the shell too, so its light also tints the cube (at most a few times that) */
    CHECK(c[2] - c[0] > 0.29f && c[2] - c[0] < 0.8f);
    CHECK(c[1] - c[0] > 0.09f && c[1] - c[0] < 0.4f);
    /* x = 0.6 blocks (pixel 38 of 48 over [−1, 1]): the shell only (x ≤ 0.75), no cube (x ≤ 0.25).
     * Two crossings of a texel (0.2, 0.4, 0.8), a = 1, multiplier 0.5: exactly (0.2, 0.4, 0.8) */
    const float *g = &f.rgba[((W / 2) * W + 38) * 4];
    printf("through the shell only: rgba %.4f %.4f %.4f %.4f\n", g[0], g[1], g[2], g[3]);
    CHECK_NEAR(g[3], 0.0, 1e-6);
    CHECK_NEAR(g[0], 0.2, 1e-3);
    CHECK_NEAR(g[1], 0.4, 1e-3);
    CHECK_NEAR(g[2], 0.8, 1e-3);
    /* beside the shell: nothing */
    const float *e = &f.rgba[((W / 2) * W + 46) * 4];
    CHECK(e[0] == 0 && e[3] == 0);
    /* PNG: the glow pixel keeps its colour, with alpha = its brightest channel */
    char path[64];
    snprintf(path, sizeof path, "additive_%d.png", (int)getpid());
    CHECK(rt_film_write(&f, path, 0, 0, 16, 0, NULL, "path", &d));
    img_buf b;
    memset(&b, 0, sizeof b);
    char err[256] = "";
    CHECK(img_read(path, true, &b, err, sizeof err));
    if (b.data && b.nchannels == 4) {
      const float *p = &b.data[((W / 2) * W + 38) * 4];
      printf("PNG glow pixel (linear): %.3f %.3f %.3f alpha %.3f\n", p[0], p[1], p[2], p[3]);
      CHECK_NEAR(p[3], 0.8, 0.01);
      CHECK_NEAR(p[2], 1.0, 0.01);         /* 0.8 / 0.8 */
      CHECK_NEAR(p[1], 0.5, 0.02);         /* 0.4 / 0.8 */
      CHECK_NEAR(p[0] * p[3], 0.2, 0.01);  /* premultiplied back: the light itself */
    }
    img_buf_free(&b);
    remove(path);
  }
  rt_film_fini(&f);
  rt_renderer_destroy(r);
  fx_free(m), fx_free(sh);
  free(m), free(sh);
  CHECK_INT(d.n_errors, 0);
  mr_diags_fini(&d);
  return check_summary("raytrace.additive");
}
