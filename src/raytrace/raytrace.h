/* raytrace — turns posed frames (src/frame/) into images: posed quads → Embree BVH (rebuilt
 * or refit per frame) → path tracer or noise-free looks → float film + AOVs → EXR/PNG through
 * img.h. Never evaluates Molang or animations; never prints. */
#ifndef MR_RAYTRACE_H
#define MR_RAYTRACE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "anim.h"
#include "camera.h"
#include "diag.h"
#include "frame.h"
#include "scenefile.h"

/* The version rt_film_write stamps into images ("mobrender " MR_RT_VERSION as Software); the job's
 * other image writers (view transforms) stamp the same. CMake defines it as the project's version
 * (PROJECT_VERSION); the fallback is for builds outside CMake. */
#ifndef MR_RT_VERSION
#define MR_RT_VERSION "0.2.0"
#endif

/* Diagnostic codes of this module (5xxx). */
enum {
  RT_E_EMBREE = 5001,        /* an Embree error (device, build, out of memory) */
  RT_E_OPTIONS = 5002,       /* impossible options: size, spp, depth, threads */
  RT_E_ENV_MAP = 5003,       /* the environment map could not be read */
  RT_E_OUTPUT = 5004,        /* an image or export file could not be written */
  RT_W_NONFINITE = 5005,     /* non-finite samples were zeroed (count in the message) */
  /* 5006 (frame lists) and 5008 (output patterns) are img_seq.h's */
  RT_W_EMPTY = 5007,         /* nothing visible to render or frame */
  RT_W_ISA = 5009            /* MR_RT_ISA asks for render kernels this CPU or build cannot run */
};

/* Looks. */
typedef enum rt_look {
  RT_LOOK_PATH = 0,          /* path tracing: NEE + MIS, the marketing look */
  RT_LOOK_GAME               /* noise-free: fixed directional face shading, one ray per pixel */
} rt_look;

/* AOV bits (extra EXR layers). */
enum {
  RT_AOV_ALBEDO = 1 << 0,    /* "albedo": RGB base colour after tint/overlay, first hit */
  RT_AOV_NORMAL = 1 << 1,    /* "normal": world shading normal, XYZ in −1..1, 0 on background */
  RT_AOV_DEPTH = 1 << 2,     /* "depth": Z = distance along the camera axis in blocks, 0 = background */
  RT_AOV_ID = 1 << 3,        /* "id": object = entity index + 1, bone, cube, face = index + 1 (0 = none) */
  RT_AOV_ALPHA = 1 << 4      /* "alpha": A (coverage) of the main image as its own layer */
};

/* Everything the renderer needs that is not per frame. rt_options_defaults fills it. */
typedef struct rt_options {
  int width, height;         /* pixels, 1..16384 each; default 512×512 */
  int spp;                   /* samples per pixel, ≥ 1 (path look); default 64 */
  int max_depth;             /* path vertices after the camera, ≥ 1; default 6 */
  int rr_depth;              /* Russian roulette from this bounce on; default 3 (before the third bounce ray) */
  float clamp;               /* firefly clamp on a sample's indirect radiance (0 = off) */
  rt_look look;
  unsigned seed;             /* sampling seed; default 0 */
  int threads;               /* 0 = all cores */
  unsigned aovs;             /* RT_AOV_* bits computed into the film */
  float filter_radius;       /* tent filter radius in pixels, sampled by importance; default 1 */
  float exposure;            /* stops, applied to RGB of the film */
  bool ground;               /* a ground plane at the feet of the lowest entity; default true */
  bool shadow_catcher;       /* ground transparent except for shadows; default true */
  float ground_albedo[3];    /* default 0.8 grey */
  bool background_visible;   /* camera rays that miss see the environment, alpha stays 0 */
  bool refit;                /* refit entity BVHs whose topology is unchanged instead of rebuilding.
                              * Faster for big crowds, but which of two coincident faces wins then
                              * depends on history, so frame N alone may differ from frame N of a
                              * sequence: off by default (rebuilds are deterministic) */
  /* Called from worker threads under the renderer's lock after each tile; may be NULL. */
  void (*progress)(void *user, int tiles_done, int tiles_total);
  void *progress_user;
  /* Adaptive sampling (path look): 0 = off (every pixel takes spp samples, the default). > 0: a
   * pixel stops after a check at which its estimated relative error is below `noise`; spp is
   * the maximum. The schedule is fixed: passes of RT_ADAPT_PASS samples alternate between two
   * half accumulators, a check after every second pass (from 2·RT_ADAPT_PASS samples on). The
   * decision uses the pixel's own samples only, so any thread count and frame split give the
   * same bytes. 0..1. */
  float noise;
} rt_options;

/* Adaptive sampling's pass (samples; an aligned block of 8 indices of the Sobol sequence is a
 * (0,3,2)-net in every dimension pair, so each half is stratified over the whole pixel). */
#define RT_ADAPT_PASS 8

void rt_options_defaults(rt_options *o);
/* Copies the render-settings block of a scene file into options (size, spp, depth, look,
 * seed, clamp, ground, shadow catcher, exposure). */
void rt_options_from_scene(rt_options *o, const scn_render_settings *s);

/* A resolved camera (src/scene/camera.h); the renderer derives tan_half_. */
typedef scn_view rt_camera;
static inline void rt_camera_setup(const scn_camera *desc, int frame, const float bmin[3], const float bmax[3],
                                   float aspect, rt_camera *out) {
  scn_camera_setup(desc, frame, bmin, bmax, aspect, out);
}
static inline void rt_camera_rotation(const scn_camera *desc, int frame, float rot[2]) {
  scn_camera_rotation(desc, frame, rot);
}

