/* rt_shade — materials at a hit: nearest-texel sampling, the §9 material rules (alpha test,
 * blend, emissive masks, change-colour tint, overlay, multitexture, ignore_lighting), PBR
 * texture sets, and the BSDFs (Lambert; GGX specular over Lambert when a texture set exists). */
#include <math.h>
#include <string.h>

#include "rt_shade.h"

void rt_quad_uv(const rt_quad *q, float bu, float bv, float uv[2]) {
  /* corner 0 + u·(1 − 0) + v·(3 − 0): Embree's quad parameters. Exact on both triangles of
   * the quad because the UV corners form a parallelogram: every Bedrock face is a texture
   * rectangle (box UV or per-face uv + uv_size, uv_rotation in quarter turns) */
  uv[0] = q->uv[0][0] + bu * (q->uv[1][0] - q->uv[0][0]) + bv * (q->uv[3][0] - q->uv[0][0]);
  uv[1] = q->uv[0][1] + bu * (q->uv[1][1] - q->uv[0][1]) + bv * (q->uv[3][1] - q->uv[0][1]);
}

static int wrap(int x, int n) { return x >= 0 && x < n ? x : ((x % n) + n) % n; }

/* floor(f) as an int, saturated to ±1e8; NaN and ±infinity give 0 (the texel index rule) */
static inline int texel_floor(float f) {
  if (f >= -1e8f && f <= 1e8f) {
    int i = (int)f;
    return i - (f < (float)i);
  }
  if (f > 1e8f && f <= 3.4e38f) return 100000000;
  if (f < -1e8f && f >= -3.4e38f) return -100000000;
  return 0;
}

/* rt_texel's body, inlined into the surface and alpha lookups of every hit */
static inline __attribute__((always_inline)) void texel(const scn_texture *t, float u, float v, const int32_t *tmin,
                                                        const int32_t *tmax, bool clamp_rect, float out[4]) {
  if (!t || !t->image.rgba || t->image.width <= 0 || t->image.height <= 0) {
    /* a slot without pixels (the render controller named a texture the entity lacks): the
     * same magenta/black checker scene uses for missing files, 16 cells across the UV square */
    float fu = floorf(u * 16.0f), fv = floorf(v * 16.0f);
    int odd = isfinite(fu) && isfinite(fv) ? ((int)fmodf(fabsf(fu + fv), 2.0f)) : 0;
    out[0] = odd ? 0.0f : 1.0f, out[1] = 0.0f, out[2] = odd ? 0.0f : 1.0f, out[3] = 1.0f;
    return;
  }
  int w = t->image.width, h = t->image.height;
  int x = texel_floor(u * (float)w), y = texel_floor(v * (float)h);
  if (clamp_rect) {
    /* stay inside the face's own rectangle: no bleeding at edges, u = 1 stays on the face */
    x = x < tmin[0] ? tmin[0] : x > tmax[0] ? tmax[0] : x;
    y = y < tmin[1] ? tmin[1] : y > tmax[1] ? tmax[1] : y;
    x = wrap(x, w), y = wrap(y, h);
  } else {
    x = x < 0 ? 0 : x >= w ? w - 1 : x;
    y = y < 0 ? 0 : y >= h ? h - 1 : y;
  }
  memcpy(out, &t->image.rgba[((size_t)y * w + x) * 4], sizeof(float) * 4);
}

void rt_texel(const scn_texture *t, float u, float v, const int32_t *tmin, const int32_t *tmax, bool clamp_rect,
              float out[4]) {
  texel(t, u, v, tmin, tmax, clamp_rect, out);
}

static const scn_texture *slot_tex(const anim_layer *L, int i) { return i < L->n_textures ? L->textures[i] : NULL; }

float rt_quad_alpha(const rt_slot *s, const rt_quad *q, float bu, float bv) {
  const anim_layer *L = &s->frame->layers[q->layer];
  float uv[2], t[4];
  rt_quad_uv(q, bu, bv, uv);
  texel(slot_tex(L, 0), uv[0], uv[1], q->tex_min, q->tex_max, true, t);
  return t[3];
}

static v3 surface_glint(const rt_slot *s, const rt_quad *q, const float uv[2]); /* below */
static float srgb_encode(float x);

