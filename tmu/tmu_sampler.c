/* tmu_sampler.c — sampler defaults, validation and names. */
#include "tmu_sampler.h"

#include <math.h>
#include <stdio.h>

const char *const tmu_filter_names[TMU_FILTER_COUNT] = {
	"nearest", "bilinear", "trilinear",
};
const char *const tmu_wrap_names[TMU_WRAP_COUNT] = { "repeat", "clamp", "mirror" };
const char *const tmu_mip_names[TMU_MIP_COUNT] = { "none", "nearest" };

void tmu_sampler_config_default(struct tmu_sampler_config *cfg)
{
	cfg->filter = TMU_FILTER_TRILINEAR;
	cfg->wrap_s = TMU_WRAP_REPEAT;
	cfg->wrap_t = TMU_WRAP_REPEAT;
	cfg->mip = TMU_MIP_NEAREST;
	cfg->lod_bias = 0.0;
}

int tmu_sampler_config_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen)
{
	if ((unsigned)cfg->filter >= TMU_FILTER_COUNT) {
		snprintf(err, errlen, "sampler.filter: unknown filter %d", (int)cfg->filter);
		return -1;
	}
	if ((unsigned)cfg->wrap_s >= TMU_WRAP_COUNT || (unsigned)cfg->wrap_t >= TMU_WRAP_COUNT) {
		snprintf(err, errlen, "sampler.wrap_s/wrap_t: unknown wrap mode");
		return -1;
	}
	if ((unsigned)cfg->mip >= TMU_MIP_COUNT) {
		snprintf(err, errlen, "sampler.mip: unknown mip mode %d", (int)cfg->mip);
		return -1;
	}
	if (!(fabs(cfg->lod_bias) <= 16.0)) {
		snprintf(err, errlen, "sampler.lod_bias: out of range (got %g, expected -16..16)",
			 cfg->lod_bias);
		return -1;
	}
	return 0;
}

const char *tmu_filter_name(enum tmu_filter f)
{
	return (unsigned)f < TMU_FILTER_COUNT ? tmu_filter_names[f] : "?";
}

const char *tmu_wrap_name(enum tmu_wrap w)
{
	return (unsigned)w < TMU_WRAP_COUNT ? tmu_wrap_names[w] : "?";
}

const char *tmu_mip_name(enum tmu_mip m)
{
	return (unsigned)m < TMU_MIP_COUNT ? tmu_mip_names[m] : "?";
}
