/* bench_render — the figures of scripts/bench-render (not a ctest: timings belong to
 * benchmarks): (a) bare Embree rays/s through the renderer's own BVH with the same ray mix,
 * (b) the path tracer's rays/s and b/a, (c) per-frame rebuild share for one mob at 1920×1080
 * 16 spp and for a 1000-mob crowd. Mobs are built by hand (rt_fixture.h): 40 boxes each.
 * usage: bench_render THREADS [out.obj] [MODE [noground [SPP]]]
 *   no MODE: (a)–(c); out.obj: also export the last single-mob frame
 *   MODE single: one 1080p frame (frame 0) of the single mob, SPP samples (default 16) — (d)
 *   MODE export: pose and frame exactly what `single` renders, print its camera, write out.obj
 *   MODE quick / quicksingle: 480×270 versions for profiling
 * Equal-error runs of (e) (scripts/bench-render), for MODE single/export:
 *   BENCH_SIZE=WxH        film size (default 1920x1080, 480x270 with quick)
 *   BENCH_LIGHTS=uniform  a uniform 0.9 sky + the default key sun (what the tutorial can express)
 *                         instead of the studio sky + sun; BENCH_LIGHTS=sky: that sky alone
 *   BENCH_WHITE=1         the mob untextured white (albedo 1, no holes): the tutorial's material
 *   BENCH_EXR=PATH        write the film (linear EXR) for the error measurement
 *   BENCH_NOISE=T         adaptive sampling (rt_options.noise) with SPP as the cap
 *   BENCH_SEED=S          the sampling seed (a reference with its own seed shares no samples)
 *   BENCH_REPLAY=1        also record the frame's rays and replay them through bare Embree (one at a
 *                         time and in 16-wide packets) against mobrender's own rays/s
 *   BENCH_BG=0            with BENCH_LIGHTS=uniform: the background stays transparent (as Cycles' film)
 *   BENCH_LIGHT_SCALE=K   with BENCH_LIGHTS=uniform: both lights' intensities times K ((e): 0.5, so
 *                         that no pixel of the white mob reaches the tutorial's clamp at 1)
 *   BENCH_TUT_BG=B        with BENCH_EXR: the film composited over a constant background B and
 *                         encoded as Embree's tutorial writes its frame buffer, floor(255.01 ·
 *                         clamp(x, 0, 1)) / 255 per channel ((e): both images in one encoding)
 *   BENCH_ENV_OUT=PATH    write the first light's environment table (linear EXR, the studio sky as
 *                         mobrender evaluates it, intensity included) for Cycles' world (f) */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "img.h"
#include "job_internal.h"
#include "rt_fixture.h"
#include "rt_internal.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* A 40-box quadruped-ish mob: body, head, snout, ears, 4 legs × 3 segments, tail, spikes. */
static void build_mob(fx_mob *m) {
  fx_init(m, 64, 64);
  fx_coord_texture(&m->tex[0], 64, 64, 0.4f);
  for (int i = 0; i < 64 * 64; i += 13) m->tex[0].image.rgba[i * 4 + 3] = 0; /* some holes */
  fx_bone(m, "body", 0, 10, 0);
  fx_box(m, -5, 8, -8, 10, 8, 16, 0, 0, false);
  fx_bone(m, "head", 0, 14, -8);
  fx_box(m, -4, 12, -15, 8, 8, 7, 0, 24, false);
  fx_box(m, -2, 12, -17, 4, 3, 2, 30, 24, false);
  fx_box(m, -4, 20, -12, 2, 3, 1, 40, 0, false);
  fx_box(m, 2, 20, -12, 2, 3, 1, 40, 0, true);
  for (int leg = 0; leg < 4; leg++) {
    float x = leg & 1 ? 1.5f : -4.5f, z = leg & 2 ? 4.0f : -7.0f;
    fx_bone(m, "leg", x + 1.5f, 8, z + 1.5f);
    for (int s = 0; s < 3; s++) fx_box(m, x, 8 - 2.7f * (s + 1), z, 3, 2.7f, 3, 0, 48, leg & 1);
  }
  fx_bone(m, "tail", 0, 14, 8);
  for (int s = 0; s < 4; s++) fx_box(m, -1, 13 - s, 8 + 2 * s, 2, 2, 2, 48, 48, false);
  fx_bone(m, "spikes", 0, 16, 0);
  for (int s = 0; s < 19; s++) fx_box(m, -0.5f + (s % 3 - 1) * 3, 16, -7 + s * 0.75f, 1, 1 + (s % 4), 0.7f, 56, 0, false);
  fx_frame(m, 1);
  m->mats[0].kind = ANIM_MAT_ALPHATEST;
}

