/* fuzz_texture — the scene module's image decoder (scn_image_decode, texture_internal.h) on
 * arbitrary bytes: PNG/TGA/JPEG through stb_image, the size limit refused before decoding,
 * the sRGB and data-layer paths chosen by the first byte. */
#include <stdint.h>
#include <stdlib.h>

#include "texture_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  bool srgb = data[0] & 1;
  mr_arena arena;
  mr_arena_init(&arena, 0);
  scn_image img = {0};
  int w = 0, h = 0;
  scn_decode_status st = scn_image_decode(data + 1, size - 1, srgb, &arena, &img, &w, &h);
  if (st == SCN_DECODE_OK) {
    if (img.width <= 0 || img.height <= 0 || img.width > SCN_MAX_TEXTURE_DIM || img.height > SCN_MAX_TEXTURE_DIM ||
        !img.rgba)
      abort();
    /* Touch the first and last pixel: the buffer must be width·height·4 floats in 0..1. */
    size_t last = ((size_t)img.width * (size_t)img.height - 1) * 4;
    for (int c = 0; c < 4; c++)
      if (!(img.rgba[c] >= 0.0f && img.rgba[c] <= 1.0f) || !(img.rgba[last + c] >= 0.0f && img.rgba[last + c] <= 1.0f))
        abort();
  }
  mr_arena_fini(&arena);
  return 0;
}
