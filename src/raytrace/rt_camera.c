/* rt_camera — camera rays for perspective and orthographic projections (placement is
 * src/scene/camera.c's). */
#include <string.h>

#include "rt_internal.h"

/* The ray through film point (sx, sy) of a w×h image: x, y in [−1, 1], t = tan(fov/2) or half
 * the orthographic height. One definition for rt_camera_ray and rt_camera_rays. */
static inline __attribute__((always_inline)) void cam_ray(int ortho, v3 F, v3 R, v3 U, v3 E, float t, float aspect,
                                                          int w, int h, float sx, float sy, v3 *o, v3 *d) {
  float x = 2.0f * sx / (float)w - 1.0f, y = 1.0f - 2.0f * sy / (float)h;
  if (ortho) {
    *o = v3_add(E, v3_add(v3_scale(R, x * t * aspect), v3_scale(U, y * t)));
    *d = F;
  } else {
    *o = E;
    /* v3_norm, its test as selects (if-converted in rt_camera_rays' loop) */
    v3 a = v3_add(F, v3_add(v3_scale(R, x * t * aspect), v3_scale(U, y * t)));
    float l = v3_len(a), inv = 1.0f / l;
    v3 q = v3_scale(a, inv);
    *d = l > 0 ? q : a;
  }
}

static float cam_t(const rt_camera *c) {
  if (c->kind == SCN_CAM_ORTHOGRAPHIC) return c->ortho_height * 0.5f;
  return c->tan_half_ > 0 ? c->tan_half_ : tanf(c->fov_deg * 0.5f * (RT_PI / 180.0f));
}

void rt_camera_ray(const rt_camera *c, int w, int h, float sx, float sy, v3 *o, v3 *d) {
  cam_ray(c->kind == SCN_CAM_ORTHOGRAPHIC, v3_from(c->forward), v3_from(c->right), v3_from(c->up), v3_from(c->eye),
          cam_t(c), (float)w / (float)h, w, h, sx, sy, o, d);
}

void rt_camera_rays(const rt_camera *c, int w, int h, int n, const float *restrict sx, const float *restrict sy,
                    float *restrict ox, float *restrict oy, float *restrict oz, float *restrict dx, float *restrict dy,
                    float *restrict dz) {
  v3 F = v3_from(c->forward), R = v3_from(c->right), U = v3_from(c->up), E = v3_from(c->eye);
  float t = cam_t(c), aspect = (float)w / (float)h;
  int ortho = c->kind == SCN_CAM_ORTHOGRAPHIC;
  /* one loop per projection, branch-free inside: the compiler vectorizes it */
#define MR_CAM_LOOP(ORTHO)                                                  \
  for (int j = 0; j < n; j++) {                                             \
    v3 o, d;                                                                \
    cam_ray(ORTHO, F, R, U, E, t, aspect, w, h, sx[j], sy[j], &o, &d);      \
    ox[j] = o.x, oy[j] = o.y, oz[j] = o.z, dx[j] = d.x, dy[j] = d.y, dz[j] = d.z; \
  }
  if (ortho) MR_CAM_LOOP(1) else MR_CAM_LOOP(0)
#undef MR_CAM_LOOP
}
