/* rt_shade — the surface description at a hit and the BSDF interface (rt_shade.c). */
#ifndef MR_RT_SHADE_H
#define MR_RT_SHADE_H

#include "rt_internal.h"

typedef struct rt_surface {
  v3 base;                   /* texel colour after tint/multitexture/overlay (the albedo AOV) */
  v3 albedo;                 /* diffuse reflectance (0 for unlit / additive) */
  v3 emission;               /* radiance emitted */
  v3 n;                      /* world outward face normal */
  float alpha;               /* blend coverage (alpha-blend only, else 1) */
  float emissive_mix;        /* emissive: lit fraction a */
  float metal, rough;
  bool pbr, unlit, additive;
  int bone;
  v3 glint;                  /* the enchantment glint added (already in emission; the game look adds it) */
} rt_surface;

/* The glint's two layers (docs/rendering.md "Glint"): layer UV = scale·(R(rot)·(uv − ½) + ½) + o(t),
 * o(t) = speed·t the scroll (glint textures) at time t (seconds), colour × (layer 1 + layer 2),
 * added as its square. */
typedef struct rt_glint_params {
  float scale;
  float rot_deg[2];
  float speed[2][2];         /* scroll per second in glint textures (u, v), per layer */
  float wrap_s[2];           /* the scroll repeats after this many seconds (0: never) */
  float color[3];            /* sRGB, the tint of both layers */
} rt_glint_params;
extern const rt_glint_params rt_glint_item, rt_glint_actor;
/* The glint a surface point adds in display (sRGB) values, as the game's shader computes it: the
 * sum of both layers of `glint` (the texture of slot 1, texels re-encoded to display values) at
 * normalised uv and time t, times the colour, squared. Zero without a texture. */
v3 rt_glint_eval(const rt_glint_params *p, const scn_texture *glint, const float uv[2], float t);
/* The linear light that display-space addend gives over a base colour (linear): the decoded sum
 * minus the base; what the renderers add (path look: emission; game look: over the shaded colour). */
v3 rt_glint_light(v3 base, v3 add);

void rt_surface_eval(const rt_slot *s, const rt_quad *q, float bu, float bv, rt_surface *out);
/* f·cos and the sampling pdf (solid angle) for the pair. n faces wo. */
v3 rt_bsdf_eval_pbr(const rt_surface *s, v3 n, v3 wo, v3 wi, float ni, float no, float *pdf); /* its PBR part */
static inline v3 rt_bsdf_eval(const rt_surface *s, v3 n, v3 wo, v3 wi, float *pdf) {
  float ni = v3_dot(n, wi), no = v3_dot(n, wo);
  *pdf = 0;
  if (ni <= 0 || no <= 0) return v3_make(0, 0, 0);
  if (!s->pbr) { /* Lambert, inline: the common case on every path vertex */
    *pdf = ni * RT_INV_PI;
    return v3_scale(s->albedo, ni * RT_INV_PI);
  }
  return rt_bsdf_eval_pbr(s, n, wo, wi, ni, no, pdf);
}
/* Samples a direction: u[0] picks the lobe (PBR: specular with probability 0.25 + 0.6·metal)
 * and, rescaled, drives it together with u[1]. */
bool rt_bsdf_sample(const rt_surface *s, v3 n, v3 wo, const float u[2], v3 *wi, v3 *weight, float *pdf);
/* rt_bsdf_sample's end for a Lambert surface (not pbr) whose direction wi = rt_dir_cosine(n, u)
 * is made: f·cos / pdf = albedo exactly, pdf = cos/π; false for a direction it rejects. */
static inline bool rt_lambert_finish(const rt_surface *s, v3 n, v3 wo, v3 wi, v3 *weight, float *pdf) {
  float ni = v3_dot(n, wi);
  if (!(ni > 0) || !(v3_dot(n, wo) > 0)) return false;
  *pdf = ni * RT_INV_PI;
  if (!(*pdf > 1e-8f)) return false;
  *weight = s->albedo;
  return true;
}

#endif
