/* rt_render — the integrators and the film: a unidirectional path tracer with next-event
 * estimation and MIS (power heuristic), Russian roulette, firefly clamp and non-finite
 * rejection; the noise-free `game` look and AOV pass; tiles over pthreads, every pixel
 * computed from its own sample sequence so any thread count gives the same bytes. */
#include <assert.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "parallel.h"
#include "rt_shade.h"

#define TILE 16

typedef struct rt_hit {
  int what; /* 0 miss, 1 entity, 2 ground, 3 rect light */
  const rt_slot *slot;
  const rt_quad *quad;
  int qi, light;
  float t, u, v;
} rt_hit;

static void ctx_init(rt_ctx *c, const rt_renderer *r, int kind, uint32_t seed) {
  rtcInitIntersectContext(&c->ctx);
  c->kind = kind;
  c->seed = seed;
  c->r = r;
}

/* Ray recording (benchmarks): the render thread's log, set by worker while r->ray_log is on. */
static _Thread_local rt_ray_log *tl_log __attribute__((tls_model("initial-exec")));

static void log_ray(v3 o, v3 d, float tnear, float tfar, uint32_t seed, int kind) {
  rt_ray_log *L = tl_log;
  if (!L || L->full) return;
  if (L->n == L->cap) {
    size_t cap = L->cap ? L->cap * 2 : 1 << 16;
    rt_ray_rec *nr = realloc(L->recs, cap * sizeof *nr);
    if (!nr) {
      L->full = true;
      return;
    }
    L->recs = nr, L->cap = cap;
  }
  rt_ray_rec *q = &L->recs[L->n++];
  q->org[0] = o.x, q->org[1] = o.y, q->org[2] = o.z, q->dir[0] = d.x, q->dir[1] = d.y, q->dir[2] = d.z;
  q->tnear = tnear, q->tfar = tfar, q->seed = seed, q->kind = kind;
}

/* What a top-scene hit is: an entity quad, the ground or a rect light. */
static void hit_resolve(const rt_renderer *r, unsigned geom, unsigned inst, unsigned prim, float t, float u, float v,
                        rt_hit *h) {
  memset(h, 0, sizeof *h);
  if (geom == RTC_INVALID_GEOMETRY_ID) return;
  h->t = t, h->u = u, h->v = v;
  unsigned top = inst != RTC_INVALID_GEOMETRY_ID ? inst : geom;
  int m = (int)top < r->top_map_n ? r->top_map[top] : -1;
  if (m >= 0) {
    const rt_slot *s = &r->slots[m >> 2];
    bool filtered = (m & 3) == 0 ? geom == s->geom_id[1] : (m & 3) == 2;
    int qi = (int)prim + (filtered ? s->n_plain : 0);
    if (qi >= s->n_quads) return;
    h->what = 1, h->slot = s, h->qi = qi, h->quad = &s->quads[qi];
    return;
  }
  if (geom == r->ground_id) {
    h->what = 2;
    return;
  }
  for (int i = 0; i < r->n_lights; i++)
    if (r->lights[i].kind == SCN_LIGHT_RECT && r->lights[i].geom_id == geom) {
      h->what = 3, h->light = i;
      return;
    }
}

/* The ray's random seed travels in its id: the filter reads it per ray (also in packets). */
static void trace(const rt_renderer *r, rt_ctx *c, v3 o, v3 d, float tnear, rt_hit *h) {
  struct RTCRayHit rh;
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = tnear, rh.ray.tfar = INFINITY, rh.ray.time = 0, rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = c->seed,
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  if (__builtin_expect(r->ray_log != NULL, 0)) log_ray(o, d, tnear, INFINITY, c->seed, c->kind);
  rtcIntersect1(r->top, &c->ctx, &rh);
  hit_resolve(r, rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v, h);
}

static bool occluded(const rt_renderer *r, rt_ctx *c, v3 o, v3 d, float tfar) {
  struct RTCRay ray;
  ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
  ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
  ray.tnear = 0, ray.tfar = tfar, ray.time = 0, ray.mask = 0xFFFFFFFFu, ray.id = c->seed, ray.flags = 0;
  if (__builtin_expect(r->ray_log != NULL, 0)) log_ray(o, d, 0, tfar, c->seed, RT_RAY_SHADOW);
  rtcOccluded1(r->top, &c->ctx, &ray);
  return ray.tfar < 0;
}

static float face_shade(v3 n) {
  /* the game's fixed directional face shading: top 1.0, z sides 0.8, x sides 0.6, bottom 0.5 */
  return n.x * n.x * 0.6f + n.z * n.z * 0.8f + n.y * n.y * (n.y > 0 ? 1.0f : 0.5f);
}

static v3 offset_origin(v3 p, v3 n, v3 d) {
  float eps = 1e-4f * (1.0f + rt_maxf(fabsf(p.x), rt_maxf(fabsf(p.y), fabsf(p.z))));
  return v3_add(p, v3_scale(n, v3_dot(n, d) > 0 ? eps : -eps));
}

/* ---- lights for NEE and MIS ---- */

static float mis(float a, float b) { return a * a / (a * a + b * b); }

/* The solid-angle pdf with which light_sample picks direction d from a point with normal n, for
 * an environment: a uniform or smooth one (env.cosine) is sampled cosine-weighted about n (for a
 * diffuse surface under a uniform sky the unoccluded estimate is then exact, where sampling the
 * whole sphere wastes half its samples below the horizon), any other by its luminance table. */
static float env_pdf_at(const rt_env *e, v3 n, v3 d) {
  if (e->cosine) return rt_maxf(0.0f, v3_dot(n, d)) * RT_INV_PI;
  return rt_env_pdf(e, d);
}