void rt_surface_eval(const rt_slot *s, const rt_quad *q, float bu, float bv, rt_surface *out) {
  const anim_layer *L = &s->frame->layers[q->layer];
  memset(out, 0, sizeof *out);
  float uv[2], t[4];
  rt_quad_uv(q, bu, bv, uv);
  const scn_texture *t0 = slot_tex(L, 0);
  texel(t0, uv[0], uv[1], q->tex_min, q->tex_max, true, t);
  v3 rgb = v3_make(t[0], t[1], t[2]);
  float a = t[3];
  v3 tint = v3_make(L->color[0], L->color[1], L->color[2]);
  out->alpha = 1.0f;
  switch (q->kind) {
  case ANIM_MAT_CHANGE_COLOR: /* alpha = tint mask */
    rgb = v3_add(v3_scale(rgb, 1.0f - a), v3_scale(v3_mul(rgb, tint), a));
    break;
  case ANIM_MAT_ALPHATEST_CHANGE_COLOR: rgb = v3_mul(rgb, tint); break;
  case ANIM_MAT_MULTITEXTURE:
    if (L->tint_slots) rgb = v3_mul(rgb, v3_from(L->slot_tint[0])); /* MULTIPLICATIVE_TINT (tropical fish) */
    for (int i = 1; i < L->n_textures; i++) {
      float t1[4];
      rt_texel(slot_tex(L, i), uv[0], uv[1], NULL, NULL, false, t1);
      v3 c1 = v3_make(t1[0], t1[1], t1[2]);
      if (L->tint_slots && i < ANIM_MAX_TEXTURES) c1 = v3_mul(c1, v3_from(L->slot_tint[i]));
      rgb = v3_add(v3_scale(rgb, 1.0f - t1[3]), v3_scale(c1, t1[3]));
    }
    break;
  case ANIM_MAT_ALPHABLEND: out->alpha = a; break;
  default: break;
  }
  /* overlay (USE_OVERLAY) before lighting; the additive overlay materials (charged creeper,
   * wither armour, beams) have no overlay: the creeper armour layer sets overlay (1,1,1,1) */
  float oa = q->kind == ANIM_MAT_ADDITIVE ? 0.0f : L->overlay[3];
  if (oa > 0) rgb = v3_add(v3_scale(rgb, 1.0f - oa), v3_scale(v3_make(L->overlay[0], L->overlay[1], L->overlay[2]), oa));
  float lm = L->light_multiplier > 0 ? L->light_multiplier : 1.0f;
  out->base = rgb;
  /* §9: ignore_lighting ⇒ L = 1, and light_color_multiplier scales L — so it scales what
   * unlit and additive layers emit too (charged creeper armour 0.5, breeze wind 1.6–1.8) */
  if (q->kind == ANIM_MAT_ADDITIVE) { /* unlit by nature, with or without ignore_lighting */
    out->additive = true;
    out->emission = v3_scale(rgb, a * lm);
    out->albedo = v3_make(0, 0, 0);
  } else if (L->ignore_lighting) {
    out->unlit = true;
    out->emission = v3_scale(rgb, lm);
    out->albedo = v3_make(0, 0, 0);
  } else if (q->kind == ANIM_MAT_EMISSIVE || q->kind == ANIM_MAT_EMISSIVE_ALPHA) {
    /* rgb · mix(1, L, a): the (1 − a) part glows */
    out->emission = v3_scale(rgb, 1.0f - a);
    out->albedo = v3_scale(rgb, a * lm);
    out->emissive_mix = a;
  } else {
    out->albedo = v3_scale(rgb, lm);
  }
  out->n = v3_from(q->n);
  out->bone = q->bone;
  v3 g = surface_glint(s, q, uv);
  if (g.x > 0 || g.y > 0 || g.z > 0) out->glint = rt_glint_light(rgb, g); /* else 0 (memset), as it returns */
  out->emission = v3_add(out->emission, out->glint); /* additive light: the path look; the game look adds glint */
  /* PBR texture set (§9): R metal, G emissive, B roughness */
  if (t0 && t0->pbr) {
    float mer[4];
    if (t0->pbr->mer) {
      scn_texture tmp;
      memset(&tmp, 0, sizeof tmp);
      tmp.image = *t0->pbr->mer;
      rt_texel(&tmp, uv[0], uv[1], NULL, NULL, false, mer);
    } else {
      memcpy(mer, t0->pbr->mer_uniform, sizeof mer);
    }
    out->pbr = true;
    out->metal = rt_minf(rt_maxf(mer[0], 0), 1);
    out->rough = rt_minf(rt_maxf(mer[2], 0.02f), 1);
    if (mer[1] > 0) out->emission = v3_add(out->emission, v3_scale(rgb, mer[1]));
  }
}

