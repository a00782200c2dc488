/* rt_light — lights: lat-long environments (HDR/EXR maps through img_read, or the built-in
 * studio sky tabulated the same way) importance-sampled by luminance × cell solid angle; suns with an
 * angular size (uniform cone); rectangular area lights (geometry in the top scene). */
#define _GNU_SOURCE /* sincosf */
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "img.h"
#include "rt_internal.h"

static float lum(const float *c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

v3 rt_rot_y(v3 d, float deg) {
  float a = deg * (RT_PI / 180.0f), c = cosf(a), s = sinf(a);
  return v3_make(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
}

/* Built-in soft studio sky: bright top, neutral horizon, darker warm floor. */
static void studio_sky(v3 d, float out[3]) {
  float y = d.y;
  const float zen[3] = {1.00f, 1.00f, 1.03f}, hor[3] = {0.62f, 0.64f, 0.68f}, flo[3] = {0.22f, 0.21f, 0.20f};
  if (y >= 0) {
    float t = powf(y, 0.6f);
    for (int k = 0; k < 3; k++) out[k] = hor[k] + (zen[k] - hor[k]) * t;
  } else {
    float t = rt_minf(-y / 0.3f, 1.0f);
    t = t * t * (3 - 2 * t);
    for (int k = 0; k < 3; k++) out[k] = hor[k] + (flo[k] - hor[k]) * t;
  }
}

static v3 latlong_dir(float u, float v) {
  float phi = 2.0f * RT_PI * u, th = RT_PI * v;
  return v3_make(sinf(th) * sinf(phi), cosf(th), -sinf(th) * cosf(phi));
}

/* guide[k] = the last i with cdf[i] <= k/n: a search for u starts there (cut-point method) */
static void build_guide(const float *cdf, int n, int *guide) {
  int i = 0;
  for (int k = 0; k < n; k++) {
    float t = (float)k / (float)n;
    while (i + 1 < n && cdf[i + 1] <= t) i++;
    guide[k] = i;
  }
}

/* How to sample the environment for next-event estimation, and what it gives each axis normal.
 * For a white Lambert surface facing n, unoccluded, the estimator of its outgoing radiance is L(ω)
 * with cosine sampling and L(ω)·cos⁺/(π·p(ω)) with the luminance table p: the second moments are
 * ∫ L² cos⁺/π dω and ∫ L² cos⁺² / (π² p) dω (their means are equal). The table spends samples below
 * the surface's horizon, so on a smooth sky (uniform, the studio gradient) cosine sampling wins;
 * a map with a sun or a bright window concentrates its light and the table wins. Summed over the
 * six axis normals, cell centres, every cell of maps up to 512 columns and a regular subset above. */
static void env_choose_sampling(rt_env *e) {
  static const float axes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  int w = e->w, h = e->h, sx = w > 512 ? w / 512 : 1, sy = h > 256 ? h / 256 : 1;
  double irr[6] = {0}, m_cos = 0, m_tab = 0;
  for (int y = 0; y < h; y += sy) {
    double omega = (2.0 * M_PI / w) * ((double)e->row_cos[y] - e->row_cos[y + 1]) * sx * sy;
    for (int x = 0; x < w; x += sx) {
      v3 d = latlong_dir((x + 0.5f) / w, (y + 0.5f) / h);
      double l = rt_maxf(lum(&e->rgb[((size_t)y * w + x) * 3]), 0), p = e->pdf_cells[(size_t)y * w + x];
      for (int k = 0; k < 6; k++) {
        double c = d.x * axes[k][0] + d.y * axes[k][1] + d.z * axes[k][2];
        if (c <= 0) continue;
        irr[k] += l * c * omega;
        m_cos += l * l * c * M_1_PI * omega;
        if (p > 0) m_tab += l * l * c * c / (M_PI * M_PI * p) * omega;
      }
    }
  }
  for (int k = 0; k < 6; k++) e->axis_irr[k] = (float)irr[k];
  e->cosine = e->uniform || m_cos <= m_tab;
}

static bool env_build_cdf(rt_env *e) {
  int w = e->w, h = e->h;
  e->cdf_rows = calloc((size_t)h + 1, sizeof(float));
  e->cdf_cols = calloc((size_t)h * (w + 1), sizeof(float));
  if (!e->cdf_rows || !e->cdf_cols) return false;
  e->row_cos = malloc(sizeof(float) * ((size_t)h + 1));
  e->pdf_cells = malloc(sizeof(float) * (size_t)w * h);
  if (!e->row_cos || !e->pdf_cells) return false;
  for (int y = 0; y <= h; y++) e->row_cos[y] = y == 0 ? 1.0f : y == h ? -1.0f : (float)cos(M_PI * y / h);
  double total = 0;
  for (int y = 0; y < h; y++) {
    /* a cell's weight is its luminance times its exact solid angle (2π/w)·(cosθ0 − cosθ1) */
    double st = (double)e->row_cos[y] - e->row_cos[y + 1];
    float *c = &e->cdf_cols[(size_t)y * (w + 1)];
    double row = 0;
    c[0] = 0;
    for (int x = 0; x < w; x++) {
      float l = lum(&e->rgb[((size_t)y * w + x) * 3]);
      row += (double)(rt_maxf(l, 0) + 1e-6f) * st;
      c[x + 1] = (float)row;
    }
    for (int x = 1; x <= w; x++) c[x] = row > 0 ? (float)(c[x] / row) : (float)x / w;
    c[w] = 1.0f;
    total += row;
    e->cdf_rows[y + 1] = (float)total;
  }
  /* the upper hemisphere's cosine-weighted integral of the (piecewise-constant) map:
   * ∫ cosθ sinθ dθ over a row = (sin²θ1 − sin²θ0)/2, rows clipped at the horizon */
  double up = 0;
  for (int y = 0; y < h; y++) {
    double t0 = M_PI * y / h, t1 = M_PI * (y + 1) / h;
    if (t0 >= M_PI / 2) break;
    if (t1 > M_PI / 2) t1 = M_PI / 2;
    double rw = (sin(t1) * sin(t1) - sin(t0) * sin(t0)) / 2 * (2 * M_PI / w), row = 0;
    for (int x = 0; x < w; x++) row += rt_maxf(lum(&e->rgb[((size_t)y * w + x) * 3]), 0);
    up += rw * row;
  }
  e->upper_irradiance = up;
  for (int y = 1; y <= h; y++) e->cdf_rows[y] = total > 0 ? (float)(e->cdf_rows[y] / total) : (float)y / h;
  e->cdf_rows[h] = 1.0f;
  /* solid-angle pdf of each cell: P(cell) / Ω(cell), constant inside it */
  for (int y = 0; y < h; y++) {
    float py = e->cdf_rows[y + 1] - e->cdf_rows[y];
    const float *c = &e->cdf_cols[(size_t)y * (w + 1)];
    double omega = (2.0 * M_PI / w) * ((double)e->row_cos[y] - e->row_cos[y + 1]);
    for (int x = 0; x < w; x++)
      e->pdf_cells[(size_t)y * w + x] = omega > 0 ? (float)((double)py * (c[x + 1] - c[x]) / omega) : 0.0f;
  }
  e->total = (float)total;
  /* a map constant along each row (the studio sky, uniform skies): a lookup needs only the row */
  e->rows_only = true;
  for (int y = 0; y < h && e->rows_only; y++)
    for (int x = 1; x < w && e->rows_only; x++)
      e->rows_only = memcmp(&e->rgb[((size_t)y * w + x) * 3], &e->rgb[(size_t)y * w * 3], sizeof(float) * 3) == 0;
  /* row_guide[b]: the row of cosθ = the top of bin b (−1 + 2(b + 1)/G), the fewest boundaries in it */
  for (int b = 0; b < RT_ROW_GUIDE; b++) {
    float top = -1.0f + 2.0f * (float)(b + 1) / (float)RT_ROW_GUIDE;
    int r = 0;
    while (r + 1 < h && top < e->row_cos[r + 1]) r++;
    e->row_guide[b] = r;
  }
  env_choose_sampling(e);
  e->guide_rows = malloc(sizeof(int) * (size_t)h);
  e->guide_cols = malloc(sizeof(int) * (size_t)h * w);
  if (!e->guide_rows || !e->guide_cols) return false;
  build_guide(e->cdf_rows, h, e->guide_rows);
  for (int y = 0; y < h; y++) build_guide(&e->cdf_cols[(size_t)y * (w + 1)], w, &e->guide_cols[(size_t)y * w]);
  return true;
}

static int cdf_find(const float *cdf, const int *guide, int n, float u) {
  int k = (int)(u * (float)n);
  int i = guide[k < 0 ? 0 : k >= n ? n - 1 : k];
  while (i + 1 < n && cdf[i + 1] <= u) i++;
  return i;
}

/* The direction's lat-long position in the unrotated map, through the frame's rotation. */
static void env_dir_uv(const rt_env *e, v3 d, float *u, float *v) {
  float x = e->rot_c * d.x - e->rot_s * d.z, z = e->rot_s * d.x + e->rot_c * d.z; /* rt_rot_y(d, −rot) */
  float phi = rt_atan2(x, -z);
  if (phi < 0) phi += 2.0f * RT_PI;
  *u = phi * (0.5f * RT_INV_PI);
  *v = rt_acos(d.y) * RT_INV_PI;
}

void rt_env_set_rotation(rt_env *e, float rot_deg) {
  float a = (rot_deg + e->rot_deg) * (RT_PI / 180.0f);
  e->rot_c = cosf(a), e->rot_s = sinf(a);
}

static void env_cell(const rt_env *e, v3 dir, int *x, int *y) {
  float u, v;
  env_dir_uv(e, dir, &u, &v);
  float fx = u * (float)e->w, fy = v * (float)e->h;
  *x = fx >= 0 ? (fx < (float)e->w ? (int)fx : e->w - 1) : 0; /* NaN → 0 */
  *y = fy >= 0 ? (fy < (float)e->h ? (int)fy : e->h - 1) : 0;
}

v3 rt_env_eval_cell(const rt_env *e, v3 dir) {
  int x, y;
  env_cell(e, dir, &x, &y);
  const float *c = &e->rgb[((size_t)y * e->w + x) * 3];
  return v3_make(c[0], c[1], c[2]);
}

float rt_env_pdf(const rt_env *e, v3 dir) {
  int x, y;
  env_cell(e, dir, &x, &y);
  return e->pdf_cells[(size_t)y * e->w + x];
}

v3 rt_env_eval_pdf(const rt_env *e, v3 dir, float *pdf) {
  if (!pdf) return rt_env_eval(e, dir);
  int x, y;
  env_cell(e, dir, &x, &y);
  *pdf = e->pdf_cells[(size_t)y * e->w + x];
  const float *c = &e->rgb[((size_t)y * e->w + x) * 3];
  return v3_make(c[0], c[1], c[2]);
}

v3 rt_env_sample(const rt_env *e, const float u[2], v3 *dir, float *pdf) {
  int y = cdf_find(e->cdf_rows, e->guide_rows, e->h, u[1]);
  float r0 = e->cdf_rows[y], r1 = e->cdf_rows[y + 1];
  float fy = r1 > r0 ? (u[1] - r0) / (r1 - r0) : 0.5f;
  const float *c = &e->cdf_cols[(size_t)y * (e->w + 1)];
  int x = cdf_find(c, &e->guide_cols[(size_t)y * e->w], e->w, u[0]);
  float fx = c[x + 1] > c[x] ? (u[0] - c[x]) / (c[x + 1] - c[x]) : 0.5f;
  fx = rt_minf(rt_maxf(fx, 0), 0.999999f), fy = rt_minf(rt_maxf(fy, 0), 0.999999f);
  /* uniform in φ and in cosθ inside the cell: uniform in its solid angle */
  float uu = (x + fx) / e->w;
  float ct = e->row_cos[y] - fy * (e->row_cos[y] - e->row_cos[y + 1]);
  float st = sqrtf(rt_maxf(0.0f, 1.0f - ct * ct)), sp, cp;
  rt_sincos_turn(uu, &sp, &cp); /* φ = 2π·uu */
  v3 d = v3_make(st * sp, ct, -st * cp);
  *dir = v3_make(e->rot_c * d.x + e->rot_s * d.z, d.y, -e->rot_s * d.x + e->rot_c * d.z); /* rt_rot_y(d, rot) */
  *pdf = e->pdf_cells[(size_t)y * e->w + x];
  const float *px = &e->rgb[((size_t)y * e->w + x) * 3];
  return v3_make(px[0], px[1], px[2]);
}

static bool env_load(rt_env *e, const scn_light *l, mr_diags *diags) {
  v3 scale = v3_scale(v3_from(l->color), l->intensity);
  e->rot_deg = l->env_rotation_deg;
  if (l->env_map && !l->env_map[0]) { /* uniform */
    e->w = 32, e->h = 16;
    e->rgb = malloc(sizeof(float) * 3 * 512);
    if (!e->rgb) return false;
    for (int i = 0; i < 512; i++) e->rgb[i * 3] = scale.x, e->rgb[i * 3 + 1] = scale.y, e->rgb[i * 3 + 2] = scale.z;
    e->uniform = true, e->value = scale;
    return env_build_cdf(e);
  }
  if (!l->env_map) {
    e->w = 64, e->h = 32; /* a smooth gradient: coarse is enough */
    e->rgb = malloc(sizeof(float) * 3 * (size_t)e->w * e->h);
    if (!e->rgb) return false;
    for (int y = 0; y < e->h; y++)
      for (int x = 0; x < e->w; x++) {
        float *c = &e->rgb[((size_t)y * e->w + x) * 3];
        studio_sky(latlong_dir((x + 0.5f) / e->w, (y + 0.5f) / e->h), c);
        c[0] *= scale.x, c[1] *= scale.y, c[2] *= scale.z;
      }
    return env_build_cdf(e);
  }
  img_buf b;
  memset(&b, 0, sizeof b);
  char err[512] = "";
  const char *ext = strrchr(l->env_map, '.');
  bool lin = !(ext && (strcasecmp(ext, ".exr") == 0 || strcasecmp(ext, ".hdr") == 0));
  if (!img_read(l->env_map, lin, &b, err, sizeof err) || b.width <= 0 || b.height <= 0 || b.nchannels <= 0) {
    mr_loc loc = {.file = l->env_map};
    mr_error(diags, RT_E_ENV_MAP, &loc, "environment map cannot be read as an image: %s", err[0] ? err : "no pixels");
    img_buf_free(&b);
    return false;
  }
  e->w = b.width, e->h = b.height;
  e->rgb = malloc(sizeof(float) * 3 * (size_t)e->w * e->h);
  if (!e->rgb) {
    img_buf_free(&b);
    return false;
  }
  for (size_t i = 0; i < (size_t)e->w * e->h; i++) {
    const float *p = &b.data[i * b.nchannels];
    float r = p[0], g = b.nchannels >= 3 ? p[1] : p[0], bl = b.nchannels >= 3 ? p[2] : p[0];
    float c[3] = {r * scale.x, g * scale.y, bl * scale.z};
    for (int k = 0; k < 3; k++) e->rgb[i * 3 + k] = isfinite(c[k]) && c[k] > 0 ? c[k] : 0;
  }
  img_buf_free(&b);
  return env_build_cdf(e);
}

static bool add_light(rt_renderer *r, const scn_light *l, mr_diags *diags) {
  rt_light *L = &r->lights[r->n_lights];
  memset(L, 0, sizeof *L);
  L->kind = l->kind;
  L->geom_id = RTC_INVALID_GEOMETRY_ID;
  v3 col = v3_scale(v3_from(l->color), l->intensity);
  if (l->kind == SCN_LIGHT_ENV) {
    if (!env_load(&L->env, l, diags)) return false;
  } else if (l->kind == SCN_LIGHT_SUN) {
    L->dir = v3_norm(v3_from(l->direction));
    if (!(v3_len(L->dir) > 0)) L->dir = v3_make(0, 1, 0);
    float half = rt_maxf(l->angle_deg, 0.05f) * 0.5f * (RT_PI / 180.0f);
    L->cos_max = cosf(half);
    float omega = 2.0f * RT_PI * (1.0f - L->cos_max);
    L->radiance = v3_scale(col, 1.0f / omega); /* intensity = irradiance at normal incidence */
  } else {
    L->p = v3_from(l->position), L->u = v3_from(l->u), L->v = v3_from(l->v);
    v3 c = v3_cross(L->u, L->v);
    L->area = v3_len(c);
    if (!(L->area > 0)) {
      mr_error(diags, RT_E_OPTIONS, NULL, "rect light with zero area");
      return false;
    }
    L->n = v3_scale(c, 1.0f / L->area);
    L->radiance = col;
    RTCGeometry g = rtcNewGeometry(r->device, RTC_GEOMETRY_TYPE_QUAD);
    float *vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, sizeof(float) * 3, 4);
    unsigned *ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, sizeof(unsigned) * 4, 1);
    if (!vb || !ib) {
      rtcReleaseGeometry(g);
      return false;
    }
    v3 q[4] = {L->p, v3_add(L->p, L->u), v3_add(v3_add(L->p, L->u), L->v), v3_add(L->p, L->v)};
    for (int k = 0; k < 4; k++) vb[k * 3] = q[k].x, vb[k * 3 + 1] = q[k].y, vb[k * 3 + 2] = q[k].z;
    for (int k = 0; k < 4; k++) ib[k] = (unsigned)k;
    rtcCommitGeometry(g);
    L->geom_id = rtcAttachGeometry(r->top, g);
    rtcReleaseGeometry(g);
  }
  r->n_lights++;
  return true;
}