static float lum3(v3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

/* Light selection for next-event estimation: each light's share is an estimate of what it gives
 * the point (p, n) unoccluded — an environment its irradiance from the six axis values (n² weights,
 * the map's rotation undone), a sun its irradiance times the part of its cone above the surface, a
 * rect light its power over distance² at its centre. A light that cannot reach the surface (a sun
 * wholly behind it) gets no samples, so they go to the lights that can. Any estimate is unbiased:
 * the BSDF rays' MIS weights use the same probabilities (a light never chosen leaves weight 1 to
 * the BSDF). Fills w[0..nl) (nl ≤ RT_SEL_MAX) and returns their sum; 0 = nothing to sample. */
static float light_weights(const rt_renderer *r, v3 p, v3 n, float *w) {
  float sum = 0;
  for (int i = 0; i < r->n_lights; i++) {
    const rt_light *L = &r->lights[i];
    float e;
    if (L->kind == SCN_LIGHT_ENV) {
      const rt_env *en = &L->env;
      float x = en->rot_c * n.x - en->rot_s * n.z, z = en->rot_s * n.x + en->rot_c * n.z; /* rt_rot_y(n, −rot) */
      e = x * x * en->axis_irr[x > 0 ? 0 : 1] + n.y * n.y * en->axis_irr[n.y > 0 ? 2 : 3] +
          z * z * en->axis_irr[z > 0 ? 4 : 5];
    } else if (L->kind == SCN_LIGHT_SUN) {
      float sin_a = sqrtf(rt_maxf(0.0f, 1.0f - L->cos_max * L->cos_max));
      float c = rt_minf(1.0f, v3_dot(n, L->dir_frame) + sin_a);
      e = c > 0 ? lum3(L->radiance) * 2.0f * RT_PI * (1.0f - L->cos_max) * c : 0;
    } else {
      v3 dc = v3_sub(v3_add(L->p, v3_scale(v3_add(L->u, L->v), 0.5f)), p);
      float d2 = v3_dot(dc, dc), d = sqrtf(d2);
      float cp = d > 0 ? v3_dot(n, dc) / d : 1, cl = d > 0 ? -v3_dot(L->n, dc) / d : 1;
      /* the centre's cosines, softened: a large light near the point's plane still gets samples */
      e = lum3(L->radiance) * L->area * (rt_maxf(cp, 0) + 0.1f) * (rt_maxf(cl, 0) + 0.1f) / (d2 + L->area);
    }
    w[i] = isfinite(e) && e > 0 ? e : 0;
    sum += w[i];
  }
  return sum;
}

/* The probability with which next-event estimation samples light li at a vertex, given that
 * vertex's light_weights w and their sum (read only for 5–16 lights: sel_by_weight): every light
 * up to RT_NEE_ALL, by weight up to RT_SEL_MAX, uniform beyond. The one rule the choice in
 * path_sample and the MIS weights of escaped rays and rect-light hits share. */
static bool sel_by_weight(int nl) { return nl > RT_NEE_ALL && nl <= RT_SEL_MAX; }
static float sel_prob(int nl, int li, const float *w, float sum) {
  if (nl <= RT_NEE_ALL) return 1.0f;
  if (nl > RT_SEL_MAX) return 1.0f / (float)nl;
  return sum > 0 ? w[li] / sum : 0;
}

/* sel_prob of light li at (p, n). */
static float light_sel(const rt_renderer *r, int li, v3 p, v3 n) {
  float w[RT_SEL_MAX], sum = sel_by_weight(r->n_lights) ? light_weights(r, p, n, w) : 0;
  return sel_prob(r->n_lights, li, w, sum);
}

/* The lights whose sampled direction depends on the point through its normal alone (a cosine-
 * sampled environment) or not at all (a sun): paths_packet makes those directions for all of a
 * packet's paths in one loop over the lanes (light_dir), then finishes each (light_finish). */
static bool light_lanes(const rt_light *L) { return (L->kind == SCN_LIGHT_ENV && L->env.cosine) || L->kind == SCN_LIGHT_SUN; }
static inline __attribute__((always_inline)) v3 light_dir(const rt_light *L, v3 n, const float u[2]) {
  if (L->kind == SCN_LIGHT_SUN) return rt_dir_cone_basis(L->dir_frame, L->frame_t, L->frame_b, L->cos_max, u); /* basis made once per frame */
  return rt_dir_cosine(n, u);
}
static inline __attribute__((always_inline)) bool light_finish(const rt_light *L, v3 n, v3 wi, v3 *Le, float *pdf,
                                                               float *dist) {
  *dist = INFINITY;
  if (L->kind == SCN_LIGHT_SUN) {
    *pdf = 1.0f / (2.0f * RT_PI * (1.0f - L->cos_max));
    *Le = L->radiance;
    return true;
  }
  *pdf = rt_maxf(0.0f, v3_dot(n, wi)) * RT_INV_PI;
  *Le = rt_env_eval(&L->env, wi);
  return *pdf > 0;
}

/* Samples light `li` from point p with normal n (the side being lit): direction, radiance,
 * solid-angle pdf (without selection), distance. */
static inline __attribute__((always_inline)) bool light_sample(const rt_renderer *r, int li, v3 p, v3 n,
                                                               const float u[2], v3 *wi, v3 *Le, float *pdf,
                                                               float *dist) {
  const rt_light *L = &r->lights[li];
  if (light_lanes(L)) {
    *wi = light_dir(L, n, u);
    return light_finish(L, n, *wi, Le, pdf, dist);
  }
  if (L->kind == SCN_LIGHT_ENV) {
    *Le = rt_env_sample(&L->env, u, wi, pdf);
    *dist = INFINITY;
    return *pdf > 0;
  }
  v3 q = v3_add(L->p, v3_add(v3_scale(L->u, u[0]), v3_scale(L->v, u[1])));
  v3 dv = v3_sub(q, p);
  float d2 = v3_dot(dv, dv), d = sqrtf(d2);
  if (!(d > 1e-6f)) return false;
  *wi = v3_scale(dv, 1.0f / d);
  float cl = -v3_dot(*wi, L->n);
  if (cl <= 0) return false;
  *pdf = d2 / (L->area * cl);
  *Le = L->radiance;
  *dist = d * (1.0f - 1e-4f);
  return true;
}

/* Radiance of the environment and suns along an escaping ray, MIS-weighted against the
 * BSDF pdf (bsdf_pdf = 0: no weighting, e.g. camera rays); p, n: the point and normal
 * light_sample used at the vertex the ray left (for its light selection and env pdf). */
static v3 escaped(const rt_renderer *r, v3 d, v3 p, v3 n, float bsdf_pdf) {
  v3 L = v3_make(0, 0, 0);
  float w_sel[RT_SEL_MAX], sum = 0;
  if (bsdf_pdf > 0 && sel_by_weight(r->n_lights)) sum = light_weights(r, p, n, w_sel);
  for (int i = 0; i < r->n_lights; i++) {
    const rt_light *l = &r->lights[i];
    float sel = bsdf_pdf > 0 ? sel_prob(r->n_lights, i, w_sel, sum) : 1.0f; /* read only with MIS */
    if (l->kind == SCN_LIGHT_ENV) {
      float pe;
      v3 e = bsdf_pdf > 0 && !l->env.cosine ? rt_env_eval_pdf(&l->env, d, &pe) : rt_env_eval(&l->env, d);
      if (bsdf_pdf > 0 && l->env.cosine) pe = env_pdf_at(&l->env, n, d);
      float w = bsdf_pdf > 0 ? mis(bsdf_pdf, sel * pe) : 1.0f;
      L = v3_add(L, v3_scale(e, w));
    } else if (l->kind == SCN_LIGHT_SUN) {
      v3 axis = l->dir_frame;
      if (v3_dot(d, axis) >= l->cos_max) {
        float pl = sel / (2.0f * RT_PI * (1.0f - l->cos_max));
        float w = bsdf_pdf > 0 ? mis(bsdf_pdf, pl) : 1.0f;
        L = v3_add(L, v3_scale(l->radiance, w));
      }
    }
  }
  return L;
}

typedef struct px_acc {
  double rgb[3], cov;
  double catch_n, catch_u, catch_o;
} px_acc;

static v3 clamp_c(v3 c, float m) {
  if (!(m > 0)) return c; /* no firefly clamp (the default) */
  float x = v3_maxc(c);
  return x > m ? v3_scale(c, m / x) : c;
}

/* Tent-filter offset for u ∈ [0, 1): rad·(√(2u) − 1) below ½, rad·(1 − √(2 − 2u)) above
 * (2 − 2u = 2·(1 − u) exactly there). Branch-free: the half of a random u is unpredictable. */
static float tent(float u, float rad) {
  float lo = u < 0.5f ? u : 1.0f - u;
  float r = rad * (sqrtf(2.0f * lo) - 1.0f);
  return u < 0.5f ? r : -r;
}

typedef struct rt_job {
  rt_renderer *r;
  const rt_camera *cam;
  rt_film *film;
  int tiles_x, tiles_y, n_tiles;
  atomic_int next;
  int done;
  rt_thread_stats *ts;
  atomic_int tid;
  pthread_mutex_t lock;
  bool bare;                 /* benchmark: trace the same ray mix without shading */
  /* shadow catcher by blocked light (catcher_setup): with only suns (caps above the horizon)
   * and environments, the unoccluded irradiance of the ground is one number per frame */
  bool catch_fast;
  float catch_eu;            /* unoccluded irradiance (luminance) of a ground point */
  v3 catch_c;                /* bounding sphere of everything that can cast a shadow */
  float catch_r;
  bool cull;                 /* pixels outside [cx0,cx1]×[cy0,cy1] cannot see anything: skip them */
  float cx0, cx1, cy0, cy1;
  uint8_t *mask;             /* with cull or ground_px: 1 = the pixel's filter footprint may meet a quad (NULL: bounds only) */
  bool ground_px;            /* with a ground: a pixel outside the bounds and mask sees only the ground or
                              * the background, its camera rays are intersected with the ground plane
                              * here instead of by Embree */
} rt_job;

/* Empty-space skipping for camera rays: with no rect lights, a camera ray that misses the
 * projected bounds of the posed geometry (and, finer, every quad's projected rectangle) can only
 * meet the ground or escape. With no ground and an invisible background such pixels are exactly
 * 0 without tracing (cull); with a ground, their camera rays meet the ground plane, intersected
 * here (ground_px: most pixels of a turntable frame). Conservative: off when a corner lies behind
 * the camera. */
static void screen_bounds(rt_job *J) {
  const rt_renderer *r = J->r;
  const rt_camera *c = J->cam;
  J->cull = false, J->ground_px = false;
  if (!r->has_bounds || (!r->has_ground && r->o.background_visible)) return;
  for (int i = 0; i < r->n_lights; i++)
    if (r->lights[i].kind == SCN_LIGHT_RECT) return;
  float W = (float)r->o.width, H = (float)r->o.height, aspect = W / H;
  v3 E = v3_from(c->eye), F = v3_from(c->forward), R = v3_from(c->right), U = v3_from(c->up);
  float t = c->tan_half_ > 0 ? c->tan_half_ : tanf(c->fov_deg * 0.5f * (RT_PI / 180.0f));
  float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
  for (int k = 0; k < 8; k++) {
    v3 q = v3_make(k & 1 ? r->bmax[0] : r->bmin[0], k & 2 ? r->bmax[1] : r->bmin[1], k & 4 ? r->bmax[2] : r->bmin[2]);
    v3 rel = v3_sub(q, E);
    float z = v3_dot(rel, F), x, y;
    if (c->kind == SCN_CAM_ORTHOGRAPHIC) {
      float hh = c->ortho_height * 0.5f;
      x = v3_dot(rel, R) / (hh * aspect), y = v3_dot(rel, U) / hh;
    } else {
      if (z <= 1e-3f) return;
      x = v3_dot(rel, R) / (z * t * aspect), y = v3_dot(rel, U) / (z * t);
    }
    float sx = (x + 1.0f) * 0.5f * W, sy = (1.0f - y) * 0.5f * H;
    x0 = rt_minf(x0, sx), x1 = rt_maxf(x1, sx), y0 = rt_minf(y0, sy), y1 = rt_maxf(y1, sy);
  }
  float m = r->o.filter_radius + 2.0f; /* filter footprint + rounding slack, in pixels */
  J->cx0 = x0 - m, J->cx1 = x1 + m, J->cy0 = y0 - m, J->cy1 = y1 + m;
  if (r->has_ground) J->ground_px = true;
  else J->cull = true;
  /* finer: the union of each quad's projected rectangle (a quad is convex and, with every
   * corner in front of the camera, projects inside the rectangle of its projected corners).
   * A camera ray through an unmarked pixel's footprint meets no quad, so the pixel is 0 */
  int w = r->o.width, h = r->o.height;
  uint8_t *mask = calloc((size_t)w * h, 1);
  if (!mask) return;
  for (int si = 0; si < r->n_slots; si++) {
    const rt_slot *sl = &r->slots[si];
    if (si >= r->n_active) break;
    for (int qi = 0; qi < sl->n_quads; qi++) {
      float qx0 = 1e30f, qx1 = -1e30f, qy0 = 1e30f, qy1 = -1e30f;
      for (int k = 0; k < 4; k++) {
        const float *pv = sl->verts[qi * 4 + k];
        v3 rel = v3_sub(v3_make(pv[0], pv[1], pv[2]), E);
        float z = v3_dot(rel, F), x, y;
        if (c->kind == SCN_CAM_ORTHOGRAPHIC) {
          float hh = c->ortho_height * 0.5f;
          x = v3_dot(rel, R) / (hh * aspect), y = v3_dot(rel, U) / hh;
        } else {
          if (z <= 1e-3f) { /* a corner behind the camera: keep the bounds test only */
            free(mask);
            return;
          }
          x = v3_dot(rel, R) / (z * t * aspect), y = v3_dot(rel, U) / (z * t);
        }
        float sx = (x + 1.0f) * 0.5f * W, sy = (1.0f - y) * 0.5f * H;
        qx0 = rt_minf(qx0, sx), qx1 = rt_maxf(qx1, sx), qy0 = rt_minf(qy0, sy), qy1 = rt_maxf(qy1, sy);
      }
      /* pixel x is kept when [x, x+1] meets [qx0 - m, qx1 + m] */
      float fx0 = floorf(qx0 - m) - 1.0f, fx1 = ceilf(qx1 + m), fy0 = floorf(qy0 - m) - 1.0f, fy1 = ceilf(qy1 + m);
      if (!(fx1 >= 0 && fy1 >= 0 && fx0 < (float)w && fy0 < (float)h)) continue;
      int ix0 = fx0 < 0 ? 0 : (int)fx0, iy0 = fy0 < 0 ? 0 : (int)fy0;
      int ix1 = fx1 >= (float)(w - 1) ? w - 1 : (int)fx1, iy1 = fy1 >= (float)(h - 1) ? h - 1 : (int)fy1;
      for (int y = iy0; y <= iy1; y++) memset(&mask[(size_t)y * w + ix0], 1, (size_t)(ix1 - ix0 + 1));
    }
  }
  J->mask = mask;
}

/* True when pixel (x, y) lies outside what screen_bounds found the posed quads may cover. */
static bool px_outside(const rt_job *J, int x, int y) {
  return x + 1 < J->cx0 || x > J->cx1 || y + 1 < J->cy0 || y > J->cy1 ||
         (J->mask && !J->mask[(size_t)y * J->r->o.width + x]);
}

/* A ray that can meet nothing but the ground (rt_job.ground_px): the ground quad (y = ground_y,
 * |x|, |z| ≤ RT_GROUND_HALF, two-sided) intersected directly, as Embree would. */
static void ground_hit(const rt_renderer *r, v3 org, v3 dir, rt_hit *h) {
  memset(h, 0, sizeof *h);
  float t = (r->ground_y - org.y) / dir.y;
  if (!(t > 0) || !(t < INFINITY)) return; /* parallel, behind, NaN: a miss */
  float hx = org.x + t * dir.x, hz = org.z + t * dir.z;
  if (!(fabsf(hx) <= RT_GROUND_HALF && fabsf(hz) <= RT_GROUND_HALF)) return;
  h->what = 2, h->t = t;
}

/* The shadow catcher's fast form. The ground's unoccluded irradiance E_u is the same at every
 * ground point when every light is distant (environments: their upper-hemisphere integral,
 * unchanged by turning about Y; suns: L·Ω·cosθ·(1 + cos α)/2 for a cap above the horizon), so
 * only the blocked part needs samples, and only toward what can block: suns in their cone,
 * environments in the cone of the shadow casters' bounding sphere (the cosine hemisphere when
 * the point is inside it). alpha = E_blocked / E_u, unbiased, and exactly 0 wherever no sample
 * is blocked — as the ratio form gives, with no environment importance sampling. Off (the
 * ratio form is used) with rect lights, a sun cap crossing the horizon, or nothing to block. */
static void catcher_setup(rt_job *J) {
  const rt_renderer *r = J->r;
  J->catch_fast = false;
  if (!r->has_ground || !r->o.shadow_catcher || !r->has_bounds) return;
  double eu = 0;
  for (int i = 0; i < r->n_lights; i++) {
    const rt_light *l = &r->lights[i];
    if (l->kind == SCN_LIGHT_ENV) {
      eu += l->env.upper_irradiance;
    } else if (l->kind == SCN_LIGHT_SUN) {
      float sin_a = sqrtf(rt_maxf(0.0f, 1.0f - l->cos_max * l->cos_max));
      if (!(l->dir_frame.y > sin_a)) return;
      float omega = 2.0f * RT_PI * (1.0f - l->cos_max);
      eu += (double)lum3(l->radiance) * omega * l->dir_frame.y * (1.0 + l->cos_max) * 0.5;
    } else {
      return;
    }
  }
  if (!(eu > 0) || !isfinite(eu)) return;
  v3 lo = v3_from(r->bmin), hi = v3_from(r->bmax);
  J->catch_c = v3_scale(v3_add(lo, hi), 0.5f);
  J->catch_r = 0.5f * v3_len(v3_sub(hi, lo)) * 1.0001f + 1e-4f;
  J->catch_eu = (float)eu;
  J->catch_fast = true;
}

/* True when no direction of sun l's cone from ground point p comes near the casters' bounding
 * sphere: the angle between the sun and the sphere's centre exceeds the cone's half-angle plus
 * the sphere's angular radius (with a margin for rounding and the ray's origin offset). Most ground
 * pixels of a frame are such points: their sun shadow ray is skipped, with the same result. */
static bool sun_misses_casters(const rt_job *J, const rt_light *l, v3 p) {
  v3 dc = v3_sub(J->catch_c, p);
  float d2 = v3_dot(dc, dc), rr = J->catch_r * J->catch_r;
  if (!(d2 > 1.0001f * rr)) return false; /* inside the sphere (or NaN): every direction may be blocked */
  float d = sqrtf(d2), sin_s = J->catch_r / d, cos_s = sqrtf(rt_maxf(0.0f, 1.0f - sin_s * sin_s));
  float sin_m = sqrtf(rt_maxf(0.0f, 1.0f - l->cos_max * l->cos_max));
  float ca = v3_dot(l->dir_frame, dc) / d;            /* cos of the angle between the sun and the centre */
  float thr = l->cos_max * cos_s - sin_m * sin_s;     /* cos(cone half-angle + sphere's angular radius) */
  return ca < thr - 1e-4f;
}

static inline bool catcher_inside(const rt_job *J, v3 p) { /* p inside the casters' bounding sphere */
  v3 dc = v3_sub(J->catch_c, p);
  return v3_dot(dc, dc) <= J->catch_r * J->catch_r;
}
/* An environment's sample from a point outside the sphere: uniform in the sphere's cone. */
static inline __attribute__((always_inline)) void catcher_env_cone(const rt_job *J, v3 p, const float u[2], v3 *wi,
                                                                   float *w) {
  v3 dc = v3_sub(J->catch_c, p);
  float d2 = v3_dot(dc, dc), rr = J->catch_r * J->catch_r;
  float d = sqrtf(d2), cos_a = sqrtf(rt_maxf(0.0f, 1.0f - rr / d2));
  *wi = rt_dir_cone(v3_scale(dc, 1.0f / d), cos_a, u);
  *w = wi->y * 2.0f * RT_PI * (1.0f - cos_a); /* cos / pdf */
}
/* A sun's sample weight along wi (in its cone): radiance · cos / pdf. */
static inline float catcher_sun_w(const rt_light *l, v3 wi) {
  v3 Le;
  float pl, dist;
  light_finish(l, v3_make(0, 1, 0), wi, &Le, &pl, &dist);
  return lum3(Le) * wi.y / pl;
}
static inline bool catcher_ok(v3 wi, float w) { return wi.y > 0 && w > 0 && isfinite(w); } /* below the horizon: not in E_u */

/* The catcher's sample of light li (point u) from ground point p: the direction wi and its weight
 * w (cos / pdf, a sun's radiance included; an environment's radiance is read only where the ray
 * turns out blocked: catcher_blocked_w); false when the sample cannot be blocked (a sun whose
 * cone misses the casters) or lies below the horizon. */
static bool catcher_dir(const rt_job *J, int li, const float u[2], v3 p, v3 *wi, float *w) {
  const rt_renderer *r = J->r;
  const rt_light *l = &r->lights[li];
  if (l->kind == SCN_LIGHT_SUN) {
    if (sun_misses_casters(J, l, p)) return false; /* no ray of its cone can be blocked: exactly 0 */
    *wi = light_dir(l, v3_make(0, 1, 0), u);
    *w = catcher_sun_w(l, *wi);
  } else if (catcher_inside(J, p)) { /* inside the sphere: cosine-weighted hemisphere */
    *wi = rt_dir_cosine(v3_make(0, 1, 0), u);
    *w = RT_PI; /* cos / pdf */
  } else {
    catcher_env_cone(J, p, u, wi, w);
  }
  return catcher_ok(*wi, *w);
}

/* The catcher's samples per light: environments twice. */
static int catcher_reps(const rt_light *l) { return l->kind == SCN_LIGHT_ENV ? 2 : 1; }

/* What a blocked catcher sample of light li along wi takes from the ground's light. */
static double catcher_blocked_w(const rt_renderer *r, int li, v3 wi, float w) {
  const rt_light *l = &r->lights[li];
  if (l->kind == SCN_LIGHT_ENV) w *= lum3(rt_env_eval(&l->env, wi));
  return (double)w / catcher_reps(l);
}

static void catcher_blocked(const rt_job *J, rt_thread_stats *st, rt_sampler *s, uint32_t si, v3 p, px_acc *acc) {
  const rt_renderer *r = J->r;
  const v3 up = v3_make(0, 1, 0);
  double blocked = 0;
  rt_ctx c;
  for (int li = 0; li < r->n_lights; li++) {
    int reps = catcher_reps(&r->lights[li]);
    for (int k = 0; k < reps; k++) {
      float u[2];
      rt_sampler_2d(s, u);
      v3 wi;
      float w;
      if (!catcher_dir(J, li, u, p, &wi, &w)) continue;
      ctx_init(&c, r, RT_RAY_SHADOW, rt_hash_combine(s->pixel_seed ^ si, 0x5bd1e995u + (uint32_t)(li * 4 + k)));
      st->shadow_rays++;
      if (occluded(r, &c, offset_origin(p, up, wi), wi, INFINITY)) blocked += catcher_blocked_w(r, li, wi, w);
    }
  }
  acc->catch_u += J->catch_eu;
  acc->catch_o += J->catch_eu - blocked;
}

/* A camera sample's start: its sampler (past the film dimension) and camera ray. */
typedef struct cam_sample {
  rt_sampler s;
  v3 org, dir;
} cam_sample;

/* The camera rays of up to RT_PACKET samples of one pixel, traced as one Embree packet: they
 * start at one eye and pass through one pixel's filter footprint, so the packet traverses
 * the BVH almost as cheaply as one ray. */
#define RT_PACKET 16
static void camera_packet(const rt_job *J, rt_thread_stats *st, rt_pixel_dims *pd, int px, int py, uint32_t s0,
                          int n, cam_sample *cs, rt_hit *hits) {
  const rt_renderer *r = J->r;
  _Alignas(64) int valid[RT_PACKET];
  struct RTCRayHit16 rh;
  /* every lane's sampler begun, its film sample (dimension 0) and tent offset, each in one loop, the
   * rays in one (rt_camera_rays: vectorized), straight into the packet */
  float sx[RT_PACKET], sy[RT_PACKET], u0[RT_PACKET], u1[RT_PACKET];
  uint32_t rev[RT_PACKET];
  for (int j = 0; j < n; j++) {
    rt_sampler_begin(&cs[j].s, pd, s0 + (uint32_t)j);
    rev[j] = cs[j].s.rev_index;
    cs[j].s.dim = 1;
  }
  rt_sampler_2d_at(pd, pd->pixel_seed, 0, n, rev, u0, u1);
  float rad = r->o.filter_radius, cx = px + 0.5f, cy = py + 0.5f;
  for (int j = 0; j < n; j++) sx[j] = cx + tent(u0[j], rad), sy[j] = cy + tent(u1[j], rad);
  rt_camera_rays(J->cam, r->o.width, r->o.height, n, sx, sy, rh.ray.org_x, rh.ray.org_y, rh.ray.org_z, rh.ray.dir_x,
                 rh.ray.dir_y, rh.ray.dir_z);
  if (J->ground_px && px_outside(J, px, py)) { /* only the ground or the background: no packet */
    for (int j = 0; j < n; j++) {
      cs[j].org = v3_make(rh.ray.org_x[j], rh.ray.org_y[j], rh.ray.org_z[j]);
      cs[j].dir = v3_make(rh.ray.dir_x[j], rh.ray.dir_y[j], rh.ray.dir_z[j]);
      ground_hit(r, cs[j].org, cs[j].dir, &hits[j]);
    }
    return;
  }
  for (int j = 0; j < RT_PACKET; j++) {
    valid[j] = 0;
    if (j >= n) { /* an inactive lane still holds a well-formed ray: on AVX2 and SSE4.2 Embree splits
                   * the packet and its debug check tripped on the garbage there (the build aborted) */
      rh.ray.org_x[j] = rh.ray.org_y[j] = rh.ray.org_z[j] = 0, rh.ray.dir_x[j] = rh.ray.dir_z[j] = 0;
      rh.ray.dir_y[j] = 1, rh.ray.tnear[j] = 0, rh.ray.tfar[j] = -1.0f, rh.ray.time[j] = 0;
      rh.ray.mask[j] = 0, rh.ray.id[j] = 0, rh.ray.flags[j] = 0;
      rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      continue;
    }
    uint32_t si = s0 + (uint32_t)j;
    valid[j] = -1;
    cs[j].org = v3_make(rh.ray.org_x[j], rh.ray.org_y[j], rh.ray.org_z[j]);
    cs[j].dir = v3_make(rh.ray.dir_x[j], rh.ray.dir_y[j], rh.ray.dir_z[j]);
    rh.ray.tnear[j] = 0, rh.ray.tfar[j] = INFINITY, rh.ray.time[j] = 0, rh.ray.mask[j] = 0xFFFFFFFFu;
    rh.ray.id[j] = rt_hash_combine(cs[j].s.pixel_seed ^ si, 0u), rh.ray.flags[j] = 0;
    rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
  }
  rt_ctx c;
  ctx_init(&c, r, RT_RAY_CAMERA, 0);
  if (__builtin_expect(r->ray_log != NULL, 0))
    for (int j = 0; j < n; j++) log_ray(cs[j].org, cs[j].dir, 0, INFINITY, rh.ray.id[j], RT_RAY_CAMERA);
  rtcIntersect16(valid, r->top, &c.ctx, &rh);
  for (int j = 0; j < n; j++)
    hit_resolve(r, rh.hit.geomID[j], rh.hit.instID[0][j], rh.hit.primID[j], rh.ray.tfar[j], rh.hit.u[j], rh.hit.v[j],
                &hits[j]);
  st->camera_rays += (uint64_t)n;
}

/* A path between two vertices: what path_run needs to go on from the ray (org, dir) at `depth`
 * (paths_packet hands its paths over after their first vertex this way). */
typedef struct path_st {
  rt_sampler s;
  v3 org, dir, L, beta;
  v3 prev_n, prev_p; /* the vertex the ray left (escaped's MIS) */
  float cov, prev_pdf;
  int depth;
} path_st;

static void path_init(path_st *ps, const cam_sample *cs) {
  ps->s = cs->s;
  ps->org = cs->org, ps->dir = cs->dir;
  ps->L = v3_make(0, 0, 0), ps->beta = v3_make(1, 1, 1);
  ps->prev_n = v3_make(0, 1, 0), ps->prev_p = v3_make(0, 0, 0);
  ps->cov = 0, ps->prev_pdf = 0;
  ps->depth = 0;
}

/* A finished path's radiance and coverage into the pixel's sums. */
static void path_finish(rt_thread_stats *st, v3 L, float cov, px_acc *acc) {
  if (!(isfinite(L.x) && isfinite(L.y) && isfinite(L.z))) {
    st->nonfinite++;
    L = v3_make(0, 0, 0);
  }
  acc->rgb[0] += L.x, acc->rgb[1] += L.y, acc->rgb[2] += L.z;
  acc->cov += cov;
}

/* Light li's next-event sample at vertex p of sample si (shading normal n on the side of wo, path
 * throughput beta, selection probability sel), given the light's sample (direction wi, radiance Le,
 * pdf pl, distance dist: light_sample): false when it adds nothing, else the shadow ray (org, wi,
 * dist, seed) and what it adds when that ray is unoccluded (clamped beyond the first vertex). */
static inline __attribute__((always_inline)) bool nee_from(const rt_renderer *r, int li, float sel,
                                                           uint32_t sample_seed, int depth, const rt_surface *sf,
                                                           v3 p, v3 n, v3 wo, v3 beta, v3 wi, v3 Le, float pl,
                                                           v3 *org, uint32_t *seed, v3 *contrib) {
  float pb;
  v3 f = rt_bsdf_eval(sf, n, wo, wi, &pb);
  if (!(v3_maxc(f) > 0)) return false;
  *org = offset_origin(p, n, wi);
  *seed = rt_hash_combine(sample_seed, 0x10000u + (uint32_t)depth + ((uint32_t)li << 12));
  float w = mis(sel * pl, pb);
  *contrib = clamp_c(v3_scale(v3_mul(v3_mul(beta, f), Le), w / (sel * pl)), depth >= 1 ? r->o.clamp : 0);
  return true;
}

/* The same from the light's sample point lu. */
static inline __attribute__((always_inline)) bool nee_light(const rt_renderer *r, int li, float sel,
                                                            const float lu[2], uint32_t sample_seed, int depth,
                                                            const rt_surface *sf, v3 p, v3 n, v3 wo, v3 beta,
                                                            v3 *org, v3 *wi, float *dist, uint32_t *seed,
                                                            v3 *contrib) {
  v3 Le;
  float pl;
  if (!light_sample(r, li, p, n, lu, wi, &Le, &pl, dist)) return false;
  return nee_from(r, li, sel, sample_seed, depth, sf, p, n, wo, beta, *wi, Le, pl, org, seed, contrib);
}

/* Russian roulette after a bounce (a hash of the sample and depth): false when the path ends,
 * else the throughput scaled by 1 / survival. */
static inline __attribute__((always_inline)) bool roulette(const rt_options *o, const rt_sampler *s, uint32_t si,
                                                           int depth, v3 *beta) {
  if (depth + 1 >= o->rr_depth) { /* survival √(throughput), as Cycles: the throughput itself (pbrt)
                                     * ended paths off a 0.5-albedo mob half the time, and their
                                     * sky light was a large share of the noise */
    float q = rt_maxf(0.05f, 1.0f - sqrtf(v3_maxc(*beta)));
    uint32_t hr = rt_hash(rt_hash_combine(s->pixel_seed ^ si, 0x7a3d0000u + (uint32_t)depth));
    if ((float)(hr >> 8) * (1.0f / 16777216.0f) < q) return false;
    *beta = v3_scale(*beta, 1.0f / (1.0f - q));
  }
  return true;
}

/* The BSDF direction at vertex p (its first coordinate also picks the lobe), then Russian
 * roulette: the next ray (org, dir), the throughput and that direction's pdf updated; false
 * when the path ends here. */
static inline __attribute__((always_inline)) bool vertex_bounce(const rt_options *o, rt_sampler *s, uint32_t si,
                                                                int depth, const rt_surface *sf, v3 p, v3 n, v3 wo,
                                                                v3 *beta, v3 *org, v3 *dir, float *pdf) {
  float bu[2];
  rt_sampler_2d(s, bu);
  v3 wi, wgt;
  if (!rt_bsdf_sample(sf, n, wo, bu, &wi, &wgt, pdf)) return false;
  *beta = v3_mul(*beta, wgt);
  *org = offset_origin(p, n, wi);
  *dir = wi;
  return roulette(o, s, si, depth, beta);
}

/* A path from state ps to its end: `first` is what the ray (ps->org, ps->dir) hits — the camera
 * ray's hit at depth 0, a bounce ray's after paths_packet. */
static void path_run(rt_job *J, rt_thread_stats *st, const path_st *ps, uint32_t si, const rt_hit *first,
                     px_acc *acc) {
  const rt_renderer *r = J->r;
  const rt_options *o = &r->o;
  rt_sampler s = ps->s;
  v3 org = ps->org, dir = ps->dir;
  v3 L = ps->L, beta = ps->beta;
  float cov = ps->cov, prev_pdf = ps->prev_pdf, tnear = 0;
  v3 prev_n = ps->prev_n, prev_p = ps->prev_p;
  int nl = r->n_lights;
  rt_ctx c;
  /* primary: still on the camera ray (additive layers let it through without a bounce), so a
   * hit gives coverage, a miss shows the background, the ground is the shadow catcher */
  bool primary = ps->depth == 0, use_first = true;
  int passes = 0; /* additive layers crossed: they use no path depth */
  for (int depth = ps->depth;; depth++) {
    rt_hit h;
    if (use_first) {
      h = *first;
      use_first = false;
    } else {
      ctx_init(&c, r, RT_RAY_BOUNCE, rt_hash_combine(s.pixel_seed ^ si, (uint32_t)depth + 0x100u * (uint32_t)passes));
      trace(r, &c, org, dir, tnear, &h);
      st->bounce_rays++;
    }
    tnear = 0;
    if (h.what == 0) {
      if (primary) {
        if (o->background_visible) L = escaped(r, dir, prev_p, prev_n, 0);
      } else {
        L = v3_add(L, clamp_c(v3_mul(beta, escaped(r, dir, prev_p, prev_n, prev_pdf)), o->clamp));
      }
      break;
    }
    v3 p = v3_add(org, v3_scale(dir, h.t));
    if (h.what == 3) {
      const rt_light *l = &r->lights[h.light];
      if (v3_dot(dir, l->n) < 0) {
        float w = 1.0f;
        if (!primary && prev_pdf > 0) {
          float cl = -v3_dot(dir, l->n);
          w = mis(prev_pdf, light_sel(r, h.light, prev_p, prev_n) * h.t * h.t / (l->area * cl));
        }
        L = v3_add(L, v3_mul(beta, v3_scale(l->radiance, w)));
      }
      if (primary) cov = 1;
      break;
    }
    rt_surface sf;
    v3 n;
    if (h.what == 2) {
      memset(&sf, 0, sizeof sf);
      sf.albedo = v3_from(o->ground_albedo);
      n = v3_make(0, 1, 0);
      if (primary && o->shadow_catcher) {
        if (nl == 0) break;
        acc->catch_n += 1;
        if (J->catch_fast) {
          catcher_blocked(J, st, &s, si, p, acc);
          break;
        }
        /* shadow catcher: alpha = 1 − (lit / unoccluded) of the ground, colour black. Every
         * light is sampled (environments twice): the ratio is noisy when lights are picked at
         * random, and this term covers most pixels of a typical frame */
        for (int li = 0; li < nl; li++) {
          int reps = catcher_reps(&r->lights[li]);
          for (int k = 0; k < reps; k++) {
            float lu[2];
            rt_sampler_2d(&s, lu);
            v3 wi, Le;
            float pl, dist;
            if (!light_sample(r, li, p, n, lu, &wi, &Le, &pl, &dist) || wi.y <= 0) continue;
            float un = lum3(Le) * wi.y / (pl * (float)reps);
            if (!isfinite(un)) continue;
            ctx_init(&c, r, RT_RAY_SHADOW, rt_hash_combine(s.pixel_seed ^ si, 0x5bd1e995u + (uint32_t)(li * 4 + k)));
            st->shadow_rays++;
            acc->catch_u += un;
            if (!occluded(r, &c, offset_origin(p, n, wi), wi, dist)) acc->catch_o += un;
          }
        }
        break;
      }
    } else {
      rt_surface_eval(h.slot, h.quad, h.u, h.v, &sf);
      n = sf.n;
      if (sf.additive) { /* adds its light and lets the ray through, at the same depth */
        L = v3_add(L, primary ? v3_mul(beta, sf.emission) : clamp_c(v3_mul(beta, sf.emission), o->clamp));
        org = p;
        tnear = 1e-4f;
        if (++passes > 16) break;
        depth--;
        continue;
      }
      if (primary) cov = 1;
      L = v3_add(L, primary ? v3_mul(beta, sf.emission) : clamp_c(v3_mul(beta, sf.emission), o->clamp));
      if (sf.unlit) break;
    }
    if (h.what == 2 && primary) cov = 1;
    primary = false;
    v3 wo = v3_scale(dir, -1.0f);
    if (v3_dot(n, wo) < 0) n = v3_scale(n, -1.0f);
    if (depth + 1 > o->max_depth) break;
    if (v3_maxc(sf.albedo) <= 0 && !sf.pbr) break;
    /* next-event estimation. Up to RT_NEE_ALL lights (the default studio's sky and sun, most
     * scenes): every light, one shadow ray each (a sun picked at random half the time was the
     * largest noise term on lit faces). More: one light, chosen by light_weights (uniformly
     * beyond RT_SEL_MAX), its first coordinate picking the light (the fraction left over is
     * again uniform). Then the BSDF direction (its first coordinate also picks the lobe);
     * Russian roulette uses a hash */
    float lu[2];
    rt_sampler_2d(&s, lu);
    int li = -1, l_end = -1;
    bool every = nl <= RT_NEE_ALL;
    float w_sel[RT_SEL_MAX], sum = sel_by_weight(nl) ? light_weights(r, p, n, w_sel) : 0;
    if (every) {
      li = 0, l_end = nl;
    } else if (nl > RT_SEL_MAX) {
      float t = lu[0] * (float)nl;
      li = (int)t;
      if (li >= nl) li = nl - 1;
      lu[0] = t - (float)li;
      l_end = li + 1;
    } else if (sum > 0) {
      float t = lu[0] * sum, acc_w = 0;
      li = nl - 1;
      for (int k = 0; k < nl; k++) {
        if (w_sel[k] > 0 && t < acc_w + w_sel[k]) {
          li = k;
          break;
        }
        acc_w += w_sel[k];
      }
      while (li > 0 && !(w_sel[li] > 0)) li--; /* rounding at the top end */
      lu[0] = rt_maxf(0.0f, (t - acc_w) / w_sel[li]);
      l_end = li + 1;
    }
    float sel = li >= 0 ? sel_prob(nl, li, w_sel, sum) : 0; /* the same for each light when every */
    for (; li >= 0 && li < l_end; li++) {
      if (every && li > 0) rt_sampler_2d(&s, lu); /* every light: a pair each */
      if (lu[0] > 0.99999994f) lu[0] = 0.99999994f;
      v3 so, wi, contrib;
      float dist;
      uint32_t seed;
      if (!nee_light(r, li, sel, lu, s.pixel_seed ^ si, depth, &sf, p, n, wo, beta, &so, &wi, &dist, &seed, &contrib))
        continue;
      ctx_init(&c, r, RT_RAY_SHADOW, seed);
      st->shadow_rays++;
      if (!occluded(r, &c, so, wi, dist)) L = v3_add(L, contrib);
    }
    /* continue the path by BSDF sampling */
    if (!vertex_bounce(o, &s, si, depth, &sf, p, n, wo, &beta, &org, &dir, &prev_pdf)) break;
    prev_n = n, prev_p = p;
  }
  path_finish(st, L, cov, acc);
}

/* One path from its camera sample and the camera ray's hit. */
static void path_sample(rt_job *J, rt_thread_stats *st, cam_sample *cs, uint32_t si, const rt_hit *first,
                        px_acc *acc) {
  path_st ps;
  path_init(&ps, cs);
  path_run(J, st, &ps, si, first, acc);
}

/* An inactive lane of a 16-wide packet: a well-formed ray all the same (camera_packet). */
static void lane_off(struct RTCRay16 *ry, int j) {
  ry->org_x[j] = ry->org_y[j] = ry->org_z[j] = 0, ry->dir_x[j] = ry->dir_z[j] = 0, ry->dir_y[j] = 1;
  ry->tnear[j] = 0, ry->tfar[j] = -1.0f, ry->time[j] = 0, ry->mask[j] = 0, ry->id[j] = 0, ry->flags[j] = 0;
}
static void lane_set(struct RTCRay16 *ry, int j, v3 o, v3 d, float tfar, uint32_t seed) {
  ry->org_x[j] = o.x, ry->org_y[j] = o.y, ry->org_z[j] = o.z, ry->dir_x[j] = d.x, ry->dir_y[j] = d.y, ry->dir_z[j] = d.z;
  ry->tnear[j] = 0, ry->tfar[j] = tfar, ry->time[j] = 0, ry->mask[j] = 0xFFFFFFFFu, ry->id[j] = seed, ry->flags[j] = 0;
}

/* A packet vertex's lanes as structure of arrays (paths_packet): each lane's normal, its sample
 * points (per light, and the BSDF's) and its directions (per light, and the Lambert bounce); rev:
 * every lane's bit-reversed sample index. Idle lanes hold harmless values (normal +y). */
typedef struct lanes {
  float nx[RT_PACKET], ny[RT_PACKET], nz[RT_PACKET];
  float lu0[RT_NEE_ALL][RT_PACKET], lu1[RT_NEE_ALL][RT_PACKET], bu0[RT_PACKET], bu1[RT_PACKET];
  float wx[RT_NEE_ALL][RT_PACKET], wy[RT_NEE_ALL][RT_PACKET], wz[RT_NEE_ALL][RT_PACKET];
  float bx[RT_PACKET], by[RT_PACKET], bz[RT_PACKET];
  uint32_t rev[RT_PACKET];
} lanes;

/* The lanes' directions toward each cosine-sampled sky and sun (light_dir's two cases, each its
 * own loop) and the Lambert bounce directions, from their sample points and normals. */
static inline __attribute__((always_inline)) void lane_dirs(const rt_renderer *r, lanes *V) {
  for (int li = 0; li < r->n_lights; li++) {
    const rt_light *L = &r->lights[li];
    if (!light_lanes(L)) continue;
    if (L->kind == SCN_LIGHT_SUN) {
      v3 ax = L->dir_frame, t = L->frame_t, b = L->frame_b;
      float cm = L->cos_max;
      for (int j = 0; j < RT_PACKET; j++) {
        const float u[2] = {V->lu0[li][j], V->lu1[li][j]};
        v3 w = rt_dir_cone_basis(ax, t, b, cm, u);
        V->wx[li][j] = w.x, V->wy[li][j] = w.y, V->wz[li][j] = w.z;
      }
    } else {
      for (int j = 0; j < RT_PACKET; j++) {
        const float u[2] = {V->lu0[li][j], V->lu1[li][j]};
        v3 w = rt_dir_cosine(v3_make(V->nx[j], V->ny[j], V->nz[j]), u);
        V->wx[li][j] = w.x, V->wy[li][j] = w.y, V->wz[li][j] = w.z;
      }
    }
  }
  for (int j = 0; j < RT_PACKET; j++) {
    const float u[2] = {V->bu0[j], V->bu1[j]};
    v3 w = rt_dir_cosine(v3_make(V->nx[j], V->ny[j], V->nz[j]), u);
    V->bx[j] = w.x, V->by[j] = w.y, V->bz[j] = w.z;
  }
}

/* The sample points of the lanes with mode[j] == m (j_any one of them; all are at one dimension,
 * as every surface path of a packet is at one depth): every light's, then the BSDF's, in
 * path_run's order, each dimension drawn for all lanes at once; then their directions. */
static inline __attribute__((always_inline)) void lane_points(const rt_renderer *r, path_st *ps, const int *mode,
                                                              int m, int j_any, int n, lanes *V) {
  int nl = r->n_lights;
  const rt_sampler *S = &ps[j_any].s;
  uint32_t d = S->dim;
  for (int k = 0; k <= nl; k++)
    rt_sampler_2d_at(S->cache, S->pixel_seed, d + (uint32_t)k, RT_PACKET, V->rev, k < nl ? V->lu0[k] : V->bu0,
                     k < nl ? V->lu1[k] : V->bu1);
  for (int li = 0; li < nl; li++)
    for (int j = 0; j < RT_PACKET; j++)
      if (V->lu0[li][j] > 0.99999994f) V->lu0[li][j] = 0.99999994f;
  for (int j = 0; j < n; j++)
    if (mode[j] == m) {
      assert(ps[j].s.dim == d);
      ps[j].s.dim = d + (uint32_t)nl + 1;
    }
  lane_dirs(r, V);
}

/* Lane j's vertex where path P, at depth d, met hit h (an entity surface), when it is one the lanes
 * shade, an opaque lit surface (the rest is path_run's): its surface sf, point p and wo, its normal
 * turned toward wo (into V), its emission added (clamped past the camera ray, as path_run). */
static inline __attribute__((always_inline)) bool lane_surface(const rt_renderer *r, const rt_hit *h, int d,
                                                               path_st *P, rt_surface *sf, v3 *p, v3 *wo, lanes *V,
                                                               int j) {
  rt_surface_eval(h->slot, h->quad, h->u, h->v, sf);
  if (sf->additive || sf->unlit || (v3_maxc(sf->albedo) <= 0 && !sf->pbr)) return false;
  *p = v3_add(P->org, v3_scale(P->dir, h->t));
  P->L = v3_add(P->L, clamp_c(v3_mul(P->beta, sf->emission), d >= 1 ? r->o.clamp : 0));
  *wo = v3_scale(P->dir, -1.0f);
  v3 n = sf->n;
  if (v3_dot(n, *wo) < 0) n = v3_scale(n, -1.0f);
  V->nx[j] = n.x, V->ny[j] = n.y, V->nz[j] = n.z;
  return true;
}

/* Lane j's sample of light li: light_finish on its direction from lane_dirs, or light_sample. */
static inline __attribute__((always_inline)) bool lane_light(const rt_renderer *r, int li, const lanes *V, int j, v3 p,
                                                             v3 n, v3 *wi, v3 *Le, float *pl, float *dist) {
  const rt_light *L = &r->lights[li];
  if (light_lanes(L)) {
    *wi = v3_make(V->wx[li][j], V->wy[li][j], V->wz[li][j]);
    return light_finish(L, n, *wi, Le, pl, dist);
  }
  const float lu[2] = {V->lu0[li][j], V->lu1[li][j]};
  return light_sample(r, li, p, n, lu, wi, Le, pl, dist);
}

/* Lane j's BSDF step at depth d (vertex_bounce's, the Lambert direction from lane_dirs), then
 * Russian roulette: P's throughput, next ray and pdf; false when the path ends. */
static inline __attribute__((always_inline)) bool lane_bounce(const rt_options *o, const rt_surface *sf, int j, v3 p,
                                                              v3 n, v3 wo, const lanes *V, path_st *P, uint32_t si,
                                                              int d) {
  v3 wi, wgt;
  bool ok;
  if (!sf->pbr) {
    wi = v3_make(V->bx[j], V->by[j], V->bz[j]);
    ok = rt_lambert_finish(sf, n, wo, wi, &wgt, &P->prev_pdf);
  } else {
    const float bu[2] = {V->bu0[j], V->bu1[j]};
    ok = rt_bsdf_sample(sf, n, wo, bu, &wi, &wgt, &P->prev_pdf);
  }
  if (!ok) return false;
  P->beta = v3_mul(P->beta, wgt);
  P->org = offset_origin(p, n, wi);
  P->dir = wi;
  return roulette(o, &P->s, si, d, &P->beta);
}

/* The paths of one camera packet (n ≤ RT_PACKET samples of one pixel), their first vertex in
 * lockstep: every path whose camera ray met an opaque lit entity surface (most of them) does
 * that vertex's next-event estimation and BSDF sampling exactly as path_run would, and every one
 * that met the shadow catcher its catcher samples as catcher_blocked would; but the shadow rays
 * go to Embree as one packet per light (per light and repetition for the catcher) and the bounce
 * rays as one packet — rays from one pixel's footprint, toward one sun or the casters, traverse
 * the BVH together. Deeper vertices trace their rays one at a time: there the paths of a pixel
 * have scattered, and sparse, incoherent packets cost Embree more than single rays (measured:
 * all vertices in lockstep was 4 % slower); the second vertex, where the bounce met a plain lit
 * surface, is still shaded in lanes here, the rest goes on in path_run. The rest (misses, the ground without a
 * catcher, rect lights, additive or unlit layers, more than RT_NEE_ALL lights) run path_run from
 * the camera hit. At surfaces the work goes in phases over the lanes: the hits' surfaces and every
 * sample point (in path_run's order per path), then the directions toward the cosine-sampled sky
 * and the suns and the Lambert bounce directions for all 16 lanes in one branch-free loop each
 * (vectorized: 8 lanes at a time with the x86-64-v3 kernels, 4 with baseline SSE2; the same
 * operations per lane as the scalar code, so the same bytes), then each path's light samples,
 * MIS weights and rays. Each path's radiance is summed in path_run's order and the paths reach their
 * pixel sums in sample order, so the bytes are those of one path at a time as long as Embree's
 * packet kernels round a hit as its single-ray ones do (they did on every frame compared, with
 * the AVX-512, AVX2 and SSE4.2 kernels: raytrace.test_lockstep checks it against
 * rt_renderer.lockstep_off); and packets are made per pixel, never across threads or tiles, so
 * they do not depend on either. */
static void paths_packet(rt_job *J, rt_thread_stats *st, cam_sample *cs, uint32_t s0, int n, const rt_hit *hits,
                         px_acc *const *accs) {
  const rt_renderer *r = J->r;
  const rt_options *o = &r->o;
  int nl = r->n_lights;
  path_st ps[RT_PACKET];
  int mode[RT_PACKET]; /* 0 path_run from the camera hit, 1 go on from the bounce hit, 2 a surface vertex
                       * in lanes (done unless it bounces), 3 catcher, 4 the second vertex in lanes,
                       * 5 go on from its bounce hit (hits2) */
  _Alignas(64) int sh_valid[2 * RT_NEE_ALL][RT_PACKET], b_valid[RT_PACKET];
  v3 sh_c[RT_NEE_ALL][RT_PACKET];
  float ch_w[2 * RT_NEE_ALL][RT_PACKET];
  struct RTCRay16 sh[2 * RT_NEE_ALL]; /* per light (surfaces), per light and repetition (the catcher) */
  struct RTCRayHit16 bh;
  bool lockstep = nl >= 1 && nl <= RT_NEE_ALL && o->max_depth >= 1 && !r->lockstep_off;
  bool catch_lockstep = nl >= 1 && nl <= RT_NEE_ALL && o->shadow_catcher && J->catch_fast && !r->lockstep_off;
  int n_sh[2 * RT_NEE_ALL] = {0}, n_b = 0, n_slots = RT_NEE_ALL, n_surf = 0, j_surf = 0;
  /* the surface lanes' vertex, structure of arrays for the loops over lanes */
  rt_surface sfs[RT_PACKET];
  v3 vp[RT_PACKET], vwo[RT_PACKET];
  lanes V;
  float cpx[RT_PACKET], cpy[RT_PACKET], cpz[RT_PACKET]; /* the catcher lanes' ground points */
  int n_catch = 0, j_catch = 0;
  for (int j = 0; j < RT_PACKET; j++) V.rev[j] = j < n ? cs[j].s.rev_index : 0;
  for (int j = 0; j < RT_PACKET; j++) {
    mode[j] = 0, b_valid[j] = 0;
    V.nx[j] = 0, V.ny[j] = 1, V.nz[j] = 0; /* idle lanes; lane_points draws every lane's sample points */
    cpx[j] = J->catch_c.x, cpy[j] = J->catch_c.y - 2.0f * J->catch_r - 1.0f, cpz[j] = J->catch_c.z; /* idle: outside */
    for (int q = 0; q < 2 * RT_NEE_ALL; q++) sh_valid[q][j] = 0;
    const rt_hit *h = &hits[j];
    if (j < n && h->what == 2 && catch_lockstep) { /* the shadow catcher's samples (catcher_blocked), below */
      path_st *P = &ps[j];
      path_init(P, &cs[j]);
      v3 p = v3_add(P->org, v3_scale(P->dir, h->t));
      cpx[j] = p.x, cpy[j] = p.y, cpz[j] = p.z;
      mode[j] = 3, n_slots = 2 * RT_NEE_ALL, n_catch++, j_catch = j;
      continue;
    }
    if (!lockstep || j >= n || h->what != 1) continue;
    path_st *P = &ps[j];
    path_init(P, &cs[j]);
    if (!lane_surface(r, h, 0, P, &sfs[j], &vp[j], &vwo[j], &V, j)) continue; /* path_run from the camera hit */
    P->cov = 1;
    mode[j] = 2, n_surf++, j_surf = j;
  }
  if (n_catch) {
    /* the catcher's samples, catcher_blocked's: every light in order, environments twice; every
     * catcher path is at the same dimension, so each is drawn for all lanes at once, and the
     * directions toward an environment's casters or a sun's cone are made in one loop each (the
     * rare point inside the casters' sphere, and a sun whose cone misses them, go by catcher_dir) */
    const rt_sampler *S = &ps[j_catch].s;
    uint32_t d0 = S->dim, m = 0;
    const v3 up = v3_make(0, 1, 0);
    for (int li = 0; li < nl; li++) {
      const rt_light *l = &r->lights[li];
      for (int k = 0; k < catcher_reps(l); k++, m++) {
        int q = 2 * li + k;
        float cu0[RT_PACKET], cu1[RT_PACKET], cwx[RT_PACKET], cwy[RT_PACKET], cwz[RT_PACKET], cw[RT_PACKET];
        rt_sampler_2d_at(S->cache, S->pixel_seed, d0 + m, RT_PACKET, V.rev, cu0, cu1);
        if (l->kind == SCN_LIGHT_ENV) {
          for (int j = 0; j < RT_PACKET; j++) {
            const float u[2] = {cu0[j], cu1[j]};
            v3 w;
            catcher_env_cone(J, v3_make(cpx[j], cpy[j], cpz[j]), u, &w, &cw[j]);
            cwx[j] = w.x, cwy[j] = w.y, cwz[j] = w.z;
          }
        } else if (l->kind == SCN_LIGHT_SUN) {
          v3 ax = l->dir_frame, t = l->frame_t, b = l->frame_b;
          float cm = l->cos_max;
          for (int j = 0; j < RT_PACKET; j++) {
            const float u[2] = {cu0[j], cu1[j]};
            v3 w = rt_dir_cone_basis(ax, t, b, cm, u);
            cwx[j] = w.x, cwy[j] = w.y, cwz[j] = w.z;
          }
        }
        for (int j = 0; j < n; j++) {
          if (mode[j] != 3) continue;
          uint32_t si = s0 + (uint32_t)j;
          v3 p = v3_make(cpx[j], cpy[j], cpz[j]), wi = v3_make(cwx[j], cwy[j], cwz[j]);
          const float u[2] = {cu0[j], cu1[j]};
          bool ok;
          if (l->kind == SCN_LIGHT_ENV && !catcher_inside(J, p)) {
            ch_w[q][j] = cw[j];
            ok = catcher_ok(wi, cw[j]);
          } else if (l->kind == SCN_LIGHT_SUN) {
            ok = !sun_misses_casters(J, l, p); /* catcher_dir's */
            if (ok) {
              ch_w[q][j] = catcher_sun_w(l, wi);
              ok = catcher_ok(wi, ch_w[q][j]);
            }
          } else {
            ok = catcher_dir(J, li, u, p, &wi, &ch_w[q][j]);
          }
          if (!ok) continue;
          uint32_t seed = rt_hash_combine(ps[j].s.pixel_seed ^ si, 0x5bd1e995u + (uint32_t)(li * 4 + k));
          v3 org = offset_origin(p, up, wi);
          lane_set(&sh[q], j, org, wi, INFINITY, seed);
          if (__builtin_expect(r->ray_log != NULL, 0)) log_ray(org, wi, 0, INFINITY, seed, RT_RAY_SHADOW);
          sh_valid[q][j] = -1, n_sh[q]++;
          st->shadow_rays++;
        }
      }
    }
    for (int j = 0; j < n; j++)
      if (mode[j] == 3) {
        assert(ps[j].s.dim == d0);
        ps[j].s.dim = d0 + m;
      }
  }
  /* the sample points of every light (path_run's "every" case) and the BSDF's, each dimension for
   * all lanes at once, then the directions toward the sky and suns and the Lambert bounce directions
   * in one loop each (the compiler vectorizes them; idle lanes compute a harmless direction) */
  if (n_surf) lane_points(r, ps, mode, 2, j_surf, n, &V);
  for (int j = 0; j < n && n_surf; j++) {
    if (mode[j] != 2) continue;
    uint32_t si = s0 + (uint32_t)j;
    path_st *P = &ps[j];
    const rt_surface *sf = &sfs[j];
    v3 p = vp[j], n_ = v3_make(V.nx[j], V.ny[j], V.nz[j]), wo = vwo[j];
    /* next-event estimation toward every light (depth 0: no clamp) */
    for (int li = 0; li < nl; li++) {
      v3 org, wi, Le;
      float pl, dist;
      uint32_t seed;
      if (!lane_light(r, li, &V, j, p, n_, &wi, &Le, &pl, &dist) ||
          !nee_from(r, li, 1.0f, P->s.pixel_seed ^ si, 0, sf, p, n_, wo, P->beta, wi, Le, pl, &org, &seed, &sh_c[li][j]))
        continue;
      lane_set(&sh[li], j, org, wi, dist, seed);
      if (__builtin_expect(r->ray_log != NULL, 0)) log_ray(org, wi, 0, dist, seed, RT_RAY_SHADOW);
      sh_valid[li][j] = -1, n_sh[li]++;
      st->shadow_rays++;
    }
    /* the BSDF direction (vertex_bounce's), Russian roulette, the bounce ray */
    if (!lane_bounce(o, sf, j, p, n_, wo, &V, P, si, 0)) continue;
    P->prev_n = n_, P->prev_p = p;
    mode[j] = 1, P->depth = 1;
    uint32_t seed = rt_hash_combine(P->s.pixel_seed ^ si, 1u);
    lane_set(&bh.ray, j, P->org, P->dir, INFINITY, seed);
    bh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID, bh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    if (__builtin_expect(r->ray_log != NULL, 0)) log_ray(P->org, P->dir, 0, INFINITY, seed, RT_RAY_BOUNCE);
    b_valid[j] = -1, n_b++;
    st->bounce_rays++;
  }
  rt_ctx c;
  for (int li = 0; li < n_slots; li++) {
    if (!n_sh[li]) continue;
    for (int j = 0; j < RT_PACKET; j++)
      if (!sh_valid[li][j]) lane_off(&sh[li], j);
    ctx_init(&c, r, RT_RAY_SHADOW, 0);
    rtcOccluded16(sh_valid[li], r->top, &c.ctx, &sh[li]);
  }
  rt_hit bhits[RT_PACKET];
  if (n_b) {
    for (int j = 0; j < RT_PACKET; j++)
      if (!b_valid[j]) {
        lane_off(&bh.ray, j);
        bh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID, bh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      }
    ctx_init(&c, r, RT_RAY_BOUNCE, 0);
    rtcIntersect16(b_valid, r->top, &c.ctx, &bh);
  }
  /* The first vertex's unoccluded lights, in path_run's order; the bounce hits. A bounce that met
   * a plain lit entity surface (mode 4) has its second vertex done here too, in lanes as the first
   * (the sample points per dimension, the directions per light in one loop each), but its shadow
   * and bounce rays are traced one at a time (scattered rays: packets measured slower there), and
   * the path goes on from its third ray in path_run. */
  int n_v1 = 0, j_v1 = 0;
  for (int j = 0; j < n; j++) {
    if (mode[j] != 1 && mode[j] != 2) continue;
    path_st *P = &ps[j];
    for (int li = 0; li < nl; li++)
      if (sh_valid[li][j] && !(sh[li].tfar[j] < 0)) P->L = v3_add(P->L, sh_c[li][j]);
    if (mode[j] == 2) continue;
    hit_resolve(r, bh.hit.geomID[j], bh.hit.instID[0][j], bh.hit.primID[j], bh.ray.tfar[j], bh.hit.u[j], bh.hit.v[j],
                &bhits[j]);
    const rt_hit *h = &bhits[j];
    if (h->what != 1 || o->max_depth < 2 || !lane_surface(r, h, 1, P, &sfs[j], &vp[j], &vwo[j], &V, j)) continue;
    mode[j] = 4, n_v1++, j_v1 = j;
  }
  rt_hit hits2[RT_PACKET];
  if (n_v1) {
    lane_points(r, ps, mode, 4, j_v1, n, &V);
    for (int j = 0; j < n; j++) {
      if (mode[j] != 4) continue;
      uint32_t si = s0 + (uint32_t)j;
      path_st *P = &ps[j];
      const rt_surface *sf = &sfs[j];
      v3 p = vp[j], n_ = v3_make(V.nx[j], V.ny[j], V.nz[j]), wo = vwo[j];
      for (int li = 0; li < nl; li++) { /* next-event estimation, depth 1 (clamped) */
        v3 org, wi, Le, contrib;
        float pl, dist;
        uint32_t seed;
        if (!lane_light(r, li, &V, j, p, n_, &wi, &Le, &pl, &dist) ||
            !nee_from(r, li, 1.0f, P->s.pixel_seed ^ si, 1, sf, p, n_, wo, P->beta, wi, Le, pl, &org, &seed, &contrib))
          continue;
        ctx_init(&c, r, RT_RAY_SHADOW, seed);
        st->shadow_rays++;
        if (!occluded(r, &c, org, wi, dist)) P->L = v3_add(P->L, contrib);
      }
      mode[j] = 2; /* done, unless it bounces */
      if (!lane_bounce(o, sf, j, p, n_, wo, &V, P, si, 1)) continue;
      P->prev_n = n_, P->prev_p = p;
      P->depth = 2;
      ctx_init(&c, r, RT_RAY_BOUNCE, rt_hash_combine(P->s.pixel_seed ^ si, 2u));
      trace(r, &c, P->org, P->dir, 0, &hits2[j]);
      st->bounce_rays++;
      mode[j] = 5; /* go on from hits2 */
    }
  }
  for (int j = 0; j < n; j++) { /* the paths end in sample order */
    uint32_t si = s0 + (uint32_t)j;
    if (mode[j] == 0 && hits[j].what == 0 && !o->background_visible) { /* path_run's camera miss: nothing */
      path_finish(st, v3_make(0, 0, 0), 0, accs[j]);
      continue;
    }
    if (mode[j] == 0) {
      path_sample(J, st, &cs[j], si, &hits[j], accs[j]);
      continue;
    }
    path_st *P = &ps[j];
    if (mode[j] == 3) { /* the catcher: what its blocked samples take from the ground's light */
      double blocked = 0;
      for (int li = 0; li < nl; li++)
        for (int k = 0; k < catcher_reps(&r->lights[li]); k++) {
          int q = 2 * li + k;
          if (sh_valid[q][j] && sh[q].tfar[j] < 0)
            blocked += catcher_blocked_w(r, li, v3_make(sh[q].dir_x[j], sh[q].dir_y[j], sh[q].dir_z[j]), ch_w[q][j]);
        }
      accs[j]->catch_n += 1;
      accs[j]->catch_u += J->catch_eu;
      accs[j]->catch_o += J->catch_eu - blocked;
      path_finish(st, P->L, P->cov, accs[j]);
      continue;
    }
    if (mode[j] == 2) {
      path_finish(st, P->L, P->cov, accs[j]);
      continue;
    }
    const rt_hit *h = mode[j] == 5 ? &hits2[j] : &bhits[j];
    if (h->what == 0) { /* the ray escaped (most do): path_run's miss past the camera ray */
      P->L = v3_add(P->L, clamp_c(v3_mul(P->beta, escaped(r, P->dir, P->prev_p, P->prev_n, P->prev_pdf)), o->clamp));
      path_finish(st, P->L, P->cov, accs[j]);
      continue;
    }
    path_run(J, st, P, si, h, accs[j]);
  }
}

/* The deterministic look: the ray through the pixel centre, alpha-blended and additive
 * layers composited in depth order, fixed face shading. Also fills the AOVs. */
typedef struct game_out {
  v3 rgb;
  float alpha;
  bool hit;
  v3 albedo, normal;
  float depth;
  float id[RT_ID_CHANNELS];  /* object, bone, cube, face (+1; 0 = none), item (attachment slot + 1) */
} game_out;

static void game_pixel(const rt_renderer *r, const rt_camera *cam, int px, int py, game_out *g) {
  memset(g, 0, sizeof *g);
  v3 org, dir;
  rt_camera_ray(cam, r->o.width, r->o.height, px + 0.5f, py + 0.5f, &org, &dir);
  float T = 1.0f, tnear = 0;
  rt_ctx c;
  ctx_init(&c, r, RT_RAY_GAME, 0);
  for (int layer = 0; layer < 16 && T > 0; layer++) {
    rt_hit h;
    trace(r, &c, org, dir, tnear, &h);
    if (h.what != 1) break; /* ground and lights are not part of the game look */
    rt_surface sf;
    rt_surface_eval(h.slot, h.quad, h.u, h.v, &sf);
    v3 n = sf.n;
    if (v3_dot(n, dir) > 0) n = v3_scale(n, -1.0f);
    if (!g->hit) {
      g->hit = true;
      g->albedo = sf.base;
      g->normal = n;
      g->depth = cam->kind == SCN_CAM_ORTHOGRAPHIC ? h.t : h.t * v3_dot(dir, v3_from(cam->forward));
      g->id[0] = (float)(h.slot->index + 1);
      g->id[1] = (float)(h.quad->bone + 1);
      g->id[2] = (float)(h.quad->cube + 1);
      g->id[3] = (float)(h.quad->face + 1);
      g->id[4] = (float)h.slot->frame->layers[h.quad->layer].attachment; /* 0 wearer, slot + 1 an attachable */
    }
    const anim_layer *L = &h.slot->frame->layers[h.quad->layer];
    float lm = L->light_multiplier > 0 ? L->light_multiplier : 1.0f;
    float shade = face_shade(n) * lm;
    v3 col;
    if (sf.unlit) col = v3_scale(sf.base, lm); /* L = 1 × light_color_multiplier */
    else if (h.quad->kind == ANIM_MAT_EMISSIVE || h.quad->kind == ANIM_MAT_EMISSIVE_ALPHA)
      col = v3_scale(sf.base, 1.0f + (shade - 1.0f) * sf.emissive_mix);
    else col = v3_scale(sf.base, shade);
    col = v3_add(col, sf.glint); /* the enchantment glint (rt_shade.c): added, unshaded */
    float a = 1.0f;
    bool through = false;
    if (h.quad->kind == ANIM_MAT_ALPHABLEND) a = sf.alpha, through = true;
    if (sf.additive) {
      g->rgb = v3_add(g->rgb, v3_scale(sf.emission, T));
      tnear = h.t * (1.0f + 1e-6f) + 1e-5f;
      continue;
    }
    g->rgb = v3_add(g->rgb, v3_scale(col, T * a));
    T *= 1.0f - a;
    if (!through) break;
    tnear = h.t * (1.0f + 1e-6f) + 1e-5f;
  }
  g->alpha = 1.0f - T;
}

/* A pixel's alpha from its accumulator (inv = 1 / samples): coverage plus the shadow
 * catcher's share, clamped to 1. */
static double px_alpha(const px_acc *acc, double inv) {
  double a = acc->cov * inv;
  if (acc->catch_n > 0 && acc->catch_u > 0) {
    double sh = 1.0 - acc->catch_o / acc->catch_u;
    sh = sh < 0 ? 0 : sh > 1 ? 1 : sh;
    a += acc->catch_n * inv * sh;
  }
  return a > 1 ? 1 : a;
}

/* Adaptive sampling's error estimate of a pixel from its two halves (equal sample counts, inv =
 * 1 / samples per half): the largest over R, G, B (exposed) and alpha of |a − b| / (a + b), the
 * standard error of the mean (a + b) / 2 relative to it, with values below RT_ADAPT_FLOOR
 * judged against the floor (dark pixels stop on a small absolute error instead of never). */
#define RT_ADAPT_FLOOR 0.02
static double halves_error(const px_acc h[2], double inv, float expo) {
  double e = 0;
  for (int k = 0; k < 4; k++) {
    double a = k < 3 ? h[0].rgb[k] * inv * expo : px_alpha(&h[0], inv);
    double b = k < 3 ? h[1].rgb[k] * inv * expo : px_alpha(&h[1], inv);
    double m = a + b, den = m > 2 * RT_ADAPT_FLOOR ? m : 2 * RT_ADAPT_FLOOR;
    double ek = fabs(a - b) / den;
    e = ek > e ? ek : e;
  }
  return e;
}

/* One pixel with adaptive sampling (rt_options.noise): passes of RT_ADAPT_PASS samples go to
 * the half accumulators alternately (pass p to half p & 1; not sample parity: a sample index's
 * lowest bit picks the half of the film x offset in a Sobol sequence, so parity halves differ at
 * every edge and texel boundary); after every second pass the halves are compared and the pixel
 * stops once halves_error < noise. The sum of both halves goes to *acc; returns the samples
 * taken (a multiple of 2·RT_ADAPT_PASS, or spp). Depends on the pixel's own samples only. */
static int adaptive_pixel(rt_job *J, rt_thread_stats *st, rt_pixel_dims *pd, int x, int y, float expo, px_acc *acc) {
  const rt_options *o = &J->r->o;
  px_acc h[2];
  memset(h, 0, sizeof h);
  const int check = 2 * RT_ADAPT_PASS; /* 16 = RT_PACKET: one packet per check */
  int taken = 0;
  while (taken < o->spp) {
    int n = o->spp - taken < check ? o->spp - taken : check;
    cam_sample cs[RT_PACKET];
    rt_hit hits[RT_PACKET];
    camera_packet(J, st, pd, x, y, (uint32_t)taken, n, cs, hits);
    px_acc *accs[RT_PACKET];
    for (int j = 0; j < n; j++) accs[j] = &h[(((uint32_t)(taken + j)) / RT_ADAPT_PASS) & 1];
    paths_packet(J, st, cs, (uint32_t)taken, n, hits, accs);
    taken += n;
    if (n == check && taken < o->spp && halves_error(h, 2.0 / taken, expo) < o->noise) break;
  }
  for (int k = 0; k < 3; k++) acc->rgb[k] = h[0].rgb[k] + h[1].rgb[k];
  acc->cov = h[0].cov + h[1].cov;
  acc->catch_n = h[0].catch_n + h[1].catch_n;
  acc->catch_u = h[0].catch_u + h[1].catch_u;
  acc->catch_o = h[0].catch_o + h[1].catch_o;
  return taken;
}

static void shade_tile(rt_job *J, rt_thread_stats *st, int tile) {
  rt_renderer *r = J->r;
  rt_film *f = J->film;
  int tx = tile % J->tiles_x, ty = tile / J->tiles_x;
  int x0 = tx * TILE, y0 = ty * TILE, x1 = x0 + TILE, y1 = y0 + TILE;
  if (x1 > f->width) x1 = f->width;
  if (y1 > f->height) y1 = f->height;
  float expo = exp2f(r->o.exposure);
  for (int y = y0; y < y1; y++)
    for (int x = x0; x < x1; x++) {
      size_t i = (size_t)y * f->width + x;
      if (J->cull && px_outside(J, x, y)) {
        if (f->zeroed) continue;
        memset(&f->rgba[i * 4], 0, sizeof(float) * 4);
        if (f->albedo) memset(&f->albedo[i * 3], 0, sizeof(float) * 3);
        if (f->normal) memset(&f->normal[i * 3], 0, sizeof(float) * 3);
        if (f->depth) f->depth[i] = 0;
        if (f->id) memset(&f->id[i * RT_ID_CHANNELS], 0, sizeof(float) * RT_ID_CHANNELS);
        continue;
      }
      game_out g;
      bool need_game = r->o.look == RT_LOOK_GAME || (f->aovs & (RT_AOV_ALBEDO | RT_AOV_NORMAL | RT_AOV_DEPTH | RT_AOV_ID));
      if (need_game) {
        game_pixel(r, J->cam, x, y, &g);
        st->camera_rays++;
      }
      float *px = &f->rgba[i * 4];
      if (r->o.look == RT_LOOK_GAME) {
        px[0] = g.rgb.x * expo, px[1] = g.rgb.y * expo, px[2] = g.rgb.z * expo, px[3] = g.alpha;
      } else {
        px_acc acc;
        memset(&acc, 0, sizeof acc);
        rt_pixel_dims pd;
        rt_sampler_pixel(&pd, r->o.seed, r->frame, x, y);
        int taken = r->o.spp;
        if (r->o.noise > 0) {
          taken = adaptive_pixel(J, st, &pd, x, y, expo, &acc);
        } else {
          for (int s0 = 0; s0 < r->o.spp; s0 += RT_PACKET) {
            int n = r->o.spp - s0 < RT_PACKET ? r->o.spp - s0 : RT_PACKET;
            cam_sample cs[RT_PACKET];
            rt_hit hits[RT_PACKET];
            camera_packet(J, st, &pd, x, y, (uint32_t)s0, n, cs, hits);
            px_acc *accs[RT_PACKET];
            for (int j = 0; j < n; j++) accs[j] = &acc;
            paths_packet(J, st, cs, (uint32_t)s0, n, hits, accs);
          }
        }
        st->samples += (uint64_t)taken;
        st->pixels++;
        double inv = 1.0 / taken;
        for (int k = 0; k < 3; k++) px[k] = (float)(acc.rgb[k] * inv) * expo;
        px[3] = (float)px_alpha(&acc, inv);
      }
      if (f->albedo) f->albedo[i * 3] = g.albedo.x, f->albedo[i * 3 + 1] = g.albedo.y, f->albedo[i * 3 + 2] = g.albedo.z;
      if (f->normal) f->normal[i * 3] = g.normal.x, f->normal[i * 3 + 1] = g.normal.y, f->normal[i * 3 + 2] = g.normal.z;
      if (f->depth) f->depth[i] = g.depth;
      if (f->id) memcpy(&f->id[i * RT_ID_CHANNELS], g.id, sizeof g.id);
    }
}

/* Benchmark twin of path_sample: the same camera rays, then cosine bounces and one shadow
 * ray per vertex toward the first light, no materials beyond the filter functions. */
static void bare_tile(rt_job *J, rt_thread_stats *st, int tile) {
  rt_renderer *r = J->r;
  int tx = tile % J->tiles_x, ty = tile / J->tiles_x;
  int x0 = tx * TILE, y0 = ty * TILE, x1 = x0 + TILE, y1 = y0 + TILE;
  if (x1 > r->o.width) x1 = r->o.width;
  if (y1 > r->o.height) y1 = r->o.height;
  for (int y = y0; y < y1; y++)
    for (int x = x0; x < x1; x++) {
      rt_pixel_dims pd;
      rt_sampler_pixel(&pd, r->o.seed, r->frame, x, y);
      for (int si = 0; si < r->o.spp; si++) {
        rt_sampler s;
        rt_sampler_begin(&s, &pd, (uint32_t)si);
        float u2[2];
        rt_sampler_2d(&s, u2);
        v3 org, dir;
        rt_camera_ray(J->cam, r->o.width, r->o.height, x + u2[0], y + u2[1], &org, &dir);
        rt_ctx c;
        bool ground_px = J->ground_px && px_outside(J, x, y);
        for (int depth = 0; depth < r->o.max_depth; depth++) {
          ctx_init(&c, r, depth ? RT_RAY_BOUNCE : RT_RAY_CAMERA, (uint32_t)depth);
          rt_hit h;
          if (depth == 0 && ground_px) { /* as camera_packet: the ground plane met directly, not traced */
            ground_hit(r, org, dir, &h);
          } else {
            trace(r, &c, org, dir, 0, &h);
            if (depth == 0) st->camera_rays++;
            else st->bounce_rays++;
          }
          if (h.what == 0 || h.what == 3) break;
          v3 p = v3_add(org, v3_scale(dir, h.t));
          v3 n = h.what == 1 ? v3_from(h.quad->n) : v3_make(0, 1, 0);
          if (v3_dot(n, dir) > 0) n = v3_scale(n, -1.0f);
          float lu[2], bu[2];
          rt_sampler_2d(&s, lu);
          rt_sampler_2d(&s, bu);
          v3 wl = rt_dir_cosine(n, lu);
          st->shadow_rays++;
          ctx_init(&c, r, RT_RAY_SHADOW, 7);
          (void)occluded(r, &c, offset_origin(p, n, wl), wl, INFINITY);
          if (h.what == 2 && depth == 0 && r->o.shadow_catcher) break;
          dir = rt_dir_cosine(n, bu);
          org = offset_origin(p, n, dir);
          if (depth + 1 >= r->o.rr_depth && rt_sampler_1d(&s) < 0.5f) break;
        }
      }
    }
}

static void *worker(void *arg) {
  rt_job *J = arg;
  int id = atomic_fetch_add(&J->tid, 1);
  rt_thread_stats *st = &J->ts[id];
  tl_log = J->r->ray_log && !J->bare ? &J->r->ray_log[id] : NULL;
  for (;;) {
    int t = atomic_fetch_add(&J->next, 1);
    if (t >= J->n_tiles) break;
    if (J->bare) bare_tile(J, st, t);
    else shade_tile(J, st, t);
    pthread_mutex_lock(&J->lock);
    J->done++;
    if (J->r->o.progress) J->r->o.progress(J->r->o.progress_user, J->done, J->n_tiles);
    pthread_mutex_unlock(&J->lock);
  }
  tl_log = NULL;
  return NULL;
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

static bool run_job(rt_renderer *r, const rt_camera *cam_in, rt_film *film, bool bare, rt_thread_stats *sum,
                    double *secs) {
  rt_job J;
  memset(&J, 0, sizeof J);
  rt_camera cam_copy = *cam_in;
  cam_copy.tan_half_ = tanf(cam_copy.fov_deg * 0.5f * (RT_PI / 180.0f));
  const rt_camera *cam = &cam_copy;
  /* the lights of this frame, turned with a turntable camera (once, not per ray) */
  for (int i = 0; i < r->n_lights; i++) {
    r->lights[i].dir_frame = rt_rot_y(r->lights[i].dir, cam->light_rot_deg);
    v3_basis(r->lights[i].dir_frame, &r->lights[i].frame_t, &r->lights[i].frame_b);
    if (r->lights[i].kind == SCN_LIGHT_ENV) rt_env_set_rotation(&r->lights[i].env, cam->light_rot_deg);
  }
  J.r = r, J.cam = cam, J.film = film, J.bare = bare;
  screen_bounds(&J); /* the benchmark twin (bare) uses its ground pixels, as camera_packet does */
  if (bare) J.cull = false;
  if (!bare) catcher_setup(&J);
  J.tiles_x = (r->o.width + TILE - 1) / TILE;
  J.tiles_y = (r->o.height + TILE - 1) / TILE;
  J.n_tiles = J.tiles_x * J.tiles_y;
  atomic_init(&J.next, 0);
  atomic_init(&J.tid, 0);
  pthread_mutex_init(&J.lock, NULL);
  int nt = r->threads;
  J.ts = calloc((size_t)nt, sizeof(rt_thread_stats));
  pthread_t *th = calloc((size_t)nt, sizeof(pthread_t));
  if (!J.ts || !th) {
    free(J.ts);
    free(th);
    free(J.mask);
    pthread_mutex_destroy(&J.lock);
    return false;
  }
  double t0 = now_s();
  int started = 0;
  for (int i = 1; i < nt; i++)
    if (pthread_create(&th[i], NULL, worker, &J) == 0) started = i;
    else break;
  worker(&J);
  for (int i = 1; i <= started; i++) pthread_join(th[i], NULL);
  *secs = now_s() - t0;
  memset(sum, 0, sizeof *sum);
  for (int i = 0; i < nt; i++) {
    sum->camera_rays += J.ts[i].camera_rays;
    sum->bounce_rays += J.ts[i].bounce_rays;
    sum->shadow_rays += J.ts[i].shadow_rays;
    sum->nonfinite += J.ts[i].nonfinite;
    sum->samples += J.ts[i].samples;
    sum->pixels += J.ts[i].pixels;
  }
  free(J.ts);
  free(th);
  free(J.mask);
  pthread_mutex_destroy(&J.lock);
  return true;
}

bool rt_renderer_render(rt_renderer *r, const rt_camera *cam, rt_film *film, mr_diags *diags) {
#if defined(MR_RT_HAVE_V3) && !defined(RT_ISA_V3)
  if (r->isa == RT_ISA_X86_64_V3) return rt_renderer_render_v3(r, cam, film, diags);
#endif
  if (!film->rgba || film->width != r->o.width || film->height != r->o.height) {
    mr_error(diags, RT_E_OPTIONS, NULL, "film is %dx%d but the renderer was made for %dx%d", film->width,
             film->height, r->o.width, r->o.height);
    return false;
  }
  r->diags = diags;
  rt_thread_stats sum;
  double secs = 0;
  if (!run_job(r, cam, film, false, &sum, &secs)) {
    mr_error(diags, RT_E_EMBREE, NULL, "out of memory starting the render threads");
    r->diags = NULL;
    return false;
  }
  r->stats.camera_rays = sum.camera_rays;
  r->stats.bounce_rays = sum.bounce_rays;
  r->stats.shadow_rays = sum.shadow_rays;
  r->stats.nonfinite = sum.nonfinite;
  r->stats.samples = sum.samples;
  r->stats.pixels = sum.pixels;
  r->stats.render_seconds = secs;
  film->zeroed = false;
  if (sum.nonfinite)
    mr_warning(diags, RT_W_NONFINITE, NULL, "frame %d: %llu non-finite samples were zeroed", r->frame,
               (unsigned long long)sum.nonfinite);
  bool ok = r->embree_errors == 0;
  r->diags = NULL;
  return ok;
}

double rt_renderer_bench_bare(rt_renderer *r, const rt_camera *cam, mr_diags *diags) {
#if defined(MR_RT_HAVE_V3) && !defined(RT_ISA_V3)
  if (r->isa == RT_ISA_X86_64_V3) return rt_renderer_bench_bare_v3(r, cam, diags);
#endif
  r->diags = diags;
  rt_thread_stats sum;
  double secs = 0;
  rt_film dummy;
  memset(&dummy, 0, sizeof dummy);
  void (*prog)(void *, int, int) = r->o.progress;
  r->o.progress = NULL;
  bool ok = run_job(r, cam, &dummy, true, &sum, &secs);
  r->o.progress = prog;
  r->diags = NULL;
  if (!ok || secs <= 0) return 0;
  return (double)(sum.camera_rays + sum.bounce_rays + sum.shadow_rays) / secs;
}

static void ray_logs_free(rt_renderer *r) {
  if (!r->ray_log) return;
  for (int i = 0; i < r->threads; i++) free(r->ray_log[i].recs);
  free(r->ray_log);
  r->ray_log = NULL;
}

bool rt_renderer_record_rays(rt_renderer *r, bool on) {
  ray_logs_free(r);
  if (!on) return true;
  r->ray_log = calloc((size_t)r->threads, sizeof(rt_ray_log));
  return r->ray_log != NULL;
}

void rt_ray_logs_free(rt_renderer *r) { ray_logs_free(r); }

typedef struct replay_job {
  rt_renderer *r;
  bool packet;
  unsigned mask;
  uint64_t *count; /* rays replayed, per log */
} replay_job;

static void replay_flush(const rt_renderer *r, int kind, const rt_ray_rec *const *q, int n) {
  _Alignas(64) int valid[16];
  rt_ctx c;
  ctx_init(&c, r, kind, 0);
  if (kind == RT_RAY_SHADOW) {
    struct RTCRay16 ray;
    for (int j = 0; j < 16; j++) {
      const rt_ray_rec *p = q[j < n ? j : 0];
      valid[j] = j < n ? -1 : 0;
      ray.org_x[j] = p->org[0], ray.org_y[j] = p->org[1], ray.org_z[j] = p->org[2];
      ray.dir_x[j] = p->dir[0], ray.dir_y[j] = p->dir[1], ray.dir_z[j] = p->dir[2];
      ray.tnear[j] = p->tnear, ray.tfar[j] = p->tfar, ray.time[j] = 0, ray.mask[j] = 0xFFFFFFFFu;
      ray.id[j] = p->seed, ray.flags[j] = 0;
    }
    rtcOccluded16(valid, r->top, &c.ctx, &ray);
    return;
  }
  struct RTCRayHit16 rh;
  for (int j = 0; j < 16; j++) {
    const rt_ray_rec *p = q[j < n ? j : 0];
    valid[j] = j < n ? -1 : 0;
    rh.ray.org_x[j] = p->org[0], rh.ray.org_y[j] = p->org[1], rh.ray.org_z[j] = p->org[2];
    rh.ray.dir_x[j] = p->dir[0], rh.ray.dir_y[j] = p->dir[1], rh.ray.dir_z[j] = p->dir[2];
    rh.ray.tnear[j] = p->tnear, rh.ray.tfar[j] = p->tfar, rh.ray.time[j] = 0, rh.ray.mask[j] = 0xFFFFFFFFu;
    rh.ray.id[j] = p->seed, rh.ray.flags[j] = 0;
    rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, r->top, &c.ctx, &rh);
}

/* Replays render thread id's log (mr_parallel_for item). */
static void replay_log(void *arg, int id) {
  replay_job *J = arg;
  const rt_renderer *r = J->r;
  const rt_ray_log *L = &r->ray_log[id];
  uint64_t n = 0;
  const rt_ray_rec *pend[3][16];
  int np[3] = {0, 0, 0};
  for (size_t i = 0; i < L->n; i++) {
    const rt_ray_rec *p = &L->recs[i];
    int k = p->kind;
    if (k < 0 || k > 2 || !(J->mask & (1u << k))) continue;
    n++;
    if (J->packet) {
      pend[k][np[k]++] = p;
      if (np[k] == 16) replay_flush(r, k, pend[k], 16), np[k] = 0;
      continue;
    }
    rt_ctx c;
    ctx_init(&c, r, k, p->seed);
    if (k == RT_RAY_SHADOW) {
      struct RTCRay ray;
      ray.org_x = p->org[0], ray.org_y = p->org[1], ray.org_z = p->org[2];
      ray.dir_x = p->dir[0], ray.dir_y = p->dir[1], ray.dir_z = p->dir[2];
      ray.tnear = p->tnear, ray.tfar = p->tfar, ray.time = 0, ray.mask = 0xFFFFFFFFu, ray.id = p->seed, ray.flags = 0;
      rtcOccluded1(r->top, &c.ctx, &ray);
    } else {
      struct RTCRayHit rh;
      rh.ray.org_x = p->org[0], rh.ray.org_y = p->org[1], rh.ray.org_z = p->org[2];
      rh.ray.dir_x = p->dir[0], rh.ray.dir_y = p->dir[1], rh.ray.dir_z = p->dir[2];
      rh.ray.tnear = p->tnear, rh.ray.tfar = p->tfar, rh.ray.time = 0, rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.id = p->seed, rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(r->top, &c.ctx, &rh);
    }
  }
  for (int k = 0; k < 3; k++)
    if (np[k]) replay_flush(r, k, pend[k], np[k]);
  J->count[id] = n;
}

double rt_renderer_bench_replay(rt_renderer *r, bool packet, unsigned kind_mask, uint64_t *n_rays) {
  if (n_rays) *n_rays = 0;
  if (!r->ray_log) return 0;
  replay_job J = {.r = r, .packet = packet, .mask = kind_mask};
  int nt = r->threads;
  J.count = calloc((size_t)nt, sizeof(uint64_t));
  if (!J.count) return 0;
  double t0 = now_s();
  mr_parallel_for(0, nt, nt, replay_log, &J);
  double secs = now_s() - t0;
  uint64_t n = 0;
  for (int i = 0; i < nt; i++) n += J.count[i];
  free(J.count);
  if (n_rays) *n_rays = n;
  return secs > 0 ? (double)n / secs : 0;
}

bool rt_film_init(rt_film *f, int width, int height, unsigned aovs) {
  memset(f, 0, sizeof *f);
  if (width < 1 || height < 1 || width > 16384 || height > 16384) return false;
  size_t n = (size_t)width * height;
  f->width = width, f->height = height, f->aovs = aovs;
  f->rgba = calloc(n * 4, sizeof(float));
  if (aovs & RT_AOV_ALBEDO) f->albedo = calloc(n * 3, sizeof(float));
  if (aovs & RT_AOV_NORMAL) f->normal = calloc(n * 3, sizeof(float));
  if (aovs & RT_AOV_DEPTH) f->depth = calloc(n, sizeof(float));
  if (aovs & RT_AOV_ID) f->id = calloc(n * RT_ID_CHANNELS, sizeof(float));
  if (!f->rgba || ((aovs & RT_AOV_ALBEDO) && !f->albedo) || ((aovs & RT_AOV_NORMAL) && !f->normal) ||
      ((aovs & RT_AOV_DEPTH) && !f->depth) || ((aovs & RT_AOV_ID) && !f->id)) {
    rt_film_fini(f);
    return false;
  }
  f->zeroed = true;
  return true;
}

void rt_film_fini(rt_film *f) {
  free(f->rgba);
  free(f->albedo);
  free(f->normal);
  free(f->depth);
  free(f->id);
  memset(f, 0, sizeof *f);
}