/* ---- glint ---- */

/* The numbers are Java Edition's (the game's own code is not public): the two-layer form of Java
 * 1.8 that Bedrock's shader keeps (calculateLayerUV with UVAnimation.xy offsets, .zw rotations,
 * UVScale; glintBlend adds source²). Item glint (RenderItem.renderEffect): layer 1 turned −50°,
 * one glint texture scrolled per 3 s, layer 2 +10° and back one per 4.873 s, colour 0x8040CC; its
 * texture-matrix scale 8 applies to item-atlas UVs, where a 16-texel sprite spans 1/64 of the
 * atlas: over a sprite's own UV square that is 8/64 = 0.125 glint textures, Java's entity-glint
 * 0.16 within a third — 0.16 is used (the same for every sprite size). Speeds are in glint
 * textures per second along the layer's turned u axis (offset after the turn, as Bedrock's). */
const rt_glint_params rt_glint_item = {0.16f, {-50.0f, 10.0f}, {{1.0f / 3.0f, 0}, {-1.0f / 4.873f, 0}}, {3.0f, 4.873f},
                                       {0.5f, 0.25f, 0.8f}};
/* Armour glint (Java 1.8 LayerArmorBase.renderEnchantedGlint): scale 1/3 of the armour texture's
 * UV, layers turned +30° and −30°, scrolled along v by (0.001 + 0.003·i)·20 per tick before the
 * turn: 0.4 and 1.6 UV units per second at 20 ticks/s, i.e. 0.1333 and 0.5333 glint textures per
 * second, the offset turned with its layer; colour 0.76·(0.5, 0.25, 0.8). */
const rt_glint_params rt_glint_actor = {1.0f / 3.0f, {30.0f, -30.0f}, {{-0.06666667f, 0.11547005f}, {0.26666667f, 0.46188022f}},
                                        {0, 0}, {0.38f, 0.19f, 0.608f}};

static float srgb_encode(float x) {
  x = x < 0 ? 0 : x > 1 ? 1 : x;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * powf(x, 1.0f / 2.4f) - 0.055f;
}

v3 rt_glint_eval(const rt_glint_params *p, const scn_texture *glint, const float uv[2], float t) {
  if (!glint || !glint->image.rgba || glint->image.width <= 0) return v3_make(0, 0, 0);
  float sum[3] = {0, 0, 0};
  for (int l = 0; l < 2; l++) {
    /* the scroll: wrapped in time first (the game's millisecond modulo), so large times stay exact */
    double tt = p->wrap_s[l] > 0 ? fmod((double)t, (double)p->wrap_s[l]) : (double)t;
    double ou = fmod(tt * p->speed[l][0], 1.0), ov = fmod(tt * p->speed[l][1], 1.0); /* glint textures */
    double r = (double)p->rot_deg[l] * RT_PI / 180.0, c = cos(r), sn = sin(r);
    double du = uv[0] - 0.5, dv = uv[1] - 0.5;
    double u = p->scale * (c * du - sn * dv + 0.5) + ou, v = p->scale * (sn * du + c * dv + 0.5) + ov;
    u -= floor(u), v -= floor(v); /* fract: the glint repeats */
    float tex[4];
    rt_texel(glint, (float)u, (float)v, NULL, NULL, false, tex);
    for (int k = 0; k < 3; k++) sum[k] += srgb_encode(tex[k]); /* the game adds display values */
  }
  float o[3];
  for (int k = 0; k < 3; k++) {
    float x = sum[k] * p->color[k];
    o[k] = x * x; /* glintBlend: source² */
  }
  return v3_make(o[0], o[1], o[2]);
}

static float srgb_decode(float x) {
  x = x < 0 ? 0 : x > 1 ? 1 : x;
  return x <= 0.04045f ? x / 12.92f : powf((x + 0.055f) / 1.055f, 2.4f);
}

