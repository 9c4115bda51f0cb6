/*
 * tmu_procedural.h — built-in procedural textures, so the default scene and
 * the tests need no files.
 *
 * Specs (value of texture.source):
 *   checker[:N]   N x N squares (default 8), light (235) and dark (20) grey
 *   grid[:N]      light grey with dark lines bounding N x N cells (default 16),
 *                 lines max(1, size/256) texels wide
 *   mipcolors     every mip level one distinct solid colour (level 0 red, 1
 *                 green, 2 blue, ...): the classic LOD visualisation; the
 *                 chain is assigned, not filtered
 *   noise[:SEED]  coloured fractal value noise, periodic over the texture,
 *                 from a seeded hash (default seed 1)
 * All are generated as sRGB-encoded 8-bit values; size x size texels.
 */
#ifndef TMU_PROCEDURAL_H
#define TMU_PROCEDURAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "tmu_texture.h"

/* True if spec names a procedural texture (by its kind before any ':'). */
bool tmu_procedural_is(const char *spec);

/*
 * Creates the texture named by spec at size x size in the given format, with
 * its mip chain. NULL with a reason (naming the bad part of spec) on error.
 */
struct tmu_texture *tmu_procedural_create(const char *spec, uint32_t size,
					  enum tmu_format format,
					  char *err, size_t errlen);

#endif
