/* clip.c — keyframe sampling of one channel at an animation time (§4.3): hold first/last,
 * pre/post, linear, step, uniform Catmull-Rom with the neighbour rule, key_frame_lerp_time. */
#include <math.h>

#include "anim_internal.h"

/* Index of the last key with time ≤ t, or -1. */
static int key_before(const scn_keyframe *k, int n, float t) {
  int lo = 0, hi = n - 1, r = -1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (k[mid].time <= t) {
      r = mid;
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  return r;
}

static inline float catmull(float p0, float p1, float p2, float p3, float a) {
  float a2 = a * a, a3 = a2 * a;
  return 0.5f * (2.0f * p1 + (p2 - p0) * a + (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * a2 +
                 (-p0 + 3.0f * p1 - 3.0f * p2 + p3) * a3);
}

void anim_channel_sample(anim_instance *I, const scn_channel *ch, float t, const float this3[3], float out[3],
                         const char *bone) {
  (void)bone;
  const scn_keyframe *k = ch->keys;
  int n = ch->n_keys;
  int b = key_before(k, n, t), a = b + 1;
  if (b < 0) { /* before the first key: hold its pre */
    I->ev.lerp_alpha = 0.0f;
    for (int c = 0; c < 3; c++) out[c] = anim_expr(I, &k[0].pre[c], this3[c]);
    return;
  }
  if (a >= n || k[b].lerp == SCN_LERP_STEP) { /* after the last key, or a step: hold post */
    I->ev.lerp_alpha = 0.0f;
    for (int c = 0; c < 3; c++) out[c] = anim_expr(I, &k[b].post[c], this3[c]);
    return;
  }
  float span = k[a].time - k[b].time;
  float alpha = span > 0.0f ? (t - k[b].time) / span : 0.0f;
  I->ev.lerp_alpha = alpha;
  bool spline = k[b].lerp == SCN_LERP_CATMULLROM || k[a].lerp == SCN_LERP_CATMULLROM;
  if (!spline) {
    for (int c = 0; c < 3; c++) {
      float p1 = anim_expr(I, &k[b].post[c], this3[c]);
      float p2 = anim_expr(I, &k[a].pre[c], this3[c]);
      out[c] = p1 + (p2 - p1) * alpha;
    }
    return;
  }
  /* neighbours: missing, or an end key with distinct pre/post ⇒ duplicate the end point (§4.3) */
  bool has_prev = b - 1 >= 0 && !k[b].has_pre_post;
  bool has_next = a + 1 < n && !k[a].has_pre_post;
  for (int c = 0; c < 3; c++) {
    float p1 = anim_expr(I, &k[b].post[c], this3[c]);
    float p2 = anim_expr(I, &k[a].pre[c], this3[c]);
    float p0 = has_prev ? anim_expr(I, &k[b - 1].post[c], this3[c]) : p1;
    float p3 = has_next ? anim_expr(I, &k[a + 1].pre[c], this3[c]) : p2;
    out[c] = catmull(p0, p1, p2, p3, alpha);
  }
}
