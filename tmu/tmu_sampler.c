/* tmu_sampler.c — sampler defaults, validation, names and filter specs. */
#include "tmu_sampler.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const tmu_filter_names[TMU_FILTER_COUNT] = {
	"nearest", "bilinear", "trilinear", "aniso", "ewa", "ewa_ideal", "feline", "me",
};
const char *const tmu_wrap_names[TMU_WRAP_COUNT] = { "repeat", "clamp", "mirror" };
const char *const tmu_mip_names[TMU_MIP_COUNT] = { "none", "nearest" };
const char *const tmu_aniso_lod_names[TMU_ANISO_LOD_COUNT] = { "ext", "eigen" };
const char *const tmu_ewa_weights_names[TMU_EWA_WEIGHTS_COUNT] = { "table", "exact" };
const char *const tmu_ewa_level_names[TMU_EWA_LEVEL_COUNT] = { "mesa", "eigen" };
const char *const tmu_me_mode_names[TMU_ME_MODE_COUNT] = { "fixed", "adaptive" };
const char *const tmu_me_variant_names[TMU_ME_VARIANT_COUNT] = {
	"standard", "demo", "spatial", "temporal",
};

void tmu_sampler_config_default(struct tmu_sampler_config *cfg)
{
	memset(cfg, 0, sizeof(*cfg));
	cfg->filter = TMU_FILTER_ME;
	cfg->wrap_s = TMU_WRAP_REPEAT;
	cfg->wrap_t = TMU_WRAP_REPEAT;
	cfg->mip = TMU_MIP_NEAREST;
	cfg->lod_bias = 0.0;
	cfg->max_aniso = 16;
	cfg->aniso_pow2 = false;
	cfg->aniso_lod = TMU_ANISO_LOD_EXT;
	cfg->ewa.weights = TMU_EWA_WEIGHTS_TABLE;
	cfg->ewa.level = TMU_EWA_LEVEL_MESA;
	cfg->ewa.levels = 1;
	cfg->ewa.max_texels = 0;
	cfg->ewa.max_aniso = 16.0;
	cfg->feline.n_max = 15;
	cfg->me.n_max = 5;
	cfg->me.mode = TMU_ME_MODE_FIXED;
	cfg->me.alpha = 0.0;
	cfg->me.variant = TMU_ME_VARIANT_STANDARD;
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
	if (cfg->max_aniso < 1 || cfg->max_aniso > 16) {
		snprintf(err, errlen, "sampler.max_aniso: out of range (got %u, expected 1..16)",
			 cfg->max_aniso);
		return -1;
	}
	if ((unsigned)cfg->aniso_lod >= TMU_ANISO_LOD_COUNT ||
	    (unsigned)cfg->ewa.weights >= TMU_EWA_WEIGHTS_COUNT ||
	    (unsigned)cfg->ewa.level >= TMU_EWA_LEVEL_COUNT ||
	    (unsigned)cfg->me.mode >= TMU_ME_MODE_COUNT ||
	    (unsigned)cfg->me.variant >= TMU_ME_VARIANT_COUNT) {
		snprintf(err, errlen, "sampler: unknown enum value");
		return -1;
	}
	if (cfg->ewa.levels < 1 || cfg->ewa.levels > 2) {
		snprintf(err, errlen, "ewa.levels: out of range (got %u, expected 1 or 2)", cfg->ewa.levels);
		return -1;
	}
	if (!(cfg->ewa.max_aniso >= 1.0 && cfg->ewa.max_aniso <= 1e6)) {
		snprintf(err, errlen, "ewa.max_aniso: out of range (got %g, expected 1..1e6)",
			 cfg->ewa.max_aniso);
		return -1;
	}
	if (cfg->feline.n_max < 1 || cfg->feline.n_max > 31 || !(cfg->feline.n_max & 1)) {
		snprintf(err, errlen, "feline.n_max: bad value (got %u, expected an odd number 1..31)",
			 cfg->feline.n_max);
		return -1;
	}
	if (cfg->me.n_max < 1 || cfg->me.n_max > 9 || !(cfg->me.n_max & 1)) {
		snprintf(err, errlen, "me.n_max: bad value (got %u, expected 1, 3, 5, 7 or 9)",
			 cfg->me.n_max);
		return -1;
	}
	if (!(cfg->me.alpha == 0.0 || (cfg->me.alpha >= 0.5 && cfg->me.alpha <= 64.0))) {
		snprintf(err, errlen, "me.alpha: out of range (got %g, expected 0 (= max_aniso/2) or 0.5..64)",
			 cfg->me.alpha);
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

/* Splits "name<digits>" into the name and the number (-1 if none). */
static int split_count(const char *tok, char *name, size_t n, long *count)
{
	size_t len = strlen(tok), i = len;
	while (i > 0 && tok[i - 1] >= '0' && tok[i - 1] <= '9')
		i--;
	if (i == 0 || i >= n || len - i > 4)
		return -1;
	memcpy(name, tok, i);
	name[i] = '\0';
	*count = i < len ? strtol(tok + i, NULL, 10) : -1;
	return 0;
}

static int find(const char *const *names, int count, const char *s)
{
	for (int i = 0; i < count; i++)
		if (strcmp(names[i], s) == 0)
			return i;
	return -1;
}

int tmu_sampler_apply_spec(struct tmu_sampler_config *cfg, const char *spec,
			   char *err, size_t errlen)
{
	char buf[128], name[64];
	if (strlen(spec) >= sizeof(buf) || !*spec) {
		snprintf(err, errlen, "bad filter spec (got \"%.60s\")", spec);
		return -1;
	}
	strcpy(buf, spec);
	char *save = NULL, *tok = strtok_r(buf, ":", &save);
	long count = -1;
	int f = tok ? find(tmu_filter_names, TMU_FILTER_COUNT, tok) : -1;
	if (f < 0 && tok && split_count(tok, name, sizeof(name), &count) == 0)
		f = find(tmu_filter_names, TMU_FILTER_COUNT, name);
	if (f < 0) {
		snprintf(err, errlen, "unknown filter (got \"%s\", expected nearest|bilinear|trilinear|aniso[N]|ewa|ewa_ideal|feline[N]|me[N], options after ':')",
			 spec);
		return -1;
	}
	struct tmu_sampler_config c = *cfg;
	c.filter = (enum tmu_filter)f;
	if (count >= 0) {
		if (f == TMU_FILTER_ANISO)
			c.max_aniso = (unsigned)count;
		else if (f == TMU_FILTER_ME) {
			c.me.n_max = (unsigned)count;
			c.me.mode = TMU_ME_MODE_FIXED;
		} else if (f == TMU_FILTER_FELINE)
			c.feline.n_max = (unsigned)count;
		else {
			snprintf(err, errlen, "filter %s takes no count (got \"%s\")", name, spec);
			return -1;
		}
	}
	while ((tok = strtok_r(NULL, ":", &save)) != NULL) {
		int v;
		bool ok = false;
		if (f == TMU_FILTER_ME) {
			if ((v = find(tmu_me_mode_names, TMU_ME_MODE_COUNT, tok)) >= 0) {
				c.me.mode = (enum tmu_me_mode)v;
				ok = true;
			} else if ((v = find(tmu_me_variant_names, TMU_ME_VARIANT_COUNT, tok)) >= 0) {
				c.me.variant = (enum tmu_me_variant)v;
				ok = true;
			}
		}
		if (f == TMU_FILTER_ANISO || f == TMU_FILTER_ME) {
			if (strcmp(tok, "pow2") == 0) {
				c.aniso_pow2 = true;
				ok = true;
			} else if ((v = find(tmu_aniso_lod_names, TMU_ANISO_LOD_COUNT, tok)) >= 0) {
				c.aniso_lod = (enum tmu_aniso_lod)v;
				ok = true;
			}
		}
		if (f == TMU_FILTER_EWA) {
			if ((v = find(tmu_ewa_weights_names, TMU_EWA_WEIGHTS_COUNT, tok)) >= 0) {
				c.ewa.weights = (enum tmu_ewa_weights)v;
				ok = true;
			} else if ((v = find(tmu_ewa_level_names, TMU_EWA_LEVEL_COUNT, tok)) >= 0) {
				c.ewa.level = (enum tmu_ewa_level)v;
				ok = true;
			} else if (strcmp(tok, "1") == 0 || strcmp(tok, "2") == 0) {
				c.ewa.levels = (unsigned)(tok[0] - '0');
				ok = true;
			}
		}
		if (!ok) {
			snprintf(err, errlen, "unknown option '%s' for filter %s (got \"%s\")", tok,
				 tmu_filter_names[f], spec);
			return -1;
		}
	}
	if (tmu_sampler_config_check(&c, err, errlen) < 0)
		return -1;
	*cfg = c;
	return 0;
}

void tmu_sampler_label(const struct tmu_sampler_config *cfg, char *buf, size_t n)
{
	switch (cfg->filter) {
	case TMU_FILTER_ANISO:
		snprintf(buf, n, "aniso%u%s%s", cfg->max_aniso, cfg->aniso_pow2 ? ":pow2" : "",
			 cfg->aniso_lod == TMU_ANISO_LOD_EIGEN ? ":eigen" : "");
		break;
	case TMU_FILTER_FELINE:
		snprintf(buf, n, "feline%u", cfg->feline.n_max);
		break;
	case TMU_FILTER_ME:
		snprintf(buf, n, "me%u%s%s%s", cfg->me.n_max,
			 cfg->me.mode == TMU_ME_MODE_ADAPTIVE ? ":adaptive" : "",
			 cfg->me.variant != TMU_ME_VARIANT_STANDARD ? ":" : "",
			 cfg->me.variant != TMU_ME_VARIANT_STANDARD ? tmu_me_variant_names[cfg->me.variant] : "");
		break;
	default:
		snprintf(buf, n, "%s", tmu_filter_name(cfg->filter));
		break;
	}
}
