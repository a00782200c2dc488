/* rt_mesh — per-frame mesh building: every visible cube face of every visible bone of every
 * layer of one entity, posed by entity_to_world · bone world matrix, into shared quad
 * buffers (grow-only per entity slot, so no allocation per cube or per frame once warm). */
#include <stdlib.h>
#include <string.h>

#include "geometry.h"
#include "rt_internal.h"

static void mat_mul(const float a[16], const float b[16], float out[16]) {
  float r[16];
  for (int c = 0; c < 4; c++)
    for (int rr = 0; rr < 4; rr++) {
      float s = 0;
      for (int k = 0; k < 4; k++) s += a[k * 4 + rr] * b[c * 4 + k];
      r[c * 4 + rr] = s;
    }
  memcpy(out, r, sizeof r);
}

static v3 xform_point(const float m[16], const float p[3]) {
  return v3_make(m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
                 m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]);
}
static v3 xform_dir(const float m[16], const float d[3]) {
  return v3_make(m[0] * d[0] + m[4] * d[1] + m[8] * d[2], m[1] * d[0] + m[5] * d[1] + m[9] * d[2],
                 m[2] * d[0] + m[6] * d[1] + m[10] * d[2]);
}

static bool kind_needs_alpha(int kind) {
  return kind == ANIM_MAT_ALPHATEST || kind == ANIM_MAT_ALPHATEST_CHANGE_COLOR || kind == ANIM_MAT_MULTITEXTURE ||
         kind == ANIM_MAT_EMISSIVE_ALPHA || kind == ANIM_MAT_ALPHABLEND || kind == ANIM_MAT_ADDITIVE;
}

/* A texel coordinate as int without undefined behaviour: huge, infinite or NaN UVs (from a
 * file or from uv_anim Molang) saturate at ±2^30 instead of overflowing the cast. */
static int32_t texel_index(float x) {
  if (!(x > -1073741824.0f)) return -1073741824;
  if (x > 1073741824.0f) return 1073741824;
  return (int32_t)x;
}

/* True when every texel of the rectangle passes the kind's alpha rule, so the face can go
 * into the unfiltered geometry (most vanilla faces: their texels are all opaque). */
static bool rect_all_pass(const scn_texture *t, const rt_quad *q) {
  if (!t || !t->image.rgba) return true;
  int k = q->kind;
  if (k == ANIM_MAT_ADDITIVE) return false;
  float thr = k == ANIM_MAT_EMISSIVE_ALPHA ? 0.5f / 255.0f : k == ANIM_MAT_ALPHABLEND ? 0.999f : 0.5f;
  int w = t->image.width, h = t->image.height;
  /* texels wrap: a rectangle wider or taller than the image covers every column / row once */
  int64_t x0 = q->tex_min[0], x1 = q->tex_max[0], y0 = q->tex_min[1], y1 = q->tex_max[1];
  if (x1 - x0 + 1 >= w) x0 = 0, x1 = w - 1;
  if (y1 - y0 + 1 >= h) y0 = 0, y1 = h - 1;
  for (int64_t y = y0; y <= y1; y++) {
    int yy = (int)(((y % h) + h) % h);
    for (int64_t x = x0; x <= x1; x++) {
      int xx = (int)(((x % w) + w) % w);
      if (t->image.rgba[((size_t)yy * w + xx) * 4 + 3] < thr) return false;
    }
  }
  return true;
}

static bool slot_reserve(rt_slot *s, int n) {
  if (n <= s->cap) return true;
  int cap = s->cap ? s->cap : 64;
  while (cap < n) cap *= 2;
  void *v = realloc(s->verts, sizeof(float[4]) * 4 * (size_t)cap);
  if (!v) return false;
  s->verts = v;
  void *t = realloc(s->idx, sizeof(uint32_t[4]) * (size_t)cap);
  if (!t) return false;
  s->idx = t;
  void *q = realloc(s->quads, sizeof(rt_quad) * (size_t)cap);
  if (!q) return false;
  s->quads = q;
  /* indices never change for a given quad: 4q .. 4q+3 */
  for (int i = s->cap; i < cap; i++)
    for (int k = 0; k < 4; k++) s->idx[i][k] = (uint32_t)i * 4 + (uint32_t)k;
  s->cap = cap;
  return true;
}

