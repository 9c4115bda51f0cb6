/*
 * tmu_image.h — 8-bit images loaded from files, and textures made from them.
 *
 * Loads binary netpbm: P5 (grey), P6 (RGB) and P7 (PAM: GRAYSCALE,
 * GRAYSCALE_ALPHA, RGB, RGB_ALPHA), maxval 255 only, '#' comments anywhere in
 * the header. Every size is checked against the texture limits and against the
 * bytes actually present before anything is allocated, so a header announcing
 * 100000x100000 is an error, not an allocation.
 * Leaves out: ASCII netpbm (P1-P3), 16-bit samples, PAM tuple types beyond the
 * four above. Reference: netpbm pgm(5), ppm(5), pam(5).
 */
#ifndef TMU_IMAGE_H
#define TMU_IMAGE_H

#include <stddef.h>
#include <stdint.h>

#include "tmu_texture.h"

#define TMU_IMAGE_MAX_FILE (512u << 20)  /* largest image file read, bytes */

struct tmu_image {
	uint32_t width, height;
	unsigned channels;    /* 1 (grey) or 4 (RGBA); RGB input gets alpha 255 */
	uint8_t *pixels;      /* width * height * channels, row-major, top row first */
};

/*
 * Parses a netpbm image held in memory. On success fills img (free with
 * tmu_image_free) and returns 0; on bad input returns -1 with a reason that
 * names the byte offset where useful.
 */
int tmu_image_parse_netpbm(const uint8_t *buf, size_t len, struct tmu_image *img,
			   char *err, size_t errlen);
/* Reads a file and parses it; errors are prefixed with the path. */
int tmu_image_load(const char *path, struct tmu_image *img, char *err, size_t errlen);
void tmu_image_free(struct tmu_image *img);

/*
 * Makes a texture of the given format from an image and builds its full mip
 * chain. Grey images replicate into RGB for RGBA formats; RGBA images become
 * R8 through Rec. 709 luma of the encoded values. NULL with err on failure.
 */
struct tmu_texture *tmu_texture_from_image(const struct tmu_image *img,
					   enum tmu_format format,
					   char *err, size_t errlen);

#endif
