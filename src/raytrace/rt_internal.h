/* rt_internal — data shared by the raytrace files: posed quads, per-entity Embree slots,
 * lights, the sampler and small vector helpers. Not a public header. */
#ifndef MR_RT_INTERNAL_H
#define MR_RT_INTERNAL_H

#include <embree3/rtcore.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>

#include "frame.h"
#include "raytrace.h"
#include "rt_fastmath.h"
#include "vec3.h"


#define RT_PI 3.14159265358979323846f
#define RT_INV_PI 0.31830988618379067154f

/* fmaxf/fminf semantics (a NaN operand yields the other one), inlined: without -ffast-math
 * GCC calls libm for each, and these sit on hot paths. The NaN test is a branch that is
 * always predicted; the comparison itself compiles to maxss/minss, not a branch. */
static inline float rt_maxf(float a, float b) { return b != b ? a : a > b ? a : b; }
static inline float rt_minf(float a, float b) { return b != b ? a : a < b ? a : b; }

/* ---- vectors: core/vec3.h, plus ---- */
static inline float v3_maxc(v3 a) { return rt_maxf(a.x, rt_maxf(a.y, a.z)); }
/* An orthonormal basis around n (Duff et al. 2017). */
static inline void v3_basis(v3 n, v3 *t, v3 *b) {
  float s = copysignf(1.0f, n.z), a = -1.0f / (s + n.z), c = n.x * n.y * a;
  *t = v3_make(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
  *b = v3_make(c, s + n.y * n.y * a, -n.y);
}

/* Directions from a 2D sample u ∈ [0, 1)² around a unit axis n: (sinθ, cosθ) given, φ = 2π·u1;
 * uniform in the cone cosθ ≥ cos_max (pdf 1 / 2π(1 − cos_max)); cosine-weighted (pdf cosθ/π).
 * u1 ≥ 0 is a sample, so φ needs no reduction (rt_sincos_turn's u − floor(u) is u itself). */
static inline v3 rt_dir_basis(v3 n, v3 t, v3 b, float st, float ct, float u1) { /* (t, b, n) given */
  float sp, cp;
  rt_sincos_quarter(u1 * 4.0f, &sp, &cp);
  return v3_add(v3_add(v3_scale(t, st * cp), v3_scale(b, st * sp)), v3_scale(n, ct));
}
static inline v3 rt_dir_frame(v3 n, float st, float ct, float u1) {
  v3 t, b;
  v3_basis(n, &t, &b);
  return rt_dir_basis(n, t, b, st, ct, u1);
}
static inline v3 rt_dir_cone_basis(v3 axis, v3 t, v3 b, float cos_max, const float u[2]) {
  float ct = 1.0f - u[0] * (1.0f - cos_max);
  return rt_dir_basis(axis, t, b, sqrtf(rt_maxf(0.0f, 1.0f - ct * ct)), ct, u[1]);
}
static inline v3 rt_dir_cone(v3 axis, float cos_max, const float u[2]) {
  v3 t, b;
  v3_basis(axis, &t, &b);
  return rt_dir_cone_basis(axis, t, b, cos_max, u);
}
static inline v3 rt_dir_cosine(v3 n, const float u[2]) {
  return rt_dir_frame(n, sqrtf(u[0]), sqrtf(rt_maxf(0.0f, 1.0f - u[0])), u[1]);
}

/* ---- sampler: Owen-scrambled Sobol (0,2)-sequence per dimension pair (Burley 2020) ---- */
/* lowbias32 (Chris Wellons): a good 32-bit integer hash */
static inline uint32_t rt_hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
static inline uint32_t rt_hash_combine(uint32_t seed, uint32_t v) {
  return seed ^ (rt_hash(v) + 0x9e3779b9U + (seed << 6) + (seed >> 2));
}
static inline uint32_t rt_reverse_bits(uint32_t x) {
  x = __builtin_bswap32(x);
  x = ((x >> 4) & 0x0F0F0F0FU) | ((x & 0x0F0F0F0FU) << 4);
  x = ((x >> 2) & 0x33333333U) | ((x & 0x33333333U) << 2);
  return ((x >> 1) & 0x55555555U) | ((x & 0x55555555U) << 1);
}
/* Laine–Karras style hash: a nested uniform (Owen) scramble of bit-reversed values. */
static inline uint32_t rt_laine_karras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cU;
  x ^= x * 0xb82f1e52U;
  x ^= x * 0xc7afe638U;
  x ^= x * 0x8d22f6e6U;
  return x;
}
/* Sobol dimension 1 (polynomial x+1: v_k = v_{k-1} ^ (v_{k-1} >> 1)), bit-reversed, so the
 * scramble needs one reversal less: rev(sobol1(i)) = XOR of rev(v_k) over set bits
 * (rt_sobol_table.h, defined in rt_sampler.c). */
