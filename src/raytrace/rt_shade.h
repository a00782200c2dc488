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
} rt_surface;

void rt_surface_eval(const rt_slot *s, const rt_quad *q, float bu, float bv, rt_surface *out);
/* f·cos and the sampling pdf (solid angle) for the pair. n faces wo. */
v3 rt_bsdf_eval(const rt_surface *s, v3 n, v3 wo, v3 wi, float *pdf);
/* Samples a direction: u[0] picks the lobe (PBR: specular with probability 0.25 + 0.6·metal)
 * and, rescaled, drives it together with u[1]. */
bool rt_bsdf_sample(const rt_surface *s, v3 n, v3 wo, const float u[2], v3 *wi, v3 *weight, float *pdf);

#endif