#define RT_ID_CHANNELS 5 /* object, bone, cube, face, item (issue 14: 0 = the entity, k + 1 = equipment slot k) */

/* The float film a frame renders into. RGBA is premultiplied linear (alpha = coverage). */
typedef struct rt_film {
  int width, height;
  unsigned aovs;
  float *rgba;               /* 4 per pixel */
  float *albedo, *normal;    /* 3 per pixel or NULL */
  float *depth;              /* 1 per pixel or NULL */
  float *id;                 /* RT_ID_CHANNELS per pixel (object, bone, cube, face, item) or NULL */
  bool zeroed;               /* every value is 0 (fresh from rt_film_init): empty pixels need no
                              * writes, so their never-touched pages cost nothing */
} rt_film;

bool rt_film_init(rt_film *f, int width, int height, unsigned aovs);
void rt_film_fini(rt_film *f);

/* Counters of the last rendered frame. */
typedef struct rt_stats {
  uint64_t camera_rays, bounce_rays, shadow_rays;
  uint64_t nonfinite;        /* samples zeroed */
  int n_quads, n_entities;
  bool refit;                /* every entity BVH of this frame was refit, not rebuilt */
  double build_seconds;      /* mesh + BVH of this frame */
  double render_seconds;
  uint64_t samples;          /* path samples taken over all traced pixels (adaptive: fewer than spp each) */
  uint64_t pixels;           /* pixels that took path samples (the rest were skipped as empty) */
} rt_stats;

typedef struct rt_renderer rt_renderer;

/* Creates the Embree device, the static scene parts (ground, rect lights) and the lights
 * (n_lights == 0: the default studio sky + soft key sun). Environment maps are read through
 * img_read here; an env light with env_map NULL is the studio sky scaled by color·intensity,
 * with env_map "" a uniform environment of color·intensity. Returns NULL after pushing errors (RT_E_OPTIONS, RT_E_ENV_MAP, RT_E_EMBREE). */
rt_renderer *rt_renderer_create(const rt_options *opts, const scn_light *lights, int n_lights, mr_diags *diags);
void rt_renderer_destroy(rt_renderer *r);

/* Commits the posed frame to the BVH (refit when an entity's topology is unchanged since the
 * last frame). The frame (its quads, anim frames and textures) is borrowed until the next
 * begin/end. Returns false after pushing errors. rt_renderer_bounds gives its world bounds
 * (false if empty). */
bool rt_renderer_commit(rt_renderer *r, const frm_frame *frame, mr_diags *diags);
/* Convenience for callers that hold anim frames only (tests, benchmarks): poses them into the
 * renderer's own frm_frame (frm_frame_build) and commits that. */
bool rt_renderer_begin_frame(rt_renderer *r, const anim_frame *const *entities, int n_entities, int frame,
                             mr_diags *diags);
bool rt_renderer_bounds(const rt_renderer *r, float min[3], float max[3]);
/* Moves the ground plane (when there is one) to height y (blocks; created at y = 0, the feet).
 * Takes effect with the next commit. */
void rt_renderer_set_ground(rt_renderer *r, float y);

/* Renders the committed frame into `film` (sized to the options). Bit-identical for any
 * thread count: every sample's random numbers depend only on (seed, frame, pixel, sample
 * index, dimension). Non-finite samples are zeroed, counted, and reported as one warning. */
bool rt_renderer_render(rt_renderer *r, const rt_camera *cam, rt_film *film, mr_diags *diags);
const rt_stats *rt_renderer_stats(const rt_renderer *r);

/* Benchmark support: casts `n_rays` rays of the same mix the last render used (camera,
 * bounce and shadow rays re-generated from the same camera and random sequence, without
 * shading) through the same BVH, with the same threads. Returns rays per second. */
double rt_renderer_bench_bare(rt_renderer *r, const rt_camera *cam, mr_diags *diags);

/* Benchmark support: with on, the renders that follow record every ray they cast (origin,
 * direction, interval, seed, kind; 40 bytes a ray, per render thread) until it is turned off
 * or the renderer destroyed; turning it on drops what was recorded. False if out of memory. */
bool rt_renderer_record_rays(rt_renderer *r, bool on);
/* Replays the recorded rays of kinds kind_mask (bit RT_REPLAY_CAMERA, _BOUNCE, _SHADOW) through
 * the same BVH and filter functions with the same threads (each replays one render thread's
 * rays in their order): one at a time (rtcIntersect1 / rtcOccluded1), or with packet set, in
 * 16-wide packets of consecutive rays of one kind (rtcIntersect16 / rtcOccluded16). Returns rays
 * per second of wall time; *n_rays: how many. 0 when nothing was recorded. */
enum { RT_REPLAY_CAMERA = 1, RT_REPLAY_BOUNCE = 2, RT_REPLAY_SHADOW = 4 };
double rt_renderer_bench_replay(rt_renderer *r, bool packet, unsigned kind_mask, uint64_t *n_rays);

/* ---- output ------------------------------------------------------------------------- */

/* Writes the film: .exr = half RGBA + AOV layers (float depth/id) + metadata; .png = 8-bit
 * sRGB, straight alpha. Atomic (img_write renames). False after pushing RT_E_OUTPUT. */
bool rt_film_write(const rt_film *f, const char *path, int frame, float time, int spp, unsigned seed,
                   const char *scene_hash, const char *look, mr_diags *diags);

#endif
