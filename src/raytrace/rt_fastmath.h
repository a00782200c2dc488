/* rt_fastmath — inline polynomial sin/cos/atan2/acos for the sampling hot paths, where libm
 * calls (with their full-range reduction) cost more than the rest of a path vertex. Errors
 * are below 3e-8 absolute (Abramowitz & Stegun 4.4.46 and 4.4.49; Taylor series to the 9th
 * and 8th power on [−π/4, π/4]), i.e. at float rounding level. Not a public header. */
#ifndef MR_RT_FASTMATH_H
#define MR_RT_FASTMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* sin(t·π/2) and cos(t·π/2) for t ≥ 0 in quarter turns (accurate while t is small: a sample
 * u ∈ [0, 1) gives t = 4u exactly). Branch-free and without memory (the selects are bit masks):
 * the quadrant of a random u is unpredictable, and a loop of these over a packet's lanes
 * vectorizes (paths_packet). */
static inline void rt_sincos_quarter(float t, float *s, float *c) {
  int q = (int)(t + 0.5f);
  float x = (t - (float)q) * 1.57079632679489662f, x2 = x * x; /* [−π/4, π/4] */
  float v0 = x * (1.0f + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 + x2 * (1.0f / 362880)))));
  float v1 = 1.0f + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320))));
  /* quadrant q: (sin, cos) = (v0, v1), (v1, −v0), (−v0, −v1), (−v1, v0) */
  uint32_t b0, b1;
  memcpy(&b0, &v0, 4);
  memcpy(&b1, &v1, 4);
  uint32_t odd = 0u - (uint32_t)(q & 1);
  uint32_t sb = (b0 & ~odd) | (b1 & odd), cb = (b1 & ~odd) | (b0 & odd);
  sb ^= (uint32_t)(q & 2) << 30;
  cb ^= (uint32_t)((q ^ (q >> 1)) & 1) << 31;
  memcpy(s, &sb, 4);
  memcpy(c, &cb, 4);
}

/* sin(2πu) and cos(2πu) for any finite u (exact quadrant reduction on the turn fraction). */
static inline void rt_sincos_turn(float u, float *s, float *c) {
  rt_sincos_quarter((u - floorf(u)) * 4.0f, s, c); /* [0, 4] */
}

/* atan(x) for x in [0, 1] (A&S 4.4.49, |error| < 2e-8). */
static inline float rt_atan01(float x) {
  float x2 = x * x;
  float p = 0.0028662257f;
  p = p * x2 - 0.0161657367f;
  p = p * x2 + 0.0429096138f;
  p = p * x2 - 0.0752896400f;
  p = p * x2 + 0.1065626393f;
  p = p * x2 - 0.1420889944f;
  p = p * x2 + 0.1999355085f;
  p = p * x2 - 0.3333314528f;
  p = p * x2 + 1.0f;
  return x * p;
}

/* atan2(y, x) in (−π, π]; (0, 0) gives 0. */
static inline float rt_atan2(float y, float x) {
  float ax = fabsf(x), ay = fabsf(y);
  float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  if (!(mx > 0)) return 0.0f;
  float a = rt_atan01(mn / mx);
  if (ay > ax) a = 1.57079632679489662f - a;
  if (x < 0) a = 3.14159265358979324f - a;
  return y < 0 ? -a : a;
}

/* acos(x), x clamped to [−1, 1] (A&S 4.4.46, |error| < 3e-8). */
static inline float rt_acos(float x) {
  float ax = fabsf(x);
  if (ax > 1.0f) ax = 1.0f;
  float p = -0.0012624911f;
  p = p * ax + 0.0066700901f;
  p = p * ax - 0.0170881256f;
  p = p * ax + 0.0308918810f;
  p = p * ax - 0.0501743046f;
  p = p * ax + 0.0889789874f;
  p = p * ax - 0.2145988016f;
  p = p * ax + 1.5707963050f;
  float r = sqrtf(1.0f - ax) * p;
  return x < 0 ? 3.14159265358979324f - r : r;
}

#endif