extern const uint32_t rt_sobol1_rev_table[4][256];
static inline uint32_t rt_sobol_dim1_rev(uint32_t i) {
  return rt_sobol1_rev_table[0][i & 255] ^ rt_sobol1_rev_table[1][(i >> 8) & 255] ^
         rt_sobol1_rev_table[2][(i >> 16) & 255] ^ rt_sobol1_rev_table[3][i >> 24];
}

/* The scramble seeds of a dimension depend on (seed, frame, pixel, dimension) only, not on
 * the sample index: a pixel computes them once for all its samples (filled lazily, in
 * dimension order, the first time a sample reaches a dimension). Values are the same as
 * without the cache. */
#define RT_DIM_CACHE 40
typedef struct rt_pixel_dims {
  uint32_t pixel_seed;       /* hash of (seed, frame, pixel) */
  uint32_t n;                /* dimensions [0, n) filled */
  uint32_t seeds[RT_DIM_CACHE][3]; /* index shuffle, x and y scrambles of each dimension pair */
} rt_pixel_dims;
typedef struct rt_sampler {
  uint32_t pixel_seed;       /* hash of (seed, frame, pixel) */
  uint32_t index;            /* sample index */
  uint32_t rev_index;        /* bit-reversed index */
  uint32_t dim;              /* next dimension pair */
  rt_pixel_dims *cache;      /* per-pixel seed cache, or NULL */
} rt_sampler;
void rt_sampler_start(rt_sampler *s, uint32_t seed, int frame, int px, int py, uint32_t index);
/* The same sequence as rt_sampler_start, through a pixel's cache (rt_sampler_pixel once per pixel). */
void rt_sampler_pixel(rt_pixel_dims *p, uint32_t seed, int frame, int px, int py);
static inline void rt_sampler_begin(rt_sampler *s, rt_pixel_dims *p, uint32_t index) {
  s->pixel_seed = p->pixel_seed;
  s->index = index;
  s->rev_index = rt_reverse_bits(index);
  s->dim = 0;
  s->cache = p;
}
/* The three scramble seeds of dimension pair `dim` (index shuffle, x, y). */
void rt_dim_seeds(uint32_t pixel_seed, uint32_t dim, uint32_t out[3]);
/* The 2D points at dimension pair d of n samples of one pixel (pixel_seed, its seed cache c or
 * NULL), given their bit-reversed indices rev[0..n): Owen-scrambled Sobol dimensions (0, 1) of
 * each sample's index shuffled per dimension pair, so pairs are decorrelated (Burley 2020).
 * rt_sampler_2d is n = 1; a packet's samples, all at one dimension, take one loop (vectorized). */
static inline __attribute__((always_inline)) void rt_sampler_2d_at(rt_pixel_dims *c, uint32_t pixel_seed, uint32_t d,
                                                                   int n, const uint32_t *rev, float *u0, float *u1) {
  uint32_t local[3];
  const uint32_t *sd = local;
  if (c && d < RT_DIM_CACHE) {
    if (d >= c->n) { /* dimensions are reached in order: d == c->n here */
      rt_dim_seeds(pixel_seed, d, c->seeds[d]);
      c->n = d + 1;
    }
    sd = c->seeds[d];
  } else {
    rt_dim_seeds(pixel_seed, d, local);
  }
  uint32_t s0 = sd[0], s1 = sd[1], s2 = sd[2];
  for (int j = 0; j < n; j++) {
    /* shuffled index i = NUS(index); x = NUS(rev(i)) = rev(LK(i)); y = NUS(sobol1(i)) =
     * rev(LK(rev(sobol1(i)))) — same values as the textbook form, fewer reversals */
    uint32_t i = rt_reverse_bits(rt_laine_karras(rev[j], s0));
    uint32_t x = rt_reverse_bits(rt_laine_karras(i, s1));
    uint32_t y = rt_reverse_bits(rt_laine_karras(rt_sobol_dim1_rev(i), s2));
    /* 24 bits so the float is exactly representable and < 1 */
    u0[j] = (float)(x >> 8) * (1.0f / 16777216.0f);
    u1[j] = (float)(y >> 8) * (1.0f / 16777216.0f);
  }
}
/* The next 2D point of the sample. */
static inline void rt_sampler_2d(rt_sampler *s, float out[2]) {
  rt_sampler_2d_at(s->cache, s->pixel_seed, s->dim++, 1, &s->rev_index, &out[0], &out[1]);
}
float rt_sampler_1d(rt_sampler *s);

