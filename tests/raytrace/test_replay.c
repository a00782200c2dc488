/* Ray recording and replay (rt_renderer_record_rays / rt_renderer_bench_replay, the rays/s
 * figures of scripts/bench-render): a recorded render gives the same film as an unrecorded one;
 * the recording holds exactly the rays the render counted, per kind; replaying one at a time and
 * in packets replays all of them; turning recording on again starts afresh, off drops it. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "rt_fixture.h"

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  fx_mob *m = calloc(1, sizeof *m);
  fx_holed_mob(m, 7, false);
  rt_options o;
  rt_options_defaults(&o);
  o.width = 40, o.height = 30, o.spp = 4, o.threads = 2;
  rt_renderer *r = rt_renderer_create(&o, NULL, 0, &d);
  CHECK(r != NULL);
  if (!r) return check_summary("raytrace.replay");
  const anim_frame *fr = &m->frame;
  CHECK(rt_renderer_begin_frame(r, &fr, 1, 0, &d));
  rt_camera cam;
  CHECK(fx_auto_camera(r, 0, 0.05f, 20, 35, 40.0f / 30.0f, &cam));
  rt_film a, b;
  CHECK(rt_film_init(&a, o.width, o.height, 0) && rt_film_init(&b, o.width, o.height, 0));
  uint64_t n = 1;
  CHECK(rt_renderer_bench_replay(r, false, RT_REPLAY_CAMERA, &n) == 0 && n == 0); /* nothing recorded */
  CHECK(rt_renderer_render(r, &cam, &a, &d));
  CHECK(rt_renderer_record_rays(r, true));
  CHECK(rt_renderer_render(r, &cam, &b, &d));
  CHECK(memcmp(a.rgba, b.rgba, sizeof(float) * 4 * o.width * o.height) == 0); /* recording changes nothing */
  const rt_stats *s = rt_renderer_stats(r);
  uint64_t cast = s->camera_rays + s->bounce_rays + s->shadow_rays, cam_rays = s->camera_rays;
  uint64_t shadow_rays = s->shadow_rays;
  printf("rays cast: %llu (camera %llu, shadow %llu)\n", (unsigned long long)cast, (unsigned long long)cam_rays,
         (unsigned long long)shadow_rays);
  CHECK(cast > 0 && shadow_rays > 0);
  unsigned all = RT_REPLAY_CAMERA | RT_REPLAY_BOUNCE | RT_REPLAY_SHADOW;
  CHECK(rt_renderer_bench_replay(r, false, all, &n) > 0);
  CHECK_INT((long long)n, (long long)cast);
  CHECK(rt_renderer_bench_replay(r, true, all, &n) > 0);
  CHECK_INT((long long)n, (long long)cast);
  rt_renderer_bench_replay(r, true, RT_REPLAY_CAMERA, &n);
  CHECK_INT((long long)n, (long long)cam_rays);
  rt_renderer_bench_replay(r, false, RT_REPLAY_SHADOW, &n);
  CHECK_INT((long long)n, (long long)shadow_rays);
  /* on again: a fresh recording of the next render only */
  CHECK(rt_renderer_record_rays(r, true));
  CHECK(rt_renderer_render(r, &cam, &b, &d));
  rt_renderer_bench_replay(r, false, all, &n);
  CHECK_INT((long long)n, (long long)cast);
  CHECK(rt_renderer_record_rays(r, false));
  CHECK(rt_renderer_bench_replay(r, false, all, &n) == 0 && n == 0);
  CHECK_INT(d.n_errors, 0);
  rt_film_fini(&a);
  rt_film_fini(&b);
  rt_renderer_destroy(r);
  fx_free(m);
  free(m);
  mr_diags_fini(&d);
  return check_summary("raytrace.replay");
}
