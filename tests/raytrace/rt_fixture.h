/* rt_fixture — the test mobs of frame/frm_fixture.h, rendered: a fresh renderer per render and
 * simple cameras, for the raytrace tests and benchmark. */
#ifndef MR_RT_FIXTURE_H
#define MR_RT_FIXTURE_H

#include "frame/frm_fixture.h"
#include "raytrace.h"

/* Renders the mob's frame 0 with options `o` (size, look, aovs, threads) from `cam` into
 * `film`, which is (re)made to fit; a fresh renderer each time. False on any failure. */
static inline bool fx_render(fx_mob *m, const rt_options *o, const rt_camera *cam, rt_film *film, mr_diags *d) {
  rt_renderer *r = rt_renderer_create(o, NULL, 0, d);
  if (!r) return false;
  const anim_frame *fr = &m->frame;
  bool ok = rt_renderer_begin_frame(r, &fr, 1, 0, d);
  rt_film_fini(film);
  ok = ok && rt_film_init(film, o->width, o->height, o->aovs) && rt_renderer_render(r, cam, film, d);
  rt_renderer_destroy(r);
  return ok;
}

/* The alpha-tested two-bone mob of the integrator tests (test_lockstep, test_replay): a 16×16
 * coordinate texture with a hole every `hole_every` texels (filter functions run), a body and a
 * head, and with `legs` two legs under the body (a shadow, occluders near faces); frame 1 posed. */
static inline void fx_holed_mob(fx_mob *m, int hole_every, bool legs) {
  fx_init(m, 16, 16);
  fx_coord_texture(&m->tex[0], 16, 16, 0.5f);
  for (int i = 0; i < 16 * 16; i += hole_every) m->tex[0].image.rgba[i * 4 + 3] = 0;
  fx_bone(m, "body", 0, 6, 0);
  fx_box(m, -4, 6, -6, 8, 6, 12, 0, 0, false);
  fx_bone(m, "head", 0, 10, -6);
  fx_box(m, -3, 9, -11, 6, 6, 5, 0, 0, false);
  if (legs) {
    fx_box(m, -3, 0, -4, 2, 6, 2, 0, 0, false);
    fx_box(m, 1, 0, 3, 2, 6, 2, 0, 0, false);
  }
  fx_frame(m, 1);
  m->mats[0].kind = ANIM_MAT_ALPHATEST;
}

/* The auto-framed perspective camera (30°) of frame `frame` around what the renderer posed (after
 * rt_renderer_begin_frame): margin, elevation and azimuth as in scn_camera. False without bounds. */
static inline bool fx_auto_camera(const rt_renderer *r, int frame, float margin, float elevation_deg,
                                  float azimuth_deg, float aspect, rt_camera *cam) {
  float lo[3], hi[3];
  if (!rt_renderer_bounds(r, lo, hi)) return false;
  scn_camera cd;
  memset(&cd, 0, sizeof cd);
  cd.auto_frame = true, cd.margin = margin, cd.fov_deg = 30, cd.elevation_deg = elevation_deg;
  cd.azimuth_deg = azimuth_deg;
  rt_camera_setup(&cd, frame, lo, hi, aspect, cam);
  return true;
}

/* A camera looking along `fwd` at `target` from `dist` blocks, orthographic with the given
 * view height (0 = perspective 30°). */
static inline void fx_camera(rt_camera *c, float tx, float ty, float tz, float fx, float fy, float fz, float dist,
                             float ortho_h) {
  memset(c, 0, sizeof *c);
  float l = sqrtf(fx * fx + fy * fy + fz * fz);
  fx /= l, fy /= l, fz /= l;
  c->kind = ortho_h > 0 ? SCN_CAM_ORTHOGRAPHIC : SCN_CAM_PERSPECTIVE;
  c->ortho_height = ortho_h;
  c->fov_deg = 30;
  c->eye[0] = tx - fx * dist, c->eye[1] = ty - fy * dist, c->eye[2] = tz - fz * dist;
  c->forward[0] = fx, c->forward[1] = fy, c->forward[2] = fz;
  float ux = 0, uy = 1, uz = 0;
  if (fabsf(fy) > 0.999f) ux = 0, uy = 0, uz = -1;
  /* right = forward × up */
  float rx = fy * uz - fz * uy, ry = fz * ux - fx * uz, rz = fx * uy - fy * ux;
  l = sqrtf(rx * rx + ry * ry + rz * rz);
  rx /= l, ry /= l, rz /= l;
  c->right[0] = rx, c->right[1] = ry, c->right[2] = rz;
  /* up = right × forward */
  c->up[0] = ry * fz - rz * fy, c->up[1] = rz * fx - rx * fz, c->up[2] = rx * fy - ry * fx;
}

#endif