v3 rt_glint_light(v3 base, v3 add) {
  /* the game adds in display (sRGB) values: the light added here is what that sum decodes to
   * beyond the base itself */
  if (!(add.x > 0) && !(add.y > 0) && !(add.z > 0)) return v3_make(0, 0, 0); /* no glint: most surfaces */
  float b[3] = {base.x, base.y, base.z}, a[3] = {add.x, add.y, add.z}, o[3];
  for (int k = 0; k < 3; k++) {
    float bd = srgb_encode(b[k] < 0 ? 0 : b[k] > 1 ? 1 : b[k]);
    o[k] = a[k] > 0 ? srgb_decode(bd + a[k]) - srgb_decode(bd) : 0.0f;
  }
  return v3_make(o[0], o[1], o[2]);
}

/* The glint's display-space addend at a hit: its bone's material glints and the layer has a glint
 * texture in slot 1; else 0. */
static v3 surface_glint(const rt_slot *s, const rt_quad *q, const float uv[2]) {
  const anim_layer *L = &s->frame->layers[q->layer];
  if (!L->bones || q->bone < 0 || L->n_textures < 2 || !L->textures[1]) return v3_make(0, 0, 0);
  int mi = L->bones[q->bone].material;
  if (mi < 0 || mi >= L->n_materials || !L->materials[mi].glint) return v3_make(0, 0, 0);
  const char *ref = L->textures[1]->ref, *name = L->materials[mi].name;
  bool actor = (ref && strstr(ref, "actor")) || (name && strstr(name, "armor"));
  /* the base texture's UV (before the layer's uv_anim: the glint scrolls on its own) */
  return rt_glint_eval(actor ? &rt_glint_actor : &rt_glint_item, L->textures[1], uv, s->frame->time);
}

/* ---- BSDF ---- */

static float ggx_d(float nh, float a2) {
  float d = nh * nh * (a2 - 1.0f) + 1.0f;
  return a2 / (RT_PI * d * d);
}
static float smith_g1(float nv, float a2) { return 2.0f * nv / (nv + sqrtf(a2 + (1.0f - a2) * nv * nv)); }

static float spec_prob(const rt_surface *s) { return s->pbr ? 0.25f + 0.6f * s->metal : 0.0f; }

v3 rt_bsdf_eval_pbr(const rt_surface *s, v3 n, v3 wo, v3 wi, float ni, float no, float *pdf) {
  float ps = spec_prob(s);
  v3 h = v3_norm(v3_add(wi, wo));
  float nh = rt_maxf(v3_dot(n, h), 0), oh = rt_maxf(v3_dot(wo, h), 1e-6f);
  float a = s->rough * s->rough, a2 = rt_maxf(a * a, 1e-6f);
  float D = ggx_d(nh, a2), G = smith_g1(ni, a2) * smith_g1(no, a2);
  v3 f0 = v3_add(v3_scale(v3_make(0.04f, 0.04f, 0.04f), 1.0f - s->metal), v3_scale(s->albedo, s->metal));
  float fw = powf(1.0f - oh, 5.0f);
  v3 F = v3_add(f0, v3_scale(v3_sub(v3_make(1, 1, 1), f0), fw));
  v3 spec = v3_scale(F, D * G / (4.0f * no));  /* already times cos(ni) */
  v3 diff = v3_scale(v3_mul(s->albedo, v3_sub(v3_make(1, 1, 1), F)), (1.0f - s->metal) * ni * RT_INV_PI);
  *pdf = ps * D * nh / (4.0f * oh) + (1.0f - ps) * ni * RT_INV_PI;
  return v3_add(spec, diff);
}

bool rt_bsdf_sample(const rt_surface *s, v3 n, v3 wo, const float u_in[2], v3 *wi, v3 *weight, float *pdf) {
  float ps = spec_prob(s), u[2] = {u_in[0], u_in[1]};
  bool spec = false;
  if (s->pbr) { /* the lobe from u[0], then u[0] rescaled to what is left of its interval */
    spec = u[0] < ps;
    u[0] = spec ? u[0] / ps : (u[0] - ps) / (1.0f - ps);
    u[0] = rt_minf(rt_maxf(u[0], 0.0f), 0.99999994f);
  }
  if (spec) {
    float a = s->rough * s->rough, a2 = rt_maxf(a * a, 1e-6f);
    float cos_t = sqrtf((1.0f - u[0]) / (1.0f + (a2 - 1.0f) * u[0])), sin_t = sqrtf(rt_maxf(0, 1.0f - cos_t * cos_t));
    v3 h = rt_dir_frame(n, sin_t, cos_t, u[1]); /* the GGX half vector */
    *wi = v3_sub(v3_scale(h, 2.0f * v3_dot(wo, h)), wo);
  } else {
    *wi = rt_dir_cosine(n, u);
    if (!s->pbr) return rt_lambert_finish(s, n, wo, *wi, weight, pdf);
  }
  v3 f = rt_bsdf_eval(s, n, wo, *wi, pdf);
  if (!(*pdf > 1e-8f)) return false;
  *weight = v3_scale(f, 1.0f / *pdf);
  return true;
}

