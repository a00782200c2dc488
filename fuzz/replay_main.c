/* replay_main — runs a fuzz target's LLVMFuzzerTestOneInput over every file of the folders
 * given on the command line (sorted, each in a forked child so one crasher does not hide the
 * others), for ctest and for reproducing a libFuzzer finding without clang. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef MR_FUZZ_NAME
#define MR_FUZZ_NAME "target"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int str_cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* Runs one input; 0 = passed. The child reads the file so a crash cannot touch the parent. */
static int run_one(const char *path, int fork_each) {
  pid_t pid = fork_each ? fork() : 0;
  if (pid < 0) {
    perror("fork");
    return 1;
  }
  if (pid == 0) {
    FILE *f = fopen(path, "rb");
    if (!f) {
      perror(path);
      if (fork_each) _exit(2);
      return 2;
    }
    size_t cap = 4096, n = 0;
    uint8_t *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + n, 1, cap - n, f)) > 0) {
      n += got;
      if (n == cap) {
        uint8_t *nb = realloc(buf, cap *= 2);
        if (!nb) free(buf);
        buf = nb;
      }
    }
    fclose(f);
    if (!buf) {
      fprintf(stderr, "%s: out of memory\n", path);
      if (fork_each) _exit(2);
      return 2;
    }
    /* An exact-size copy, so ASan sees reads past the input's end. */
    uint8_t *exact = malloc(n ? n : 1);
    if (exact) memcpy(exact, buf, n);
    free(buf);
    if (!exact) return 2;
    LLVMFuzzerTestOneInput(exact, n);
    free(exact);
    if (fork_each) exit(0); /* exit, not _exit: LeakSanitizer checks the child */
    return 0;
  }
  int st = 0;
  if (waitpid(pid, &st, 0) < 0) return 1;
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return 0;
  if (WIFSIGNALED(st)) fprintf(stderr, "%s: killed by signal %d\n", path, WTERMSIG(st));
  else fprintf(stderr, "%s: exit status %d\n", path, WEXITSTATUS(st));
  return 1;
}

int main(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help")) {
    fprintf(stderr, "usage: %s [--no-fork] DIR|FILE...\nRuns every input through the %s fuzz target.\n", argv[0],
            MR_FUZZ_NAME);
    return argc < 2 ? 2 : 0;
  }
  int fork_each = 1, inputs = 0, passed = 0, failed = 0;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--no-fork")) {
      fork_each = 0;
      continue;
    }
    struct stat st;
    if (stat(argv[a], &st) != 0) {
      perror(argv[a]);
      return 2;
    }
    if (!S_ISDIR(st.st_mode)) {
      inputs++;
      if (run_one(argv[a], fork_each) == 0) passed++;
      else failed++;
      continue;
    }
    DIR *d = opendir(argv[a]);
    if (!d) {
      perror(argv[a]);
      return 2;
    }
    char **names = NULL;
    int n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
      if (e->d_name[0] == '.') continue;
      if (n == cap) {
        char **nn = realloc(names, (size_t)(cap = cap ? cap * 2 : 64) * sizeof *names);
        if (!nn) return 2;
        names = nn;
      }
      names[n++] = strdup(e->d_name);
    }
    closedir(d);
    if (n > 1) qsort(names, (size_t)n, sizeof *names, str_cmp);
    for (int i = 0; i < n; i++) {
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", argv[a], names[i]);
      free(names[i]);
      if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) continue;
      inputs++;
      if (run_one(path, fork_each) == 0) passed++;
      else failed++;
    }
    free(names);
  }
  printf("replay %s: %d inputs, %d passed, %d failed\n", MR_FUZZ_NAME, inputs, passed, failed);
  return failed || inputs == 0 ? 1 : 0;
}