static bool scratch_reserve(rt_slot *s, int n) {
  if (n <= s->fcap) return true;
  int cap = s->fcap ? s->fcap : 64;
  while (cap < n) cap *= 2;
  void *v = realloc(s->fverts, sizeof(float[4]) * 4 * (size_t)cap);
  if (!v) return false;
  s->fverts = v;
  void *q = realloc(s->fquads, sizeof(rt_quad) * (size_t)cap);
  if (!q) return false;
  s->fquads = q;
  s->fcap = cap;
  return true;
}

static void put_corners(float (*dst)[4], const v3 c[4]) {
  for (int k = 0; k < 4; k++) dst[k][0] = c[k].x, dst[k][1] = c[k].y, dst[k][2] = c[k].z, dst[k][3] = 0;
}

/* Appends a quad to the plain (at = n_plain) or the filtered scratch list. */
static bool push_quad(rt_slot *s, bool filtered, const rt_quad *q, const v3 c[4]) {
  if (filtered) {
    if (!scratch_reserve(s, s->n_quads - s->n_plain + 1)) return false;
    int at = s->n_quads - s->n_plain;
    s->fquads[at] = *q;
    put_corners(&s->fverts[at * 4], c);
  } else {
    if (!slot_reserve(s, s->n_plain + 1)) return false;
    s->quads[s->n_plain] = *q;
    put_corners(&s->verts[s->n_plain * 4], c);
    s->n_plain++;
  }
  s->n_quads++;
  return true;
}

/* Cut-out faces without a filter function: a face whose texels either pass or fail a fixed
 * alpha threshold (alpha test, emissive-alpha, multitexture) is covered exactly by its
 * passing texels, so it is emitted as rectangles of those texels (greedy: each grows right,
 * then down) — plain quads that rays never stop for. Only for small faces with few
 * rectangles (long slivers across a tilted face overlap in their bounding boxes and slow
 * traversal more than the filter calls they save: 8 is the measured sweet spot on the
 * bench mob); true when done, false to keep the face as one filtered quad. */