/* The posed frame as OBJ, through the job layer's exporter (what `mobrender export` writes). */
static bool export_frame(const anim_frame *const *f, int frame, const char *path, mr_diags *d) {
  frm_frame fr = {0};
  bool ok = frm_frame_build(&fr, f, 1, frame, 1) && job_export_obj(&fr, path, d);
  frm_frame_fini(&fr);
  return ok;
}

static void pose(fx_mob *m, int frame) {
  for (int b = 3; b <= 6; b++) fx_bone_rot_x(m, b, 25.0f * sinf(frame * 0.4f + b));
  fx_bone_rot_x(m, 1, 5.0f * sinf(frame * 0.3f));
}

int main(int argc, char **argv) {
  int threads = argc > 1 ? atoi(argv[1]) : 2;
  bool quick = argc > 3 && strcmp(argv[3], "quick") == 0;   /* for profiling: 480×270, no crowd */
  bool single = argc > 3 && strcmp(argv[3], "single") == 0; /* (d): one 1080p frame, nothing else */
  if (argc > 3 && strcmp(argv[3], "quicksingle") == 0) quick = single = true; /* profiling: one 480×270 frame */
  bool export_only = argc > 3 && strcmp(argv[3], "export") == 0;
  if (export_only) single = true;
  mr_diags d;
  mr_diags_init(&d);
  fx_mob *m = calloc(1, sizeof *m);
  build_mob(m);
  if (single && getenv("BENCH_WHITE") && atoi(getenv("BENCH_WHITE"))) { /* (e): the tutorial's white Kd 1 */
    fx_solid_texture(&m->tex[0], 64, 64, 1, 1, 1, 1);
    fx_frame(m, 1);
    m->mats[0].kind = ANIM_MAT_OPAQUE;
  }
  int boxes = m->model.n_cubes;
  rt_options o;
  rt_options_defaults(&o);
  o.width = quick ? 480 : 1920, o.height = quick ? 270 : 1080, o.spp = 16, o.threads = threads;
  const char *size = single ? getenv("BENCH_SIZE") : NULL;
  if (size && sscanf(size, "%dx%d", &o.width, &o.height) != 2) return 2;
  if (argc > 4 && strcmp(argv[4], "noground") == 0) o.ground = false; /* (d): the tutorial has no ground */
  if (single && argc > 5) o.spp = atoi(argv[5]);
  if (single && getenv("BENCH_NOISE")) o.noise = (float)atof(getenv("BENCH_NOISE"));
  if (single && getenv("BENCH_SEED")) o.seed = (unsigned)atoi(getenv("BENCH_SEED"));
  if (single && getenv("BENCH_DEPTH")) o.max_depth = atoi(getenv("BENCH_DEPTH")); /* A/B: direct light alone (1) */
  /* (e): a uniform sky of 0.9 and the default key sun (rt_light.c's defaults[1]) */
  scn_light uni[2];
  memset(uni, 0, sizeof uni);
  uni[0].kind = SCN_LIGHT_ENV, uni[0].env_map = "", uni[0].intensity = 0.9f;
  uni[0].color[0] = uni[0].color[1] = uni[0].color[2] = 1;
  uni[1].kind = SCN_LIGHT_SUN, uni[1].intensity = 2.2f, uni[1].angle_deg = 9.0f;
  uni[1].color[0] = 1.0f, uni[1].color[1] = 0.96f, uni[1].color[2] = 0.9f;
  {
    float az = -25.0f * (3.14159265f / 180.0f), el = 52.0f * (3.14159265f / 180.0f);
    uni[1].direction[0] = sinf(az) * cosf(el), uni[1].direction[1] = sinf(el), uni[1].direction[2] = cosf(az) * cosf(el);
  }
  const char *lights = single ? getenv("BENCH_LIGHTS") : NULL;
  bool sky_only = lights && strcmp(lights, "sky") == 0;
  bool uniform = lights && (strcmp(lights, "uniform") == 0 || sky_only);
  if (uniform && getenv("BENCH_LIGHT_SCALE")) {
    float k = (float)atof(getenv("BENCH_LIGHT_SCALE"));
    if (!(k > 0)) return 2;
    uni[0].intensity *= k, uni[1].intensity *= k;
  }
  /* camera misses see the 0.9 sky, as the tutorial's do; BENCH_BG=0 keeps them transparent (Cycles' film) */
  if (uniform && !(getenv("BENCH_BG") && strcmp(getenv("BENCH_BG"), "0") == 0)) o.background_visible = true;
  rt_renderer *r = rt_renderer_create(&o, uniform ? uni : NULL, uniform ? (sky_only ? 1 : 2) : 0, &d);
  if (!r) return 1;
  const char *env_out = single ? getenv("BENCH_ENV_OUT") : NULL;
  if (env_out && r->n_lights > 0 && r->lights[0].kind == SCN_LIGHT_ENV) {
    static const char *const ch[] = {"R", "G", "B"};
    const rt_env *e = &r->lights[0].env;
    img_layer L = {.name = "", .nchannels = 3, .channel_names = ch, .data = e->rgb, .full_float = true};
    img_meta meta = {.software = "bench_render"};
    char err[256];
    if (!img_write(env_out, e->w, e->h, &L, 1, &meta, "zip", err, sizeof err)) {
      fprintf(stderr, "bench_render: %s\n", err);
      return 1;
    }
  }
  rt_film film;
  rt_film_init(&film, o.width, o.height, 0);
  const anim_frame *fr = &m->frame;
  scn_camera cd;
  memset(&cd, 0, sizeof cd);
  cd.auto_frame = true, cd.margin = 0.08f, cd.fov_deg = 30, cd.elevation_deg = 20, cd.azimuth_deg = 35;
  /* (c) single mob: rebuild every frame, 3 frames, report the mean share */
  double build = 0, render = 0;
  uint64_t rays = 0;
  rt_camera cam;
  int nf = single ? 1 : 3;
  for (int f = 0; f < nf; f++) {
    pose(m, f);
    rt_renderer_begin_frame(r, &fr, 1, f, &d);
    float lo[3], hi[3];
    rt_renderer_bounds(r, lo, hi);
    rt_camera_setup(&cd, f, lo, hi, (float)o.width / (float)o.height, &cam);
    if (export_only) {
      printf("camera: --vp %.4f %.4f %.4f --vi %.4f %.4f %.4f --fov %.1f\n", cam.eye[0], cam.eye[1], cam.eye[2],
             (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2, cam.fov_deg);
      bool ok = argc > 2 && argv[2][0] && export_frame(&fr, f, argv[2], &d);
      rt_renderer_destroy(r);
      return ok ? 0 : 1;
    }
    rt_renderer_render(r, &cam, &film, &d);
    const rt_stats *s = rt_renderer_stats(r);
    build += s->build_seconds, render += s->render_seconds;
    rays += s->camera_rays + s->bounce_rays + s->shadow_rays;
  }
  double pt_rate = rays / render;
  if (single) {
    const rt_stats *s = rt_renderer_stats(r);
    printf("single frame: %d quads, build %.3f ms, render %.3f s, %.1f M rays (camera %.1f M, bounce %.1f M, shadow %.1f M), "
           "%.1f spp per sampled pixel\n", s->n_quads, build * 1e3, render, rays * 1e-6, s->camera_rays * 1e-6,
           s->bounce_rays * 1e-6, s->shadow_rays * 1e-6, s->pixels ? (double)s->samples / (double)s->pixels : 0.0);
    if (getenv("BENCH_REPLAY") && atoi(getenv("BENCH_REPLAY"))) {
      /* replayed rays: mobrender's own rays of this frame (recorded in a second render),
       * through the same BVH and filter functions, one at a time and in 16-wide packets */
      double best = render;
      uint64_t nr = rays;
      for (int k = 0; k < 2; k++) { /* the best of three renders: the machine is shared */
        rt_renderer_render(r, &cam, &film, &d);
        const rt_stats *s2 = rt_renderer_stats(r);
        if (s2->render_seconds < best) best = s2->render_seconds;
      }
      if (!rt_renderer_record_rays(r, true)) return 1;
      rt_renderer_render(r, &cam, &film, &d);
      unsigned all = RT_REPLAY_CAMERA | RT_REPLAY_BOUNCE | RT_REPLAY_SHADOW;
      uint64_t n1 = 0, n2 = 0, nc = 0;
      double single_rate = 0, packet_rate = 0, cam1 = 0, cam16 = 0, inc1 = 0, inc16 = 0;
      for (int k = 0; k < 2; k++) { /* best of two each */
        single_rate = fmax(single_rate, rt_renderer_bench_replay(r, false, all, &n1));
        packet_rate = fmax(packet_rate, rt_renderer_bench_replay(r, true, all, &n2));
        cam1 = fmax(cam1, rt_renderer_bench_replay(r, false, RT_REPLAY_CAMERA, &nc));
        cam16 = fmax(cam16, rt_renderer_bench_replay(r, true, RT_REPLAY_CAMERA, &nc));
        inc1 = fmax(inc1, rt_renderer_bench_replay(r, false, RT_REPLAY_BOUNCE | RT_REPLAY_SHADOW, NULL));
        inc16 = fmax(inc16, rt_renderer_bench_replay(r, true, RT_REPLAY_BOUNCE | RT_REPLAY_SHADOW, NULL));
      }
      rt_renderer_record_rays(r, false);
      double ours = (double)nr / best;
      printf("replay: %.2f M rays recorded (of %.2f M cast; camera %.2f M); mobrender %.2f Mrays/s (render %.3f s); "
             "bare Embree on the same rays: one at a time %.2f Mrays/s (mobrender/that = %.2f), 16-wide packets %.2f "
             "(%.2f); camera rays alone %.2f one at a time, %.2f in packets (packets/single %.2f); bounce+shadow rays "
             "%.2f one at a time, %.2f in packets\n",
             n1 * 1e-6, nr * 1e-6, nc * 1e-6, ours * 1e-6, best, single_rate * 1e-6, ours / single_rate,
             packet_rate * 1e-6, ours / packet_rate, cam1 * 1e-6, cam16 * 1e-6, cam16 / cam1, inc1 * 1e-6,
             inc16 * 1e-6);
      (void)n2;
    }
    const char *exr = getenv("BENCH_EXR");
    if (exr && getenv("BENCH_TUT_BG")) { /* (e): the tutorial's image of this film */
      float bg = (float)atof(getenv("BENCH_TUT_BG"));
      for (size_t i = 0; i < (size_t)o.width * (size_t)o.height; i++) {
        float *px = &film.rgba[4 * i];
        for (int c = 0; c < 3; c++) {
          float x = px[c] + (1.0f - px[3]) * bg;
          px[c] = floorf(255.01f * fminf(fmaxf(x, 0.0f), 1.0f)) / 255.0f;
        }
        px[3] = 1;
      }
    }
    if (exr && !rt_film_write(&film, exr, 0, 0, o.spp, o.seed, NULL, "path", &d)) return 1;
    return 0;
  }
  if (argc > 2 && argv[2][0]) export_frame(&fr, nf - 1, argv[2], &d);
  /* (a) bare Embree with the same BVH, camera and ray mix */
  double bare = rt_renderer_bench_bare(r, &cam, &d);
  double bare2 = rt_renderer_bench_bare(r, &cam, &d); /* best of two: the machine is shared */
  if (bare2 > bare) bare = bare2;
  printf("mob: %d boxes, %d quads\n", boxes, rt_renderer_stats(r)->n_quads);
  {
    float lo[3], hi[3];
    rt_renderer_bounds(r, lo, hi);
    printf("camera: --vp %.4f %.4f %.4f --vi %.4f %.4f %.4f --fov %.1f\n", cam.eye[0], cam.eye[1], cam.eye[2],
           (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2, cam.fov_deg);
  }
  printf("single_1080p_16spp: build_ms=%.3f render_s=%.3f share_pct=%.4f\n", build / nf * 1e3, render / nf,
         100.0 * build / (build + render));
  printf("rays: path_tracer=%.3f Mrays/s bare_embree=%.3f Mrays/s ratio=%.3f (rays per frame %.1f M)\n",
         pt_rate * 1e-6, bare * 1e-6, bare > 0 ? pt_rate / bare : 0, rays / (double)nf * 1e-6);
  rt_renderer_destroy(r);
  rt_film_fini(&film);

  if (quick) return 0;
  /* (c) crowd: 1000 mobs on a 40 × 25 grid, each posed differently, refit vs rebuild */
  int n = 1000;
  fx_mob *crowd = calloc((size_t)n, sizeof *crowd);
  const anim_frame **cf = calloc((size_t)n, sizeof *cf);
  for (int i = 0; i < n; i++) {
    build_mob(&crowd[i]);
    fx_place(&crowd[i], (i % 40) * 1.6f - 32, 0, (i / 40) * 1.8f - 22, (float)(i * 37 % 360));
    cf[i] = &crowd[i].frame;
  }
  for (int pass = 0; pass < 2; pass++) {
    rt_options_defaults(&o);
    o.width = 1920, o.height = 1080, o.spp = 4, o.threads = threads, o.refit = pass == 1;
    r = rt_renderer_create(&o, NULL, 0, &d);
    rt_film_init(&film, o.width, o.height, 0);
    build = render = 0;
    double first = 0;
    for (int f = 0; f < 3; f++) {
      for (int i = 0; i < n; i++) pose(&crowd[i], f + i);
      rt_renderer_begin_frame(r, cf, n, f, &d);
      float lo[3], hi[3];
      rt_renderer_bounds(r, lo, hi);
      rt_camera_setup(&cd, f, lo, hi, 16.0f / 9.0f, &cam);
      double t0 = now_s();
      rt_renderer_render(r, &cam, &film, &d);
      (void)t0;
      const rt_stats *s = rt_renderer_stats(r);
      if (f == 0) first = s->build_seconds;
      else build += s->build_seconds, render += s->render_seconds;
    }
    printf("crowd_1000_1080p_4spp_%s: first_build_ms=%.1f build_ms=%.1f render_s=%.3f share_pct=%.2f quads=%d\n",
           pass ? "refit" : "rebuild", first * 1e3, build / 2 * 1e3, render / 2, 100.0 * build / (build + render),
           rt_renderer_stats(r)->n_quads);
    rt_renderer_destroy(r);
    rt_film_fini(&film);
  }
  for (int i = 0; i < n; i++) fx_free(&crowd[i]);
  free(crowd);
  free(cf);
  fx_free(m);
  free(m);
  if (d.n_errors) {
    for (int i = 0; i < d.count; i++) fprintf(stderr, "error: %s\n", d.items[i].message);
    return 1;
  }
  mr_diags_fini(&d);
  return 0;
}
