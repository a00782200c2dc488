/* rt_isa — which copy of the render kernels a renderer runs (declared in rt_internal.h). */
#include <stdlib.h>
#include <string.h>

#include "rt_internal.h"

#if defined(MR_RT_HAVE_V3) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <cpuid.h>

/* Every feature of the x86-64-v3 level (AVX2, BMI1/2, F16C, FMA, LZCNT, MOVBE, with v2's
 * SSE3–4.2, POPCNT, CMPXCHG16B, LAHF) and the operating system saving the AVX state. */
static bool cpu_has_v3(void) {
  unsigned a, b, c, d;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
  const unsigned need1 = 1u << 0 | 1u << 9 | 1u << 12 | 1u << 13 | 1u << 19 | 1u << 20 | 1u << 22 | 1u << 23 |
                         1u << 27 | 1u << 28 | 1u << 29; /* SSE3 SSSE3 FMA CX16 SSE4.1 SSE4.2 MOVBE POPCNT OSXSAVE AVX F16C */
  if ((c & need1) != need1) return false;
  unsigned lo, hi;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  if ((lo & 6u) != 6u) return false; /* XMM and YMM state enabled */
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const unsigned need7 = 1u << 3 | 1u << 5 | 1u << 8; /* BMI1 AVX2 BMI2 */
  if ((b & need7) != need7) return false;
  if (!__get_cpuid(0x80000001u, &a, &b, &c, &d)) return false;
  return (c & (1u << 0 | 1u << 5)) == (1u << 0 | 1u << 5); /* LAHF-SAHF, LZCNT */
}
#elif defined(MR_RT_HAVE_V3)
static bool cpu_has_v3(void) { return false; }
#endif

bool rt_isa_available(int isa) {
  if (isa == RT_ISA_BASELINE) return true;
#ifdef MR_RT_HAVE_V3
  if (isa == RT_ISA_X86_64_V3) return cpu_has_v3();
#endif
  return false;
}

const char *rt_isa_name(int isa) { return isa == RT_ISA_X86_64_V3 ? "x86-64-v3" : "baseline"; }

int rt_isa_choose(mr_diags *diags) {
  int best = rt_isa_available(RT_ISA_X86_64_V3) ? RT_ISA_X86_64_V3 : RT_ISA_BASELINE;
  const char *e = getenv("MR_RT_ISA");
  if (!e || !e[0] || strcmp(e, "auto") == 0) return best;
  if (strcmp(e, "baseline") == 0) return RT_ISA_BASELINE;
  if (strcmp(e, "x86-64-v3") == 0) {
    if (best == RT_ISA_X86_64_V3) return best;
#ifdef MR_RT_HAVE_V3
    mr_warning(diags, RT_W_ISA, NULL, "MR_RT_ISA=x86-64-v3, but this CPU lacks x86-64-v3 (AVX2, FMA, BMI2): "
               "rendering with the baseline kernels");
#else
    mr_warning(diags, RT_W_ISA, NULL, "MR_RT_ISA=x86-64-v3, but this build has no x86-64-v3 kernels: "
               "rendering with the baseline kernels");
#endif
    return RT_ISA_BASELINE;
  }
  mr_warning(diags, RT_W_ISA, NULL, "MR_RT_ISA=%.40s: expected auto, baseline or x86-64-v3; using %s", e,
             rt_isa_name(best));
  return best;
}
