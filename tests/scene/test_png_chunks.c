/* test_png_chunks.c — scn_image_decode refuses a PNG whose chunk lengths do not fit in the
 * file before stb_image allocates what they announce (a 200-byte file announcing a 973 MB IDAT
 * cost ~1 GiB: fuzz/corpus/texture/crash-png-idat-length-1gib.png), and still decodes the real one. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "texture_internal.h"

static scn_decode_status decode(const unsigned char *data, size_t len, int *w) {
  mr_arena a;
  mr_arena_init(&a, 0);
  scn_image img = {0};
  int h;
  scn_decode_status st = scn_image_decode(data, len, true, &a, &img, w, &h);
  mr_arena_fini(&a);
  return st;
}

int main(void) {
  size_t len;
  unsigned char *png = scn_read_file(MR_SOURCE_DIR "/scenes/packs/zoo/textures/entity/signal.png", 1u << 20, &len);
  CHECK(png != NULL && len > 45);
  if (!png) return check_summary("scene.png_chunks");
  int w = 0;
  CHECK_INT(decode(png, len, &w), SCN_DECODE_OK);
  CHECK(w > 0);
  int w_ok = w;
  /* the first chunk after IHDR (8 signature + 25 IHDR bytes): announce 0x3a000074 bytes */
  unsigned char *bad = malloc(len);
  memcpy(bad, png, len);
  bad[33] = 0x3a, bad[34] = 0x00, bad[35] = 0x00, bad[36] = 0x74;
  CHECK_INT(decode(bad, len, &w), SCN_DECODE_TRUNCATED);
  uint64_t need = 0;
  CHECK(!scn_image_fits(bad, len, &need));
  CHECK_INT(need, 33 + 12 + 0x3a000074ull); /* that chunk: length, type, data, CRC */
  CHECK_INT(w, w_ok); /* the header's size is still reported (pack.c names it in the warning) */
  /* one byte short: the IEND chunk no longer fits */
  CHECK_INT(decode(png, len - 1, &w), SCN_DECODE_TRUNCATED);
  CHECK(!scn_image_fits(png, len - 1, &need));
  CHECK_INT(need, len); /* IEND is the last 12 bytes */
  /* bytes after IEND are ignored, as stb does */
  unsigned char *longer = malloc(len + 4);
  memcpy(longer, png, len);
  memset(longer + len, 0, 4);
  CHECK_INT(decode(longer, len + 4, &w), SCN_DECODE_OK);
  free(longer);
  free(bad);
  free(png);
  return check_summary("scene.png_chunks");
}