/* ---- posed geometry ---- */
enum {
  RT_QF_CULL = 1 << 0,       /* one-sided: rejected when seen from behind (culled materials, planes) */
  RT_QF_FILTER = 1 << 1,     /* needs the filter function (alpha or culling) */
  RT_QF_PLANE = 1 << 2,      /* face of a zero-thickness cube */
  RT_QF_CULL_FRONT = 1 << 3  /* rejected when seen from the front (inverted culling) */
};

typedef struct rt_quad {
  float uv[4][2];            /* corners (a,b) = (0,0),(1,0),(1,1),(0,1), normalised, uv_anim applied */
  int32_t tex_min[2], tex_max[2]; /* texel rectangle of slot 0 (inclusive) for clamping */
  float n[3];                /* world outward normal */
  uint16_t layer;
  int16_t bone;
  int32_t cube;              /* ids of the posed face (frm_quad), for the id AOV */
  uint8_t face;
  uint8_t kind;              /* anim_material_kind */
  uint8_t flags;
} rt_quad;

/* One entity: two Embree quad geometries sharing the vertex and index buffers (quads
 * [0, n_plain) need no filter, the rest do). Slot 0 puts them straight into the top scene
 * (a single mob pays no instance traversal); every other slot has its own scene, instanced
 * into the top scene, so a crowd's rebuild cost stays per entity. */
typedef struct rt_slot {
  RTCScene scene;            /* instanced slots: the entity's scene; slot 0: NULL */
  RTCGeometry geom[2];       /* plain, filtered */
  unsigned geom_id[2];       /* in `scene`, or in the top scene for slot 0 */
  RTCGeometry instance;      /* NULL for slot 0 */
  unsigned inst_id;
  float (*verts)[4];         /* 4 per quad, world blocks */
  uint32_t (*idx)[4];        /* 1 per quad: 4q .. 4q+3 */
  rt_quad *quads;
  int cap;                   /* capacity in quads (grow-only: no malloc per frame) */
  int n_quads, n_plain;
  int built_quads, built_plain; /* topology of the last commit, for refit */
  bool refit_last;           /* the last commit refitted */
  const anim_frame *frame;
  struct rt_renderer *r;
  int index;
} rt_slot;

/* ---- lights ---- */
#define RT_GROUND_HALF 1000.0f
#define RT_ROW_GUIDE 256
typedef struct rt_env {
  int w, h;
  float *rgb;                /* w·h·3, lat-long: u = φ/2π, v = θ/π from +Y */
  float *cdf_rows;           /* h+1 marginal */
  float *cdf_cols;           /* h·(w+1) conditional */
  int *guide_rows;           /* h: first row whose cdf interval can hold u ∈ [k/h, (k+1)/h) */
  int *guide_cols;           /* h·w: the same per row (cut-point method: O(1) expected lookups) */
  float *row_cos;            /* h+1: cosθ of the row boundaries (1 … −1) */
  float *pdf_cells;          /* h·w: solid-angle pdf of each cell (constant inside it) */
  float total;               /* integral weight (for pdf) */
  float rot_deg;
  float rot_c, rot_s;        /* cos, sin of this frame's rotation (rot_deg + the camera's light rotation) */
  double upper_irradiance;   /* ∫ lum(L)·cosθ dω over the upper hemisphere (a ground point's, unoccluded) */
  bool uniform;              /* one radiance everywhere (env_map ""): value, no table lookups */
  bool rows_only;            /* every row one value (studio sky, uniform): a lookup reads the row alone */
  int row_guide[RT_ROW_GUIDE]; /* the row at the top of each of RT_ROW_GUIDE equal cosθ bins (env_row) */
  v3 value;                  /* uniform: that radiance */
  bool cosine;               /* sampled cosine-weighted about the shading normal (pdf cos/π), not by the
                              * table: chosen in env_build_cdf when that gives a diffuse surface less
                              * variance (a uniform or smooth sky such as the studio's; a map with a sun
                              * stays table-sampled) */
  float axis_irr[6];         /* ∫ lum(L)·max(0, n·ω) dω for n = +x, −x, +y, −y, +z, −z of the unrotated
                              * map: light selection's estimate of what the environment gives a point */
} rt_env;