#define RT_CUT_MAX_SIDE 32
#define RT_CUT_MAX_RECTS 8
static bool cut_out(rt_slot *s, const scn_texture *t, const rt_quad *q, const v3 c[4], bool *oom) {
  int k = q->kind;
  if (!t || !t->image.rgba || (q->flags & RT_QF_CULL)) return false;
  if (k != ANIM_MAT_ALPHATEST && k != ANIM_MAT_ALPHATEST_CHANGE_COLOR && k != ANIM_MAT_MULTITEXTURE &&
      k != ANIM_MAT_EMISSIVE_ALPHA)
    return false;
  float thr = k == ANIM_MAT_EMISSIVE_ALPHA ? 0.5f / 255.0f : 0.5f;
  int w = t->image.width, h = t->image.height;
  int x0 = q->tex_min[0], y0 = q->tex_min[1];
  int64_t nx64 = (int64_t)q->tex_max[0] - x0 + 1, ny64 = (int64_t)q->tex_max[1] - y0 + 1; /* saturated UVs: ±2^30 */
  if (nx64 < 1 || ny64 < 1 || nx64 > RT_CUT_MAX_SIDE || ny64 > RT_CUT_MAX_SIDE || nx64 > w || ny64 > h) return false;
  int nx = (int)nx64, ny = (int)ny64;
  /* the face's UV map: uv(a, b) = uv0 + a·e1 + b·e2, inverted for the rectangles' corners */
  float e1u = q->uv[1][0] - q->uv[0][0], e1v = q->uv[1][1] - q->uv[0][1];
  float e2u = q->uv[3][0] - q->uv[0][0], e2v = q->uv[3][1] - q->uv[0][1];
  float det = e1u * e2v - e1v * e2u;
  if (!(fabsf(det) > 1e-12f)) return false;
  float umin = rt_minf(rt_minf(q->uv[0][0], q->uv[1][0]), rt_minf(q->uv[2][0], q->uv[3][0]));
  float umax = rt_maxf(rt_maxf(q->uv[0][0], q->uv[1][0]), rt_maxf(q->uv[2][0], q->uv[3][0]));
  float vmin = rt_minf(rt_minf(q->uv[0][1], q->uv[1][1]), rt_minf(q->uv[2][1], q->uv[3][1]));
  float vmax = rt_maxf(rt_maxf(q->uv[0][1], q->uv[1][1]), rt_maxf(q->uv[2][1], q->uv[3][1]));
  uint8_t pass[RT_CUT_MAX_SIDE * RT_CUT_MAX_SIDE];
  for (int y = 0; y < ny; y++) {
    int yy = ((y0 + y) % h + h) % h;
    for (int x = 0; x < nx; x++) {
      int xx = ((x0 + x) % w + w) % w;
      pass[y * nx + x] = t->image.rgba[((size_t)yy * w + xx) * 4 + 3] >= thr;
    }
  }
  /* greedy rectangles, counted first so a face either goes whole or not at all */
  int rect[RT_CUT_MAX_RECTS][4], nr = 0;
  for (int y = 0; y < ny; y++)
    for (int x = 0; x < nx; x++) {
      if (!pass[y * nx + x]) continue;
      int rw = 1, rh = 1;
      while (x + rw < nx && pass[y * nx + x + rw]) rw++;
      for (bool grow = true; grow && y + rh < ny; rh += grow) {
        for (int i = 0; i < rw; i++) grow = grow && pass[(y + rh) * nx + x + i];
        if (!grow) break;
      }
      if (nr == RT_CUT_MAX_RECTS) return false;
      rect[nr][0] = x, rect[nr][1] = y, rect[nr][2] = rw, rect[nr][3] = rh;
      nr++;
      for (int j = 0; j < rh; j++) memset(&pass[(y + j) * nx + x], 0, (size_t)rw);
    }
  v3 o = c[0], ea = v3_sub(c[1], c[0]), eb = v3_sub(c[3], c[0]);
  for (int i = 0; i < nr; i++) {
    /* the rectangle's UV bounds; rows and columns on the face's border reach its UV border
     * (the texel lookup clamps there) */
    int ax = rect[i][0], ay = rect[i][1], bx = ax + rect[i][2], by = ay + rect[i][3];
    float u0 = ax == 0 ? umin : (float)(x0 + ax) / (float)w, u1 = bx == nx ? umax : (float)(x0 + bx) / (float)w;
    float v0 = ay == 0 ? vmin : (float)(y0 + ay) / (float)h, v1 = by == ny ? vmax : (float)(y0 + by) / (float)h;
    const float cu[4] = {u0, u1, u1, u0}, cv[4] = {v0, v0, v1, v1};
    rt_quad sq = *q;
    v3 sc[4];
    for (int j = 0; j < 4; j++) {
      float du = cu[j] - q->uv[0][0], dv = cv[j] - q->uv[0][1];
      float a = (du * e2v - dv * e2u) / det, b = (e1u * dv - e1v * du) / det;
      sc[j] = v3_add(o, v3_add(v3_scale(ea, a), v3_scale(eb, b)));
      sq.uv[j][0] = cu[j], sq.uv[j][1] = cv[j];
    }
    /* lookups stay on this rectangle's own (passing) texels */
    sq.tex_min[0] = x0 + ax, sq.tex_max[0] = x0 + bx - 1;
    sq.tex_min[1] = y0 + ay, sq.tex_max[1] = y0 + by - 1;
    sq.flags &= (uint8_t)~RT_QF_FILTER;
    if (!push_quad(s, false, &sq, sc)) {
      *oom = true;
      return true;
    }
  }
  return true;
}

