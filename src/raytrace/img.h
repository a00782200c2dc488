/* img — image files and image comparison, through OpenImageIO (img_oiio.cpp is the only
 * C++ file of the project and the only one that includes OIIO). C interface only.
 * Writes are atomic: a file is written under a temporary name in the same folder and renamed,
 * so a killed process never leaves a truncated image. Never prints. */
#ifndef MR_IMG_H
#define MR_IMG_H

#include <stdbool.h>
#include <stddef.h>

/* An interleaved float image, row 0 = top. */
typedef struct img_buf {
  int width, height, nchannels;
  float *data;              /* width·height·nchannels floats, malloc'd (img_buf_free) */
  char channel_names[16][32];
} img_buf;

void img_buf_free(img_buf *b);

/* One named layer of a multi-layer EXR. The main image has name "" and channels R,G,B,A;
 * AOV layers are named ("albedo" → albedo.R/G/B, "depth" → depth.Z, "id" → id.ID …). */
typedef struct img_layer {
  const char *name;
  int nchannels;
  const char *const *channel_names; /* nchannels short names: "R","G","B","A" / "Z" / "ID" */
  const float *data;                /* width·height·nchannels, interleaved */
  bool full_float;                  /* true: 32-bit float in EXR (depth, ids); false: half */
} img_layer;

/* Metadata stored in EXR headers (and PNG text chunks where possible). */
typedef struct img_meta {
  int frame;
  float time;
  int spp;
  unsigned seed;
  const char *scene_hash;   /* hex string, or NULL */
  const char *software;     /* "mobrender 0.1.0" */
  const char *look;         /* "path" / "game" / an AOV name */
} img_meta;

/* Writes an image; the format follows the extension: .exr (linear, half by default, RGBA +
 * layers, compression `exr_compression` e.g. "zip", NULL = zip) or .png (8-bit sRGB encoded
 * from linear, straight alpha; only the main layer). Returns false with a message in err. */
bool img_write(const char *path, int width, int height, const img_layer *layers, int n_layers,
               const img_meta *meta, const char *exr_compression, char *err, size_t errsize);

/* Reads any image OIIO can read into float (all channels; PNG/JPEG values are the file's
 * encoded 0..1 values unless `linearize` is set, which decodes sRGB 8-bit to linear). */
bool img_read(const char *path, bool linearize, img_buf *out, char *err, size_t errsize);

/* Per-image comparison through OIIO's ImageBufAlgo::compare, with idiff semantics. */
typedef struct img_compare_opts {
  float fail;          /* per-channel absolute difference above which a pixel fails (idiff -fail) */
  float failpercent;   /* percent of failing pixels allowed before the image fails */
  float hardfail;      /* any pixel above this fails the image (0 = off) */
  float warn;          /* warn threshold (idiff -warn) */
  float warnpercent;
} img_compare_opts;

typedef struct img_compare_result {
  double mean_error, rms_error, psnr, max_error;
  int max_x, max_y, max_c;        /* where max_error is */
  long long n_warn, n_fail;       /* pixels over warn / fail thresholds */
  long long n_pixels;
  int verdict;                    /* 0 pass, 1 warn (still passes), 2 fail */
} img_compare_result;

/* Compares the channels [c0, c1) of a and b (same size required; false + err otherwise). */
bool img_compare(const img_buf *a, const img_buf *b, int c0, int c1, const img_compare_opts *o,
                 img_compare_result *r, char *err, size_t errsize);

#endif
