/* rt_scene — the renderer object: options, the Embree device (error callback →
 * diagnostics), the top scene (static ground and rect lights built once; the first entity's
 * quads, one instance per further entity), entity geometry rebuilt (LOW quality) or refit
 * every frame, and the filter
 * function that gives alpha test, stochastic blend and one-sided planes to every ray kind. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "parallel.h"
#include "rt_internal.h"

void rt_options_defaults(rt_options *o) {
  memset(o, 0, sizeof *o);
  o->width = o->height = 512;
  o->spp = 64;
  o->max_depth = 6;
  o->rr_depth = 3;
  o->look = RT_LOOK_PATH;
  o->filter_radius = 1.0f;
  o->ground = true;
  o->shadow_catcher = true;
  o->ground_albedo[0] = o->ground_albedo[1] = o->ground_albedo[2] = 0.8f;
}

void rt_options_from_scene(rt_options *o, const scn_render_settings *s) {
  o->width = s->width, o->height = s->height;
  o->spp = s->spp;
  o->max_depth = s->max_depth;
  o->look = s->look == SCN_LOOK_GAME ? RT_LOOK_GAME : RT_LOOK_PATH;
  o->seed = s->seed;
  o->clamp = s->clamp;
  o->ground = s->ground;
  o->shadow_catcher = s->shadow_catcher;
  o->exposure = s->exposure;
}

void rt_embree_error(void *user, enum RTCError code, const char *str) {
  rt_renderer *r = user;
  pthread_mutex_lock(&r->diag_lock);
  r->embree_errors++;
  if (r->diags) mr_error(r->diags, RT_E_EMBREE, NULL, "Embree error %d: %s", (int)code, str ? str : "");
  pthread_mutex_unlock(&r->diag_lock);
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* Records what a top-scene geometry id stands for (slot·4 + 0 instance, 1 plain, 2 filtered). */
static bool top_map_set(rt_renderer *r, unsigned id, int v) {
  if ((int)id >= r->top_map_n) {
    int nn = (int)id * 2 + 8;
    int *m = realloc(r->top_map, sizeof(int) * (size_t)nn);
    if (!m) return false;
    for (int k = r->top_map_n; k < nn; k++) m[k] = -1;
    r->top_map = m;
    r->top_map_n = nn;
  }
  r->top_map[id] = v;
  return true;
}