/* SOA accessors (Embree's RTCHitN_* helpers exist only in C++): RTCHitN is Ng_x, Ng_y, Ng_z,
 * u, v, primID, geomID, each N wide; RTCRayN is org_x..z, tnear, dir_x..z, … */
static float hitn_f(const struct RTCHitN *h, unsigned N, unsigned i, unsigned field) {
  return ((const float *)h)[field * N + i];
}
static unsigned hitn_prim(const struct RTCHitN *h, unsigned N, unsigned i) { return ((const unsigned *)h)[5 * N + i]; }
static float rayn_f(const struct RTCRayN *r, unsigned N, unsigned i, unsigned field) {
  return ((const float *)r)[field * N + i];
}

/* ---- the filter: alpha test, stochastic blend, one-sided planes (all ray kinds) ---- */
void rt_quad_filter(const struct RTCFilterFunctionNArguments *args) {
  const rt_slot *s = args->geometryUserPtr;
  const rt_ctx *c = (const rt_ctx *)args->context;
  for (unsigned i = 0; i < args->N; i++) {
    if (!args->valid[i]) continue;
    unsigned prim = hitn_prim(args->hit, args->N, i);
    int qi = s->n_plain + (int)prim;
    if (qi >= s->n_quads) continue;
    const rt_quad *q = &s->quads[qi];
    if (q->flags & (RT_QF_CULL | RT_QF_CULL_FRONT)) {
      float d = rayn_f(args->ray, args->N, i, 4) * q->n[0] + rayn_f(args->ray, args->N, i, 5) * q->n[1] +
                rayn_f(args->ray, args->N, i, 6) * q->n[2];
      /* an inverted hull (cull front: an outline) is a screen effect of camera rays: seen from
       * inside by shadow and bounce rays it would shut the body it surrounds in the dark */
      bool hull = (q->flags & RT_QF_CULL_FRONT) && (c->kind == RT_RAY_SHADOW || c->kind == RT_RAY_BOUNCE);
      if (hull || (d > 0 && (q->flags & RT_QF_CULL)) || (d < 0 && (q->flags & RT_QF_CULL_FRONT))) {
        args->valid[i] = 0;
        continue;
      }
    }
    int k = q->kind;
    if (k == ANIM_MAT_OPAQUE || k == ANIM_MAT_OPAQUE_NOCULL || k == ANIM_MAT_EMISSIVE || k == ANIM_MAT_CHANGE_COLOR)
      continue;
    float a = rt_quad_alpha(s, q, hitn_f(args->hit, args->N, i, 3), hitn_f(args->hit, args->N, i, 4));
    bool keep;
    if (k == ANIM_MAT_EMISSIVE_ALPHA) keep = a >= 0.5f / 255.0f;
    else if (k == ANIM_MAT_ALPHABLEND || k == ANIM_MAT_ADDITIVE) {
      if (c->kind == RT_RAY_GAME) keep = a >= 0.5f / 255.0f; /* composited in order by the caller */
      else if (k == ANIM_MAT_ADDITIVE && c->kind == RT_RAY_SHADOW) keep = false;
      else {
        uint32_t seed = ((const unsigned *)args->ray)[10 * args->N + i]; /* RTCRayN id: the ray's seed */
        uint32_t h = rt_hash(rt_hash_combine(rt_hash_combine(seed, (uint32_t)s->index), (uint32_t)qi));
        keep = (float)(h >> 8) * (1.0f / 16777216.0f) < a;
      }
    } else keep = a >= 0.5f;
    if (!keep) args->valid[i] = 0;
  }
}
