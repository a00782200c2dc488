/* test_lex_numbers.c — decimal literals with many leading fractional zeros: the lexer's fast
 * path must fall back to strtof once the scale passes 10^10 (it read past its power-of-ten
 * table for "0.00000000000", found by fuzz_molang), and agree with strtof bit for bit. */
#include <stdlib.h>

#include "mol_test.h"

int main(void) {
  mt_env e;
  mt_init(&e);
  EXPECT_NUM(&e, "0.0000000000", 0.0f);     /* 10 zeros: the last fast-path scale */
  EXPECT_NUM(&e, "0.00000000000", 0.0f);    /* 11 zeros */
  EXPECT_NUM(&e, "0.000000000000000000000000000000", 0.0f);
  EXPECT_NUM(&e, "18 + 0.00000000000f", 18.0f);
  EXPECT_NUM(&e, "0.0000000001", 1e-10f);   /* scale 10^10 exactly */
  EXPECT_NUM(&e, "0.00000000001", 1e-11f);  /* scale 10^11: strtof */
  EXPECT_NUM(&e, "000.00000000000025", 2.5e-13f);
  /* every count of leading zeros 0..40 before the digits 1, 25 and 1234567: same float as strtof */
  static const char *const tails[] = {"1", "25", "1234567"};
  for (int t = 0; t < 3; t++)
    for (int z = 0; z <= 40; z++) {
      char src[64] = "0.";
      for (int i = 0; i < z; i++) strcat(src, "0");
      strcat(src, tails[t]);
      EXPECT_NUM(&e, src, strtof(src, NULL));
    }
  mt_fini(&e);
  return check_summary("molang.lex_numbers");
}
