/* rt_sampler — deterministic sample generation: Owen-scrambled Sobol points (Burley 2020,
 * "Practical Hash-based Owen Scrambling") in independent 2D pairs, seeded by
 * (seed, frame, pixel) and indexed by sample number, so no value depends on threads or tiles. */
#include "rt_internal.h"
#include "rt_sobol_table.h"

uint32_t rt_hash(uint32_t x) {
  /* lowbias32 (Chris Wellons): a good 32-bit integer hash */
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

uint32_t rt_hash_combine(uint32_t seed, uint32_t v) {
  return seed ^ (rt_hash(v) + 0x9e3779b9U + (seed << 6) + (seed >> 2));
}

static uint32_t reverse_bits(uint32_t x) {
  x = __builtin_bswap32(x);
  x = ((x >> 4) & 0x0F0F0F0FU) | ((x & 0x0F0F0F0FU) << 4);
  x = ((x >> 2) & 0x33333333U) | ((x & 0x33333333U) << 2);
  return ((x >> 1) & 0x55555555U) | ((x & 0x55555555U) << 1);
}

static uint32_t laine_karras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cU;
  x ^= x * 0xb82f1e52U;
  x ^= x * 0xc7afe638U;
  x ^= x * 0x8d22f6e6U;
  return x;
}

/* Sobol dimension 1 (polynomial x+1: v_k = v_{k-1} ^ (v_{k-1} >> 1)), bit-reversed, so the
 * scramble below needs one reversal less: rev(sobol1(i)) = XOR of rev(v_k) over set bits. */
static uint32_t sobol_dim1_rev(uint32_t i) {
  return rt_sobol1_rev_table[0][i & 255] ^ rt_sobol1_rev_table[1][(i >> 8) & 255] ^
         rt_sobol1_rev_table[2][(i >> 16) & 255] ^ rt_sobol1_rev_table[3][i >> 24];
}

static uint32_t pixel_seed(uint32_t seed, int frame, int px, int py) {
  uint32_t h = rt_hash(seed ^ 0xa511e9b3U);
  h = rt_hash_combine(h, (uint32_t)frame);
  h = rt_hash_combine(h, (uint32_t)px);
  return rt_hash_combine(h, (uint32_t)py);
}

void rt_sampler_start(rt_sampler *s, uint32_t seed, int frame, int px, int py, uint32_t index) {
  s->pixel_seed = pixel_seed(seed, frame, px, py);
  s->index = index;
  s->rev_index = reverse_bits(index);
  s->dim = 0;
  s->cache = NULL;
}

void rt_sampler_pixel(rt_pixel_dims *p, uint32_t seed, int frame, int px, int py) {
  p->pixel_seed = pixel_seed(seed, frame, px, py);
  p->n = 0;
}

void rt_sampler_begin(rt_sampler *s, rt_pixel_dims *p, uint32_t index) {
  s->pixel_seed = p->pixel_seed;
  s->index = index;
  s->rev_index = reverse_bits(index);
  s->dim = 0;
  s->cache = p;
}

static void dim_seeds(uint32_t pixel_seed, uint32_t dim, uint32_t out[3]) {
  uint32_t seed = rt_hash_combine(pixel_seed, dim);
  out[0] = rt_hash_combine(seed, 0x1u);
  out[1] = rt_hash_combine(seed, 0x2u);
  out[2] = rt_hash_combine(seed, 0x3u);
}

void rt_sampler_2d(rt_sampler *s, float out[2]) {
  uint32_t d = s->dim++, local[3];
  const uint32_t *sd = local;
  rt_pixel_dims *c = s->cache;
  if (c && d < RT_DIM_CACHE) {
    if (d >= c->n) { /* dimensions are reached in order: d == c->n here */
      dim_seeds(s->pixel_seed, d, c->seeds[d]);
      c->n = d + 1;
    }
    sd = c->seeds[d];
  } else {
    dim_seeds(s->pixel_seed, d, local);
  }
  /* shuffled index i = NUS(index); x = NUS(rev(i)) = rev(LK(i)); y = NUS(sobol1(i)) =
   * rev(LK(rev(sobol1(i)))) — same values as the textbook form, fewer reversals */
  uint32_t i = reverse_bits(laine_karras(s->rev_index, sd[0]));
  uint32_t x = reverse_bits(laine_karras(i, sd[1]));
  uint32_t y = reverse_bits(laine_karras(sobol_dim1_rev(i), sd[2]));
  /* 24 bits so the float is exactly representable and < 1 */
  out[0] = (float)(x >> 8) * (1.0f / 16777216.0f);
  out[1] = (float)(y >> 8) * (1.0f / 16777216.0f);
}

float rt_sampler_1d(rt_sampler *s) {
  float u[2];
  rt_sampler_2d(s, u);
  return u[0];
}
