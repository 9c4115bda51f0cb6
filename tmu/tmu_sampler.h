/*
 * tmu_sampler.h — sampler state: which filter, wrap modes, mip selection,
 * LOD bias. Plain data with defaults, a check and the enum names shared by the
 * config parser and the reports.
 */
#ifndef TMU_SAMPLER_H
#define TMU_SAMPLER_H

#include <stddef.h>

enum tmu_filter {
	TMU_FILTER_NEAREST,     /* one texel at the selected level */
	TMU_FILTER_BILINEAR,    /* 2x2 texels at the selected level */
	TMU_FILTER_TRILINEAR,   /* bilinear at floor(lambda) and floor(lambda)+1 */
	TMU_FILTER_COUNT
};

enum tmu_wrap {
	TMU_WRAP_REPEAT,
	TMU_WRAP_CLAMP,         /* clamp-to-edge */
	TMU_WRAP_MIRROR,        /* mirrored repeat */
	TMU_WRAP_COUNT
};

/* Level selection of the nearest and bilinear filters (GL's *_MIPMAP_NEAREST
 * versus no mipmapping). Trilinear always blends two levels. */
enum tmu_mip {
	TMU_MIP_NONE,           /* always level 0 */
	TMU_MIP_NEAREST,        /* level nearest to lambda (GL 4.6 eq. 8.6) */
	TMU_MIP_COUNT
};

struct tmu_sampler_config {
	enum tmu_filter filter;
	enum tmu_wrap wrap_s, wrap_t;
	enum tmu_mip mip;
	double lod_bias;        /* added to lambda before clamping, levels; |bias| <= 16 */
};

void tmu_sampler_config_default(struct tmu_sampler_config *cfg);
/* Returns 0, or -1 naming the bad field in err. */
int tmu_sampler_config_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen);

extern const char *const tmu_filter_names[TMU_FILTER_COUNT];
extern const char *const tmu_wrap_names[TMU_WRAP_COUNT];
extern const char *const tmu_mip_names[TMU_MIP_COUNT];

const char *tmu_filter_name(enum tmu_filter f);
const char *tmu_wrap_name(enum tmu_wrap w);
const char *tmu_mip_name(enum tmu_mip m);

#endif
