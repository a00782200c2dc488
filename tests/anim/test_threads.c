/* test_threads — instances created on one thread animate on several at once (what a renderer
 * with per-entity workers does) and give the same bytes as on one thread: evaluation writes
 * nothing shared (the pack's symtab is only read). */
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "anim.h"
#include "check.h"

#define N_INST 8
#define N_FRAMES 120

static scn_pack *P;
static anim_instance *inst[N_INST];
static float result[N_INST][N_FRAMES];
static scn_scene_entity pl[N_INST];

static void run_one(int i) {
  mr_arena a;
  mr_arena_init(&a, 0);
  mr_diags d;
  mr_diags_init(&d);
  for (int f = 0; f < N_FRAMES; f++) {
    anim_frame fr;
    mr_arena_reset(&a);
    float sum = 0.0f;
    if (anim_instance_frame(inst[i], (f * 7) % N_FRAMES, &a, &fr, &d)) /* jumps around on purpose */
      for (int l = 0; l < fr.n_layers; l++)
        for (int b = 0; b < fr.layers[l].geometry->n_bones; b++)
          for (int k = 0; k < 16; k++) sum += fr.layers[l].bones[b].world[k] * (float)(k + 1);
    result[i][f] = sum;
  }
  mr_diags_fini(&d);
  mr_arena_fini(&a);
}
static void *worker(void *arg) {
  int t = (int)(size_t)arg;
  for (int i = t; i < N_INST; i += 2) run_one(i);
  return NULL;
}

static void create_all(mr_diags *d) {
  const char *ids[4] = {"test:pig", "test:sheep", "custom:tiger", "test:lantern"};
  static scn_override q[2] = {{"query.modified_move_speed", 1.0f, NULL}, {"query.is_grazing", 1.0f, NULL}};
  for (int i = 0; i < N_INST; i++) {
    memset(&pl[i], 0, sizeof pl[i]);
    pl[i].identifier = ids[i % 4];
    pl[i].name = ids[i % 4];
    pl[i].queries = q;
    pl[i].n_queries = 2;
    pl[i].time_offset = 0.1f * (float)i;
    anim_options o = {.placement = &pl[i], .fps = 20.0f};
    inst[i] = anim_instance_create(P, scn_pack_entity(P, ids[i % 4]), &o, d);
    CHECK(inst[i] != NULL);
  }
}

int main(void) {
  mr_diags d;
  mr_diags_init(&d);
  const char *dirs[1] = {MR_SOURCE_DIR "/tests/anim/data/seedpack"};
  P = scn_pack_open(dirs, 1, &d);
  CHECK(P != NULL);
  if (!P) return check_summary("anim.threads");
  static float single[N_INST][N_FRAMES];
  create_all(&d);
  for (int i = 0; i < N_INST; i++) run_one(i);
  memcpy(single, result, sizeof single);
  for (int i = 0; i < N_INST; i++) anim_instance_destroy(inst[i]);
  memset(result, 0, sizeof result);
  create_all(&d);
  pthread_t th[2];
  for (int t = 0; t < 2; t++) CHECK(pthread_create(&th[t], NULL, worker, (void *)(size_t)t) == 0);
  for (int t = 0; t < 2; t++) pthread_join(th[t], NULL);
  CHECK(memcmp(single, result, sizeof single) == 0);
  CHECK(single[0][5] != single[0][6]); /* it moves */
  for (int i = 0; i < N_INST; i++) anim_instance_destroy(inst[i]);
  scn_pack_close(P);
  CHECK_INT(d.n_errors, 0);
  mr_diags_fini(&d);
  return check_summary("anim.threads");
}