/* Next-event estimation (rt_render.c): up to RT_NEE_ALL lights, every one at every vertex; up to
 * RT_SEL_MAX, one chosen by estimated contribution (light_weights); more, one chosen uniformly. */
#ifndef RT_NEE_ALL
#define RT_NEE_ALL 4
#endif
#define RT_SEL_MAX 16

typedef struct rt_light {
  scn_light_kind kind;
  v3 radiance;               /* colour · intensity (sun: radiance in the cone) */
  v3 dir;                    /* sun: towards the light */
  v3 dir_frame;              /* sun: dir turned by the camera's light rotation (set per render) */
  v3 frame_t, frame_b;       /* sun: v3_basis(dir_frame), for sampling its cone */
  float cos_max;             /* sun cone */
  v3 p, u, v, n;             /* rect: corner, edges, normal */
  float area;
  rt_env env;                /* env */
  unsigned geom_id;          /* rect: geometry in the top scene */
} rt_light;

typedef struct rt_thread_stats {
  uint64_t camera_rays, bounce_rays, shadow_rays, nonfinite;
  uint64_t samples, pixels;  /* path samples taken, pixels sampled */
  char pad[64];
} rt_thread_stats;

struct rt_renderer {
  rt_options o;
  RTCDevice device;
  RTCScene top;
  mr_diags *diags;           /* where the Embree error callback pushes (set per call) */
  pthread_mutex_t diag_lock;
  int embree_errors;
  unsigned ground_id;
  bool has_ground;
  float ground_y;            /* the ground's height (rt_renderer_set_ground; the quad spans ±RT_GROUND_HALF in x, z) */
  rt_light *lights;
  int n_lights;
  rt_slot *slots;
  int n_slots, cap_slots, n_active;
  int *top_map;              /* top-scene geometry id → slot·4 + (0 instance, 1 plain, 2 filtered), or −1 */
  int top_map_n;
  int frame;
  float bmin[3], bmax[3];
  bool has_bounds;
  rt_stats stats;
  int threads;
  struct rt_ray_log *ray_log; /* benchmark: one log per render thread while recording, else NULL */
  bool lockstep_off;         /* tests: paths_packet hands every path to path_run (raytrace.test_lockstep) */
  int isa;                   /* the render kernels: RT_ISA_* (rt_isa_choose at creation; tests may set it) */
  frm_frame own_frame;       /* rt_renderer_begin_frame's posed frame */
};

/* rt_isa.c: the render kernels exist twice, for baseline x86-64 (or any other CPU) and, where
 * the compiler can make it (MR_RT_HAVE_V3), for x86-64-v3 (AVX2, FMA, BMI2: isa/rt_v3.h). Both
 * give the same bytes; v3 is about 10 % faster (docs/rendering.md). rt_isa_choose picks the best this CPU runs, or what
 * MR_RT_ISA says (auto, baseline, x86-64-v3; a warning RT_W_ISA when it cannot be had). */
enum { RT_ISA_BASELINE = 0, RT_ISA_X86_64_V3 = 1 };
bool rt_isa_available(int isa);
const char *rt_isa_name(int isa);
int rt_isa_choose(mr_diags *diags);
#if defined(MR_RT_HAVE_V3) && !defined(RT_ISA_V3)
bool rt_renderer_render_v3(rt_renderer *r, const rt_camera *cam, rt_film *film, mr_diags *diags);
double rt_renderer_bench_bare_v3(rt_renderer *r, const rt_camera *cam, mr_diags *diags);
#endif

/* rt_shade.c: Embree's filter function of the entities' alpha-tested, blended and one-sided quads
 * (every ray kind); rt_scene.c sets the one of the renderer's kernels. */
void rt_quad_filter(const struct RTCFilterFunctionNArguments *args);
#if defined(MR_RT_HAVE_V3) && !defined(RT_ISA_V3)
void rt_quad_filter_v3(const struct RTCFilterFunctionNArguments *args);
#endif

/* rt_scene.c */
void rt_embree_error(void *user, enum RTCError code, const char *str);
/* rt_mesh.c: fills slot quads/verts from an entity's posed quads; false on out-of-memory. */
bool rt_mesh_build(rt_slot *s, const frm_entity *e);
/* rt_light.c */
bool rt_lights_create(rt_renderer *r, const scn_light *lights, int n, mr_diags *diags);
void rt_lights_destroy(rt_renderer *r);
/* Sets the frame's rotation: the map turned by its own rot_deg plus the camera's light
 * rotation (turntables); the functions below use it. */
