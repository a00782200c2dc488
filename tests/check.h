/* check.h — the project's minimal test harness (header only).
 * CHECK* record a failure with file:line and go on; a test's main ends with
 * `return check_summary("name");`, which prints "N passed, N failed" and
 * returns 0 only when nothing failed. CHECK_SKIP(reason) exits 77 (ctest skip). */
#ifndef MR_CHECK_H
#define MR_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_passed_, check_failed_;

#define CHECK_FAIL_(...)                                   \
  do {                                                     \
    check_failed_++;                                       \
    fprintf(stderr, "%s:%d: check failed: ", __FILE__, __LINE__); \
    fprintf(stderr, __VA_ARGS__);                          \
    fputc('\n', stderr);                                   \
  } while (0)

#define CHECK(cond)                                        \
  do {                                                     \
    if (cond) check_passed_++;                             \
    else CHECK_FAIL_("%s", #cond);                         \
  } while (0)

#define CHECK_MSG(cond, ...)                               \
  do {                                                     \
    if (cond) check_passed_++;                             \
    else CHECK_FAIL_(__VA_ARGS__);                         \
  } while (0)

#define CHECK_INT(a, b)                                    \
  do {                                                     \
    long long a_ = (long long)(a), b_ = (long long)(b);    \
    if (a_ == b_) check_passed_++;                         \
    else CHECK_FAIL_("%s == %s (%lld vs %lld)", #a, #b, a_, b_); \
  } while (0)

#define CHECK_NEAR(a, b, eps)                              \
  do {                                                     \
    double a_ = (double)(a), b_ = (double)(b);             \
    if (fabs(a_ - b_) <= (eps)) check_passed_++;           \
    else CHECK_FAIL_("%s ~= %s (%.9g vs %.9g, eps %g)", #a, #b, a_, b_, (double)(eps)); \
  } while (0)

#define CHECK_STR(a, b)                                    \
  do {                                                     \
    const char *a_ = (a), *b_ = (b);                       \
    if (a_ && b_ && strcmp(a_, b_) == 0) check_passed_++;  \
    else CHECK_FAIL_("%s == %s (\"%s\" vs \"%s\")", #a, #b, a_ ? a_ : "(null)", b_ ? b_ : "(null)"); \
  } while (0)

#define CHECK_SKIP(...)                                    \
  do {                                                     \
    printf("SKIP: ");                                      \
    printf(__VA_ARGS__);                                   \
    printf("\n");                                          \
    exit(77);                                              \
  } while (0)

static inline int check_summary(const char *name) {
  printf("%s: %d passed, %d failed\n", name, check_passed_, check_failed_);
  return check_failed_ ? 1 : 0;
}

#endif