bool rt_mesh_build(rt_slot *s, const anim_frame *f) {
  /* upper bound: 6 faces per cube of every visible bone */
  int ub = 0;
  for (int l = 0; l < f->n_layers; l++) {
    const anim_layer *L = &f->layers[l];
    if (!L->geometry || !L->bones) continue;
    for (int b = 0; b < L->geometry->n_bones; b++)
      if (L->bones[b].visible) ub += 6 * L->geometry->bones[b].n_cubes;
  }
  s->frame = f;
  s->n_quads = s->n_plain = 0;
  if (!slot_reserve(s, ub > 0 ? ub : 1)) return false;
  for (int l = 0; l < f->n_layers; l++) {
    const anim_layer *L = &f->layers[l];
    const geo_model *g = L->geometry;
    if (!g || !L->bones) continue;
    const scn_texture *tex0 = L->n_textures > 0 ? L->textures[0] : NULL;
    int tw = tex0 && tex0->image.rgba ? tex0->image.width : 1, th = tex0 && tex0->image.rgba ? tex0->image.height : 1;
    for (int b = 0; b < g->n_bones; b++) {
      const anim_bone *ab = &L->bones[b];
      const geo_bone *gb = &g->bones[b];
      if (!ab->visible || gb->n_cubes == 0) continue;
      float m[16];
      mat_mul(f->entity_to_world, ab->world, m);
      int kind = ANIM_MAT_ALPHATEST;
      bool mat_cull = false; /* the material culls back faces (§9: entity, emissive, change colour) */
      if (ab->material >= 0 && ab->material < L->n_materials) {
        kind = (int)L->materials[ab->material].kind;
        mat_cull = L->materials[ab->material].cull_back;
      }
      if (kind < 0 || kind >= ANIM_MAT_KINDS) kind = ANIM_MAT_ALPHATEST;
      for (int ci = gb->first_cube; ci < gb->first_cube + gb->n_cubes; ci++) {
        const geo_cube *c = &g->cubes[ci];
        bool plane = false;
        for (int k = 0; k < 3; k++)
          if (c->size[k] + 2 * c->inflate <= 1e-6f) plane = true;
        for (int fi = 0; fi < GEO_FACES; fi++) {
          float pos[4][3], uv[4][2], nb[3];
          if (!geo_cube_face_b(g, gb, c, (geo_face_id)fi, pos, uv, nb)) continue;
          v3 cw[4];
          for (int k = 0; k < 4; k++) cw[k] = xform_point(m, pos[k]);
          v3 gn = v3_cross(v3_sub(cw[1], cw[0]), v3_sub(cw[3], cw[0]));
          float len = v3_len(gn);
          if (!(len > 1e-12f)) continue; /* zero-area face (the thin sides of a plane) */
          gn = v3_scale(gn, 1.0f / len);
          if (v3_dot(gn, xform_dir(m, nb)) < 0) gn = v3_scale(gn, -1.0f);
          rt_quad q;
          memset(&q, 0, sizeof q);
          float umin = 1e30f, umax = -1e30f, vmin = 1e30f, vmax = -1e30f;
          for (int k = 0; k < 4; k++) {
            q.uv[k][0] = uv[k][0] * L->uv_scale[0] + L->uv_offset[0];
            q.uv[k][1] = uv[k][1] * L->uv_scale[1] + L->uv_offset[1];
            umin = fminf(umin, q.uv[k][0]), umax = fmaxf(umax, q.uv[k][0]);
            vmin = fminf(vmin, q.uv[k][1]), vmax = fmaxf(vmax, q.uv[k][1]);
          }
          q.tex_min[0] = texel_index(floorf(umin * tw + 1e-3f));
          q.tex_max[0] = texel_index(ceilf(umax * tw - 1e-3f)) - 1;
          q.tex_min[1] = texel_index(floorf(vmin * th + 1e-3f));
          q.tex_max[1] = texel_index(ceilf(vmax * th - 1e-3f)) - 1;
          if (q.tex_max[0] < q.tex_min[0]) q.tex_max[0] = q.tex_min[0];
          if (q.tex_max[1] < q.tex_min[1]) q.tex_max[1] = q.tex_min[1];
          q.n[0] = gn.x, q.n[1] = gn.y, q.n[2] = gn.z;
          q.layer = (uint16_t)l;
          q.bone = (int16_t)b;
          q.kind = (uint8_t)kind;
          /* a plane's two coincident faces are one-sided, so each side shows its own texture; a
           * plane with one face (per-face UV: arrow, fireball, experience orb) shows it from both
           * sides, unless its material culls back faces as the game does */
          bool one_sided = false;
          if (plane) {
            float opos[4][3], ouv[4][2], onb[3];
            one_sided = mat_cull || geo_cube_face_b(g, gb, c, (geo_face_id)(fi ^ 1), opos, ouv, onb);
            q.flags |= RT_QF_PLANE | (one_sided ? RT_QF_CULL : 0);
          }
          bool filt = one_sided || (kind_needs_alpha(kind) && !rect_all_pass(tex0, &q));
          if (filt) q.flags |= RT_QF_FILTER;
          bool oom = false;
          if (filt && cut_out(s, tex0, &q, cw, &oom)) {
            if (oom) return false;
            continue;
          }
          if (!push_quad(s, filt, &q, cw)) return false;
        }
      }
    }
  }
  /* the filtered quads go behind the plain ones, in build order */
  int np = s->n_plain, nf = s->n_quads - s->n_plain;
  if (!slot_reserve(s, np + nf)) return false;
  if (nf > 0) { /* fquads may still be NULL when no frame had filtered quads */
    memcpy(&s->quads[np], s->fquads, sizeof(rt_quad) * (size_t)nf);
    memcpy(s->verts[np * 4], s->fverts, sizeof(float[4]) * 4 * (size_t)nf);
  }
  return true;
}