void rt_env_set_rotation(rt_env *e, float light_rot_deg);
v3 rt_env_eval_cell(const rt_env *e, v3 dir); /* rt_env_eval of a map that is neither uniform nor rows_only */
/* The row of a direction with cosθ = cy: the number of inner row boundaries k (1 … h − 1) with
 * cy ≤ row_cos[k] (θ ≥ πk/h), found from the guide's count at the top of cy's bin. NaN: row 0. */
static inline int rt_env_row(const rt_env *e, float cy) {
  float f = (cy + 1.0f) * (0.5f * RT_ROW_GUIDE);
  int b = f >= 0 ? (f < (float)RT_ROW_GUIDE ? (int)f : RT_ROW_GUIDE - 1) : 0;
  int r = e->row_guide[b];
  while (r + 1 < e->h && cy <= e->row_cos[r + 1]) r++;
  return r;
}

/* The radiance along dir; inline for uniform maps and maps constant along rows (the studio sky:
 * the row alone, from d.y, which the rotation keeps; no trigonometry). rt_env_eval_pdf still finds
 * the cell: the table's pdf differs along a row by rounding. */
static inline v3 rt_env_eval(const rt_env *e, v3 dir) {
  if (e->uniform) return e->value;
  if (!e->rows_only) return rt_env_eval_cell(e, dir);
  const float *c = &e->rgb[(size_t)rt_env_row(e, dir.y) * e->w * 3];
  return v3_make(c[0], c[1], c[2]);
}
float rt_env_pdf(const rt_env *e, v3 dir);
/* rt_env_eval and (pdf != NULL) rt_env_pdf of the same direction, its lat-long position found once. */
v3 rt_env_eval_pdf(const rt_env *e, v3 dir, float *pdf);
v3 rt_env_sample(const rt_env *e, const float u[2], v3 *dir, float *pdf);
/* rt_shade.c: texel fetch of a layer's texture slot (nearest), RGBA linear straight. */
void rt_texel(const scn_texture *t, float u, float v, const int32_t *tmin, const int32_t *tmax, bool clamp_rect,
              float out[4]);
/* Alpha of slot 0 at a hit (for the filter). */
float rt_quad_alpha(const rt_slot *s, const rt_quad *q, float bu, float bv);
/* Texture coordinates at Embree's quad parameters (u, v): p = v0 + u·(v1 − v0) + v·(v3 − v0)
 * on both of the quad's triangles for a parallelogram (every posed cube face). */
void rt_quad_uv(const rt_quad *q, float bu, float bv, float uv[2]);
/* rt_render.c */
/* rt_camera.c: a camera ray through film position (sx, sy) in pixels. */
void rt_camera_ray(const rt_camera *c, int w, int h, float sx, float sy, v3 *o, v3 *d);
/* The rays of n film points (sx[j], sy[j]) at once, as arrays (the same values as rt_camera_ray). */
void rt_camera_rays(const rt_camera *c, int w, int h, int n, const float *sx, const float *sy, float *ox, float *oy,
                    float *oz, float *dx, float *dy, float *dz);
v3 rt_rot_y(v3 d, float deg);

/* Benchmark support (rt_renderer_record_rays): every ray a render casts, as it was cast. */
typedef struct rt_ray_rec {
  float org[3], dir[3], tnear, tfar;
  uint32_t seed; /* the ray id the filters read */
  int32_t kind;  /* RT_RAY_CAMERA, _BOUNCE or _SHADOW */
} rt_ray_rec;
typedef struct rt_ray_log {
  rt_ray_rec *recs;
  size_t n, cap;
  bool full; /* a grow failed: recording stopped there */
} rt_ray_log;

void rt_ray_logs_free(rt_renderer *r); /* rt_render.c; rt_renderer_destroy calls it */

/* Intersection context carrying the per-ray random seed and ray kind for filters. */
enum { RT_RAY_CAMERA = 0, RT_RAY_BOUNCE, RT_RAY_SHADOW, RT_RAY_GAME };
typedef struct rt_ctx {
  struct RTCIntersectContext ctx;
  uint32_t seed;
  int kind;
  const rt_renderer *r;
} rt_ctx;

#endif