static bool slot_init(rt_renderer *r, rt_slot *s, int index) {
  memset(s, 0, sizeof *s);
  s->r = r;
  s->index = index;
  bool flat = index == 0;
  if (!flat) {
    s->scene = rtcNewScene(r->device);
    rtcSetSceneFlags(s->scene, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(s->scene, RTC_BUILD_QUALITY_LOW);
  }
  bool ok = true;
  for (int k = 0; k < 2; k++) {
    s->geom[k] = rtcNewGeometry(r->device, RTC_GEOMETRY_TYPE_QUAD);
    rtcSetGeometryBuildQuality(s->geom[k], s->scene ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
    rtcSetGeometryUserData(s->geom[k], s);
    if (k == 1) { /* the filter of the renderer's kernel copy (rt_isa.c) */
      RTCFilterFunctionN filter = rt_quad_filter;
#ifdef MR_RT_HAVE_V3
      if (r->isa == RT_ISA_X86_64_V3) filter = rt_quad_filter_v3;
#endif
      rtcSetGeometryIntersectFilterFunction(s->geom[k], filter);
      rtcSetGeometryOccludedFilterFunction(s->geom[k], filter);
    }
    rtcDisableGeometry(s->geom[k]);
    s->geom_id[k] = rtcAttachGeometry(flat ? r->top : s->scene, s->geom[k]);
    if (flat) ok = ok && top_map_set(r, s->geom_id[k], index * 4 + 1 + k);
  }
  s->inst_id = RTC_INVALID_GEOMETRY_ID;
  if (!flat) {
    s->instance = rtcNewGeometry(r->device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(s->instance, s->scene);
    const float id[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(s->instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, id);
    rtcDisableGeometry(s->instance);
    rtcCommitGeometry(s->instance);
    s->inst_id = rtcAttachGeometry(r->top, s->instance);
    ok = ok && top_map_set(r, s->inst_id, index * 4);
  }
  s->built_quads = s->built_plain = -1;
  return ok;
}

static void slot_fini(rt_renderer *r, rt_slot *s) {
  if (s->instance) rtcDetachGeometry(r->top, s->inst_id);
  for (int k = 0; k < 2; k++) {
    if (!s->geom[k]) continue;
    if (!s->scene) rtcDetachGeometry(r->top, s->geom_id[k]);
    rtcReleaseGeometry(s->geom[k]);
  }
  if (s->instance) rtcReleaseGeometry(s->instance);
  if (s->scene) rtcReleaseScene(s->scene);
  free(s->verts);
  free(s->idx);
  free(s->quads);
}

/* Enables or disables what makes a slot visible in the top scene. */
static void slot_show(rt_slot *s, bool on) {
  if (s->instance) {
    if (on) rtcEnableGeometry(s->instance);
    else rtcDisableGeometry(s->instance);
    rtcCommitGeometry(s->instance);
  } else if (!on) {
    for (int k = 0; k < 2; k++) rtcDisableGeometry(s->geom[k]);
  }
}

/* Commits one entity's posed buffers: refit when the topology is what the BVH holds. */
static bool slot_commit(rt_slot *s, bool *refit) {
  int nv = s->n_quads * 4;
  bool same = s->r->o.refit && s->n_quads == s->built_quads && s->n_plain == s->built_plain;
  *refit = same;
  for (int k = 0; k < 2; k++) {
    int first = k == 0 ? 0 : s->n_plain, count = k == 0 ? s->n_plain : s->n_quads - s->n_plain;
    RTCGeometry g = s->geom[k];
    if (count == 0) {
      rtcDisableGeometry(g);
      continue;
    }
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, s->verts, 0, sizeof(float[4]),
                               (size_t)nv);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, s->idx,
                               sizeof(uint32_t[4]) * (size_t)first, sizeof(uint32_t[4]), (size_t)count);
    rtcSetGeometryBuildQuality(g, same  ? RTC_BUILD_QUALITY_REFIT
                                  : s->scene ? RTC_BUILD_QUALITY_LOW
                                             : RTC_BUILD_QUALITY_MEDIUM);
    rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcEnableGeometry(g);
    rtcCommitGeometry(g);
  }
  if (s->scene) rtcCommitScene(s->scene);
  s->built_quads = s->n_quads;
  s->built_plain = s->n_plain;
  return true;
}

rt_renderer *rt_renderer_create(const rt_options *opts, const scn_light *lights, int n_lights, mr_diags *diags) {
  rt_options o;
  if (opts) o = *opts;
  else rt_options_defaults(&o);
  bool bad = false;
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384) {
    mr_error(diags, RT_E_OPTIONS, NULL, "image size %dx%d is impossible (each side must be 1..16384)", o.width,
             o.height);
    bad = true;
  }
  if (o.spp < 1 || o.spp > 1 << 20) { /* also for the game look: a bad number is bad input */
    mr_error(diags, RT_E_OPTIONS, NULL, "samples per pixel %d is impossible (1..1048576)", o.spp);
    bad = true;
  }
  if (o.max_depth < 1 || o.max_depth > 64) {
    mr_error(diags, RT_E_OPTIONS, NULL, "max depth %d is impossible (1..64)", o.max_depth);
    bad = true;
  }
  if (o.threads < 0 || o.threads > 1024) {
    mr_error(diags, RT_E_OPTIONS, NULL, "thread count %d is impossible (0 = all cores, up to 1024)", o.threads);
    bad = true;
  }
  if (!(o.filter_radius >= 0 && o.filter_radius <= 4)) {
    mr_error(diags, RT_E_OPTIONS, NULL, "filter radius must be 0..4 pixels");
    bad = true;
  }
  if (!isfinite(o.clamp) || o.clamp < 0 || !isfinite(o.exposure)) {
    mr_error(diags, RT_E_OPTIONS, NULL, "clamp must be >= 0 and exposure finite");
    bad = true;
  }
  if (!(o.noise >= 0 && o.noise <= 1)) {
    mr_error(diags, RT_E_OPTIONS, NULL, "noise target %g is impossible (0 = off, else a relative error in (0, 1])",
             (double)o.noise);
    bad = true;
  }
  if (bad) return NULL;
  rt_renderer *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->o = o;
  r->diags = diags;
  pthread_mutex_init(&r->diag_lock, NULL);
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  r->threads = o.threads > 0 ? o.threads : (nc > 0 ? (int)nc : 1);
  r->isa = rt_isa_choose(diags);
  /* MR_EMBREE_CONFIG: more of Embree's device configuration (e.g. isa=avx2 or isa=sse4.2, to run
   * the code paths of older CPUs on this one; docs/rendering.md) */
  char cfg[320];
  const char *extra = getenv("MR_EMBREE_CONFIG");
  if (extra && strlen(extra) > 256) extra = NULL;
  snprintf(cfg, sizeof cfg, "threads=%d%s%s", r->threads, extra && extra[0] ? "," : "", extra ? extra : "");
  r->device = rtcNewDevice(cfg);
  if (!r->device) {
    mr_error(diags, RT_E_EMBREE, NULL, "Embree device could not be created (error %d)", (int)rtcGetDeviceError(NULL));
    pthread_mutex_destroy(&r->diag_lock);
    free(r);
    return NULL;
  }
  rtcSetDeviceErrorFunction(r->device, rt_embree_error, r);
  r->top = rtcNewScene(r->device);
  /* MEDIUM (SAH): the first entity's quads are built here; 8 % fewer instructions per frame
   * than LOW on a 40-box mob, and a few hundred quads or instances build in microseconds */
  rtcSetSceneBuildQuality(r->top, RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(r->top, RTC_SCENE_FLAG_DYNAMIC);
  r->ground_id = RTC_INVALID_GEOMETRY_ID;
  if (o.look == RT_LOOK_PATH && o.ground) {
    /* static: built once, lives for the renderer (feet level y = 0) */
    RTCGeometry g = rtcNewGeometry(r->device, RTC_GEOMETRY_TYPE_QUAD);
    float *vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, sizeof(float) * 3, 4);
    unsigned *ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, sizeof(unsigned) * 4, 1);
    if (vb && ib) {
      const float e = RT_GROUND_HALF, q[12] = {-e, 0, -e, -e, 0, e, e, 0, e, e, 0, -e};
      memcpy(vb, q, sizeof q);
      for (int k = 0; k < 4; k++) ib[k] = (unsigned)k;
      rtcCommitGeometry(g);
      r->ground_id = rtcAttachGeometry(r->top, g);
      r->has_ground = true;
    }
    rtcReleaseGeometry(g);
  }
  if (!rt_lights_create(r, lights, n_lights, diags) || r->embree_errors) {
    rt_renderer_destroy(r);
    return NULL;
  }
  r->diags = NULL;
  return r;
}

