/*
 * tmu_sampler.h — sampler state: which filter and its parameters, wrap modes,
 * mip selection, LOD bias. Plain data with defaults, a check, the enum names
 * shared by the config parser and the reports, and the filter-spec parser
 * ("aniso16", "me5:adaptive", ...).
 */
#ifndef TMU_SAMPLER_H
#define TMU_SAMPLER_H

#include <stdbool.h>
#include <stddef.h>

enum tmu_filter {
	TMU_FILTER_NEAREST,     /* one texel at the selected level */
	TMU_FILTER_BILINEAR,    /* 2x2 texels at the selected level */
	TMU_FILTER_TRILINEAR,   /* bilinear at floor(lambda) and floor(lambda)+1 */
	TMU_FILTER_ANISO,       /* EXT hardware anisotropic probe (docs/math.md 3) */
	TMU_FILTER_EWA,         /* Heckbert's elliptical weighted average (4) */
	TMU_FILTER_EWA_IDEAL,   /* the ideal EWA reference of docs/math.md 4 */
	TMU_FILTER_FELINE,      /* McCormack et al.'s Feline (5) */
	TMU_FILTER_ME,          /* multi-ellipse, Mavridis & Papaioannou (6) */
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

/* LOD rule of the hardware probe. */
enum tmu_aniso_lod {
	TMU_ANISO_LOD_EXT,      /* N = ceil(Pmax/Pmin), lambda = log2(Pmax/N), axis = longer derivative */
	TMU_ANISO_LOD_EIGEN,    /* ellipse radii: lambda = log2(max(Rmin, Rmaj/max_aniso)), axis d_major */
	TMU_ANISO_LOD_COUNT
};

enum tmu_ewa_weights {
	TMU_EWA_WEIGHTS_TABLE,  /* 1024-entry table of exp(-2 r^2), Mesa's choice */
	TMU_EWA_WEIGHTS_EXACT,  /* exp() per texel */
	TMU_EWA_WEIGHTS_COUNT
};

enum tmu_ewa_level {
	TMU_EWA_LEVEL_MESA,     /* log2 of the EXT Pmin, clamped to >= Pmax/max_aniso */
	TMU_EWA_LEVEL_EIGEN,    /* log2 of R_minor, clamped to >= R_major/max_aniso */
	TMU_EWA_LEVEL_COUNT
};

enum tmu_me_mode {
	TMU_ME_MODE_FIXED,      /* always n_max probes beyond the hardware ratio */
	TMU_ME_MODE_ADAPTIVE,   /* the smallest odd count that covers, up to n_max */
	TMU_ME_MODE_COUNT
};

enum tmu_me_variant {
	TMU_ME_VARIANT_STANDARD,  /* docs/math.md 6 */
	TMU_ME_VARIANT_DEMO,      /* as the authors' demo shader does it */
	TMU_ME_VARIANT_SPATIAL,   /* hardware probe below e = 12, blend above */
	TMU_ME_VARIANT_TEMPORAL,  /* 3 probes per frame, alternating */
	TMU_ME_VARIANT_COUNT
};

struct tmu_ewa_config {
	enum tmu_ewa_weights weights;
	enum tmu_ewa_level level;
	unsigned levels;        /* 1 (Mesa) or 2 (blend of two levels, pbrt) */
	unsigned max_texels;    /* texels per level before moving one level coarser; 0 = no cap */
	double max_aniso;       /* eccentricity clamp of the level choice, >= 1 */
};

struct tmu_feline_config {
	unsigned n_max;         /* largest probe count, odd, 1..31 */
};

struct tmu_me_config {
	unsigned n_max;         /* probes: 1, 3, 5, 7 or 9 */
	enum tmu_me_mode mode;
	double alpha;           /* half-length of a probe per unit minor radius; 0 = max_aniso/2 */
	enum tmu_me_variant variant;
};

struct tmu_sampler_config {
	enum tmu_filter filter;
	enum tmu_wrap wrap_s, wrap_t;
	enum tmu_mip mip;
	double lod_bias;        /* added to lambda before clamping, levels; |bias| <= 16 */
	unsigned max_aniso;     /* hardware probe: largest tap count, 1..16 */
	bool aniso_pow2;        /* round the tap count up to a power of two */
	enum tmu_aniso_lod aniso_lod;
	struct tmu_ewa_config ewa;
	struct tmu_feline_config feline;
	struct tmu_me_config me;
};

void tmu_sampler_config_default(struct tmu_sampler_config *cfg);
/* Returns 0, or -1 naming the bad field in err. */
int tmu_sampler_config_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen);

/*
 * Applies a filter spec to cfg: a filter name (nearest, bilinear, trilinear,
 * aniso, ewa, ewa_ideal, feline, me), optionally with a count (anisoN sets
 * max_aniso, meN sets me.n_max and fixed mode, felineN sets feline.n_max),
 * then ':'-separated options (me: adaptive, fixed, standard, demo, spatial,
 * temporal; aniso: pow2, ext, eigen; ewa: table, exact, mesa, eigen, 1, 2).
 * Returns 0, or -1 with the reason in err.
 */
int tmu_sampler_apply_spec(struct tmu_sampler_config *cfg, const char *spec,
			   char *err, size_t errlen);
/* Short label of the configured filter ("me5", "aniso16", "me5:adaptive"). */
void tmu_sampler_label(const struct tmu_sampler_config *cfg, char *buf, size_t n);

extern const char *const tmu_filter_names[TMU_FILTER_COUNT];
extern const char *const tmu_wrap_names[TMU_WRAP_COUNT];
extern const char *const tmu_mip_names[TMU_MIP_COUNT];
extern const char *const tmu_aniso_lod_names[TMU_ANISO_LOD_COUNT];
extern const char *const tmu_ewa_weights_names[TMU_EWA_WEIGHTS_COUNT];
extern const char *const tmu_ewa_level_names[TMU_EWA_LEVEL_COUNT];
extern const char *const tmu_me_mode_names[TMU_ME_MODE_COUNT];
extern const char *const tmu_me_variant_names[TMU_ME_VARIANT_COUNT];

const char *tmu_filter_name(enum tmu_filter f);
const char *tmu_wrap_name(enum tmu_wrap w);
const char *tmu_mip_name(enum tmu_mip m);

#endif