bool rt_lights_create(rt_renderer *r, const scn_light *lights, int n, mr_diags *diags) {
  scn_light defaults[2];
  if (n == 0) {
    /* the default studio: soft sky + a soft key sun from the upper left of the default view */
    memset(defaults, 0, sizeof defaults);
    defaults[0].kind = SCN_LIGHT_ENV;
    defaults[0].color[0] = defaults[0].color[1] = defaults[0].color[2] = 1;
    defaults[0].intensity = 0.9f;
    defaults[1].kind = SCN_LIGHT_SUN;
    defaults[1].color[0] = 1.0f, defaults[1].color[1] = 0.96f, defaults[1].color[2] = 0.9f;
    defaults[1].intensity = 2.2f;
    float az = -25.0f * (RT_PI / 180.0f), el = 52.0f * (RT_PI / 180.0f);
    defaults[1].direction[0] = sinf(az) * cosf(el);
    defaults[1].direction[1] = sinf(el);
    defaults[1].direction[2] = cosf(az) * cosf(el);
    defaults[1].angle_deg = 9.0f;
    lights = defaults;
    n = 2;
  }
  r->lights = calloc((size_t)n, sizeof(rt_light));
  if (!r->lights) return false;
  for (int i = 0; i < n; i++)
    if (!add_light(r, &lights[i], diags)) return false;
  return true;
}

void rt_lights_destroy(rt_renderer *r) {
  for (int i = 0; i < r->n_lights; i++) {
    free(r->lights[i].env.rgb);
    free(r->lights[i].env.cdf_rows);
    free(r->lights[i].env.cdf_cols);
    free(r->lights[i].env.guide_rows);
    free(r->lights[i].env.guide_cols);
    free(r->lights[i].env.row_cos);
    free(r->lights[i].env.pdf_cells);
  }
  free(r->lights);
  r->lights = NULL;
  r->n_lights = 0;
}