void rt_renderer_destroy(rt_renderer *r) {
  if (!r) return;
  for (int i = 0; i < r->n_slots; i++) slot_fini(r, &r->slots[i]);
  free(r->slots);
  free(r->top_map);
  frm_frame_fini(&r->own_frame);
  rt_ray_logs_free(r);
  rt_lights_destroy(r);
  if (r->top) rtcReleaseScene(r->top);
  if (r->device) rtcReleaseDevice(r->device);
  pthread_mutex_destroy(&r->diag_lock);
  free(r);
}

/* The parallel part of a frame's rebuild: mesh and own scene of every instanced entity. */
typedef struct build_job {
  rt_renderer *r;
  const frm_frame *fr;
  atomic_int failed;
} build_job;

static void build_one(void *ctx, int i) {
  build_job *B = ctx;
  rt_slot *s = &B->r->slots[i];
  if (!rt_mesh_build(s, &B->fr->entities[i])) {
    atomic_store(&B->failed, 1);
    return;
  }
  slot_commit(s, &s->refit_last);
}

bool rt_renderer_commit(rt_renderer *r, const frm_frame *fr, mr_diags *diags) {
  double t0 = now_s();
  int n = fr->n_entities;
  r->diags = diags;
  r->embree_errors = 0;
  r->frame = fr->frame;
  if (n > r->cap_slots) {
    int cap = r->cap_slots ? r->cap_slots : 4;
    while (cap < n) cap *= 2;
    /* slots are referenced by Embree user pointers: never move them; grow by re-creating */
    rt_slot *ns = calloc((size_t)cap, sizeof(rt_slot));
    if (!ns) return false;
    for (int i = 0; i < r->n_slots; i++) slot_fini(r, &r->slots[i]);
    free(r->slots);
    for (int k = 0; k < r->top_map_n; k++) r->top_map[k] = -1;
    r->slots = ns;
    r->cap_slots = cap;
    r->n_slots = 0;
  }
  while (r->n_slots < n) {
    bool ok = slot_init(r, &r->slots[r->n_slots], r->n_slots);
    r->n_slots++;
    if (!ok) {
      mr_error(diags, RT_E_EMBREE, NULL, "out of memory creating the entity geometry");
      return false;
    }
  }
  bool all_refit = n > 0;
  int nq = 0;
  r->has_bounds = false;
  /* instanced entities (slots 1…) build their meshes and own scenes on all threads; what
   * touches the top scene (slot 0's geometry, enabling instances) stays on this thread */
  build_job B = {.r = r, .fr = fr};
  atomic_init(&B.failed, 0);
  mr_parallel_for(1, n, n >= 8 ? r->threads : 1, build_one, &B);
  if (atomic_load(&B.failed)) {
    mr_error(diags, RT_E_EMBREE, NULL, "out of memory building the posed mesh");
    return false;
  }
  for (int i = 0; i < r->n_slots; i++) {
    rt_slot *s = &r->slots[i];
    if (i >= n || fr->entities[i].n_quads == 0) {
      slot_show(s, false);
      s->n_quads = 0;
      s->frame = i < n ? fr->entities[i].frame : NULL;
      continue;
    }
    if (i == 0) {
      if (!rt_mesh_build(s, &fr->entities[i])) {
        mr_error(diags, RT_E_EMBREE, NULL, "out of memory building the posed mesh");
        return false;
      }
      slot_commit(s, &s->refit_last);
    }
    all_refit = all_refit && s->refit_last;
    nq += s->n_quads;
    slot_show(s, s->n_quads > 0);
  }
  r->has_bounds = fr->has_bounds;
  memcpy(r->bmin, fr->bmin, sizeof r->bmin);
  memcpy(r->bmax, fr->bmax, sizeof r->bmax);
  r->n_active = n;
  rtcCommitScene(r->top);
  memset(&r->stats, 0, sizeof r->stats);
  r->stats.n_quads = nq;
  r->stats.n_entities = n;
  r->stats.refit = all_refit;
  r->stats.build_seconds = now_s() - t0;
  bool ok = r->embree_errors == 0;
  r->diags = NULL;
  return ok;
}

bool rt_renderer_begin_frame(rt_renderer *r, const anim_frame *const *entities, int n, int frame, mr_diags *diags) {
  if (!frm_frame_build(&r->own_frame, entities, n, frame, r->threads)) {
    mr_error(diags, RT_E_EMBREE, NULL, "out of memory building the posed mesh");
    return false;
  }
  return rt_renderer_commit(r, &r->own_frame, diags);
}

bool rt_renderer_bounds(const rt_renderer *r, float min[3], float max[3]) {
  if (!r->has_bounds) return false;
  memcpy(min, r->bmin, sizeof r->bmin);
  memcpy(max, r->bmax, sizeof r->bmax);
  return true;
}

const rt_stats *rt_renderer_stats(const rt_renderer *r) { return &r->stats; }

void rt_renderer_set_ground(rt_renderer *r, float y) {
  if (!r->has_ground) return;
  RTCGeometry g = rtcGetGeometry(r->top, r->ground_id);
  float *vb = g ? rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0) : NULL;
  if (!vb) return;
  for (int k = 0; k < 4; k++) vb[k * 3 + 1] = y;
  r->ground_y = y;
  rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(g);
}
