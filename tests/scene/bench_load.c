/* bench_load.c — benchmark (not a ctest): time and peak memory to open a pack stack (every
 * file parsed, every entity resolved, all Molang compiled), optionally decoding every texture.
 * Built and run by scripts/bench-load. Usage: bench_load [--repeat N] [--textures] DIR... */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "pack.h"

static double clock_s(clockid_t id) {
  struct timespec t;
  clock_gettime(id, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}
static double now(void) { return clock_s(CLOCK_MONOTONIC); }
static double cpu(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char **argv) {
  int repeat = 5, textures = 0, first = 1;
  while (first < argc && argv[first][0] == '-') {
    if (strcmp(argv[first], "--repeat") == 0 && first + 1 < argc) repeat = atoi(argv[++first]);
    else if (strcmp(argv[first], "--textures") == 0) textures = 1;
    else {
      fprintf(stderr, "usage: bench_load [--repeat N] [--textures] DIR...\n");
      return 2;
    }
    first++;
  }
  if (first >= argc || repeat < 1) {
    fprintf(stderr, "usage: bench_load [--repeat N] [--textures] DIR...\n");
    return 2;
  }
  double t[64], c[64], tex = 0, tex_cpu = 0;
  int ents = 0, errors = 0, warnings = 0, refs = 0, ph = 0;
  if (repeat > 64) repeat = 64;
  for (int r = 0; r < repeat; r++) {
    mr_diags d;
    mr_diags_init(&d);
    double a = now(), ac = cpu();
    scn_pack *p = scn_pack_open((const char *const *)argv + first, argc - first, &d);
    t[r] = now() - a;
    c[r] = cpu() - ac;
    if (!p) return 3;
    ents = scn_pack_entity_count(p);
    if (textures && r == repeat - 1) {
      double b = now(), bc = cpu();
      for (int i = 0; i < ents; i++) {
        ph += scn_pack_load_textures(p, scn_pack_entity_at(p, i), &d);
        refs += scn_pack_entity_at(p, i)->n_textures;
      }
      tex = now() - b;
      tex_cpu = cpu() - bc;
    }
    errors = d.n_errors;
    warnings = d.n_warnings;
    scn_pack_close(p);
    mr_diags_fini(&d);
  }
  qsort(t, (size_t)repeat, sizeof t[0], cmp);
  qsort(c, (size_t)repeat, sizeof c[0], cmp);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("open: wall min %.3f s, median %.3f s; CPU min %.3f s, median %.3f s (%d runs); %d entities, %d warnings, %d errors\n",
         t[0], t[repeat / 2], c[0], c[repeat / 2], repeat, ents, warnings, errors);
  if (textures) printf("textures: wall %.3f s, CPU %.3f s for %d references (%d placeholders)\n", tex, tex_cpu, refs, ph);
  printf("peak RSS: %.1f MB\n", (double)ru.ru_maxrss / 1024.0);
  return errors ? 1 : 0;
}
