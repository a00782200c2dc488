/* rt_sampler — deterministic sample generation: Owen-scrambled Sobol points (Burley 2020,
 * "Practical Hash-based Owen Scrambling") in independent 2D pairs, seeded by
 * (seed, frame, pixel) and indexed by sample number, so no value depends on threads or tiles. */
#include "rt_internal.h"
#include "rt_sobol_table.h"

static uint32_t pixel_seed(uint32_t seed, int frame, int px, int py) {
  uint32_t h = rt_hash(seed ^ 0xa511e9b3U);
  h = rt_hash_combine(h, (uint32_t)frame);
  h = rt_hash_combine(h, (uint32_t)px);
  return rt_hash_combine(h, (uint32_t)py);
}

void rt_sampler_start(rt_sampler *s, uint32_t seed, int frame, int px, int py, uint32_t index) {
  s->pixel_seed = pixel_seed(seed, frame, px, py);
  s->index = index;
  s->rev_index = rt_reverse_bits(index);
  s->dim = 0;
  s->cache = NULL;
}

void rt_sampler_pixel(rt_pixel_dims *p, uint32_t seed, int frame, int px, int py) {
  p->pixel_seed = pixel_seed(seed, frame, px, py);
  p->n = 0;
}

void rt_dim_seeds(uint32_t pixel_seed, uint32_t dim, uint32_t out[3]) {
  uint32_t seed = rt_hash_combine(pixel_seed, dim);
  out[0] = rt_hash_combine(seed, 0x1u);
  out[1] = rt_hash_combine(seed, 0x2u);
  out[2] = rt_hash_combine(seed, 0x3u);
}

float rt_sampler_1d(rt_sampler *s) {
  float u[2];
  rt_sampler_2d(s, u);
  return u[0];
}
