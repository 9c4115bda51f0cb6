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

#include "tmu_lod.h"

/*
 * The filter registry: one line per filter, in the order of the enum, of the
 * names and of the filters' own keys in reports. X(ENUM, name) names the
 * filter (TMU_FILTER_ENUM, "name") and its row, tmu_filter_row_NAME (struct
 * tmu_filter_row below), defined in the filter's own file
 * tmu/tmu_filter_*.c. P(member, TYPE) adds a parameter block `TYPE member;`
 * to the sampler state (so trace headers carry its keys); TYPE may be
 * defined right there. A new filter is its file plus one line here
 * (docs/architecture.md, "How to add ...").
 */
#define TMU_FILTERS(X, P)                                                              \
	X(NEAREST, nearest)     /* one texel at the selected level */                    \
	X(BILINEAR, bilinear)   /* 2x2 texels at the selected level */                   \
	X(TRILINEAR, trilinear) /* bilinear at floor(lambda) and floor(lambda)+1 */      \
	X(ANISO, aniso)         /* EXT hardware anisotropic probe (docs/math.md 3) */    \
	X(EWA, ewa)             /* Heckbert's elliptical weighted average (4) */         \
	P(ewa, struct tmu_ewa_config)                                                    \
	X(EWA_IDEAL, ewa_ideal) /* the ideal EWA reference of docs/math.md 4 */          \
	X(FELINE, feline)       /* McCormack et al.'s Feline (5) */                      \
	P(feline, struct tmu_feline_config { unsigned n_max; /* odd, 1..31 */ })         \
	X(ME, me)               /* multi-ellipse, Mavridis & Papaioannou (6) */          \
	P(me, struct tmu_me_config)                                                      \
	X(IDEAL_BL, ideal_bl)   /* the band-limited reference (4): bilinear reconstruction */

#define TMU_FILTER_ENUM_(e, name) TMU_FILTER_##e,
#define TMU_FILTER_SKIP_(...)

enum tmu_filter {
	TMU_FILTERS(TMU_FILTER_ENUM_, TMU_FILTER_SKIP_)
	TMU_FILTER_COUNT
};

enum tmu_wrap {
	TMU_WRAP_REPEAT,
	TMU_WRAP_CLAMP,         /* clamp-to-edge */
	TMU_WRAP_MIRROR,        /* mirrored repeat */
	TMU_WRAP_BORDER,        /* clamp-to-border: a texel outside the level takes
	                           the sampler's border colour (docs/math.md 11) */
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

/* Which texels EWA reads at the ellipse's edge. */
enum tmu_ewa_edge {
	TMU_EWA_EDGE_INSIDE,    /* Q < F (Heckbert) */
	TMU_EWA_EDGE_MESA,      /* Q < F 1024/1023, inside the Q < F box: softpipe's
	                           test on the table index (q < 1024 with F scaled
	                           to 1023), the extra rim weighted table[1023] */
	TMU_EWA_EDGE_COUNT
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
	enum tmu_ewa_edge edge;
};

/* The multi-ellipse filter below its threshold (R_major <= alpha R_minor). */
enum tmu_me_below {
	TMU_ME_BELOW_ELLIPSE,   /* one probe fed (A_hw/alpha R_major d_major, R_minor d_minor):
	                           what the N probes collapse to at e = alpha, so the
	                           filter is continuous in eccentricity (default) */
	TMU_ME_BELOW_OWN,       /* one probe with the pixel's own derivatives (the
	                           paper; aniso16 exactly; a seam at e = alpha) */
	TMU_ME_BELOW_COUNT
};

struct tmu_me_config {
	unsigned n_max;         /* probes: 1, 3, 5, 7 or 9 */
	enum tmu_me_mode mode;
	double alpha;           /* half-length of a probe per unit minor radius; 0 = max_aniso/2 */
	enum tmu_me_variant variant;
	enum tmu_me_below below;
};

/* How a lookup's normalised coordinate becomes texel space: exact (double,
 * the default) or fp32 (s * size and the bilinear fraction in single
 * precision, as Mesa softpipe computes them: a capture's replay). */
enum tmu_coord_math { TMU_COORD_EXACT, TMU_COORD_FP32, TMU_COORD_COUNT };
extern const char *const tmu_coord_math_names[TMU_COORD_COUNT];

struct tmu_sampler_config {
	enum tmu_filter filter;
	enum tmu_wrap wrap_s, wrap_t;
	enum tmu_wrap wrap_r;   /* the third axis of a 3D texture */
	enum tmu_mip mip;
	double lod_bias;        /* added to lambda before clamping, levels; |bias| <= 16 */
	enum tmu_lod_formula lod_formula; /* how lambda (and the probe's Pmax/Pmin,
	                           EWA's Pmin) is computed: exact (default), maxcomp,
	                           mesa, hw (tmu_lod.h, docs/math.md 2a) */
	double min_lod, max_lod;/* lambda' = clamp(lambda_base + lod_bias, min_lod, max_lod)
	                           (GL 4.6 8.14), levels; defaults -1000, 1000;
	                           -1000 <= min_lod <= max_lod <= 1000 */
	float border[4];        /* border colour of TMU_WRAP_BORDER: linear RGBA,
	                           default (0, 0, 0, 0); finite */
	enum tmu_coord_math coord_math; /* texel-space arithmetic: exact or fp32 */
	bool cube_seamless;     /* cube maps: filter across faces (GL 4.6 8.13.1,
	                           D3D10+; default true); false: GL's default,
	                           clamp-to-edge on each face whatever wrap_s/t say */
	unsigned max_aniso;     /* hardware probe: largest tap count, 1..16 */
	bool aniso_pow2;        /* round the tap count up to a power of two */
	enum tmu_aniso_lod aniso_lod;
	/* the filters' own parameter blocks, from the registry's P entries */
#define TMU_FILTER_PARAMS_(member, ...) __VA_ARGS__ member;
	TMU_FILTERS(TMU_FILTER_SKIP_, TMU_FILTER_PARAMS_)
#undef TMU_FILTER_PARAMS_
};

void tmu_sampler_config_default(struct tmu_sampler_config *cfg);
/* Returns 0, or -1 naming the bad field in err. */
int tmu_sampler_config_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen);

/*
 * Applies a filter spec to cfg: a filter name, optionally with a count
 * (anisoN, meN, ...: what it sets is the filter's row's), then
 * ':'-separated options, each parsed by the filter's row (docs/filters.md).
 * Returns 0, or -1 with the reason in err.
 */
int tmu_sampler_apply_spec(struct tmu_sampler_config *cfg, const char *spec,
			   char *err, size_t errlen);
/* Short label of the configured filter ("me5", "aniso16", "me5:adaptive"). */
void tmu_sampler_label(const struct tmu_sampler_config *cfg, char *buf, size_t n);

/* One key of a filter's own parameters: a field of the sampler state. The
 * configuration model (sim/sim_config.c) lists these after sampler.lod_bias,
 * in registry order. */
enum tmu_key_type { TMU_KEY_U32, TMU_KEY_DOUBLE, TMU_KEY_BOOL, TMU_KEY_ENUM, TMU_KEY_TYPE_COUNT };

struct tmu_filter_key {
	const char *name;           /* "section.key" */
	enum tmu_key_type type;
	size_t off;                 /* offsetof(struct tmu_sampler_config, field) */
	double lo, hi;              /* TMU_KEY_U32, TMU_KEY_DOUBLE: inclusive range */
	const char *const *names;   /* TMU_KEY_ENUM: the values (an int-sized enum field) */
	int count;
	const char *doc;
};

struct tmu_plan_ctx;
struct tmu_footprint;
struct tmu_plan;

/*
 * A filter as one row (chosen by the texture unit at create time, as Mesa's
 * softpipe chooses its sampler functions). Every member but plan may be
 * NULL/0: no own fields, no count, no options, label = the name.
 */
struct tmu_filter_row {
	/* the tap planner (tmu/tmu_filters.h) */
	void (*plan)(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
		     double s, double t, struct tmu_plan *plan);
	/* the planner of an explicit-LOD request (textureLod) at lambda =
	 * lod + lod_bias, unclamped (docs/math.md 10); NULL: one isotropic
	 * trilinear lookup at lambda (tmu_plan_lod_trilinear), which is what
	 * the filters that need a footprint do */
	void (*plan_lod)(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			 struct tmu_plan *plan);
	/* the planner of a 3D texture (docs/math.md 11) at lambda (bias and
	 * min/max LOD applied: from the 3D footprint, or an explicit LOD) and
	 * (s, t, r); NULL: the filter does not sample 3D textures
	 * (tmu_unit_create refuses them) */
	void (*plan_3d)(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			double r, struct tmu_plan *plan);
	/* sets the filter's own fields to their defaults */
	void (*defaults)(struct tmu_sampler_config *cfg);
	/* checks the filter's own fields (whatever the filter selected):
	 * 0, or -1 naming the key in err */
	int (*check)(const struct tmu_sampler_config *cfg, char *err, size_t errlen);
	/* the spec's trailing number ("aniso16"); NULL: the filter takes none */
	void (*count)(struct tmu_sampler_config *cfg, unsigned n);
	/* one ':'-option; returns whether it was one of the filter's */
	bool (*option)(struct tmu_sampler_config *cfg, const char *opt);
	/* the short label when it is more than the name */
	void (*label)(const struct tmu_sampler_config *cfg, char *buf, size_t n);
	const struct tmu_filter_key *keys;
	size_t n_keys;
	/* the 2D planner emits plain bilinear ops only (through tmu_plan's
	 * lookups) and rewrites no tap: the one-pass road may take it
	 * (tmu_plan.h, struct tmu_pass) */
	bool one_pass;
};

#define TMU_FILTER_ROW_DECL_(e, name) extern const struct tmu_filter_row tmu_filter_row_##name;
TMU_FILTERS(TMU_FILTER_ROW_DECL_, TMU_FILTER_SKIP_)
#undef TMU_FILTER_ROW_DECL_

const struct tmu_filter_row *tmu_filter_row(enum tmu_filter f);
/* The filters' own keys, all rows in registry order. */
#define TMU_FILTER_KEYS_MAX 64
size_t tmu_filter_key_count(void);
const struct tmu_filter_key *tmu_filter_key(size_t i);
/* The filter names joined by sep, each taking a count followed by
 * count_suffix ("nearest|...|aniso[N]|..."). */
void tmu_filter_spec_list(char *buf, size_t n, const char *sep, const char *count_suffix);
/* Index of s in names[0..count), or -1 (for the rows' option parsers). */
int tmu_name_find(const char *const *names, int count, const char *s);

extern const char *const tmu_filter_names[TMU_FILTER_COUNT];
extern const char *const tmu_wrap_names[TMU_WRAP_COUNT];
extern const char *const tmu_mip_names[TMU_MIP_COUNT];
extern const char *const tmu_aniso_lod_names[TMU_ANISO_LOD_COUNT];
extern const char *const tmu_ewa_weights_names[TMU_EWA_WEIGHTS_COUNT];
extern const char *const tmu_ewa_level_names[TMU_EWA_LEVEL_COUNT];
extern const char *const tmu_ewa_edge_names[TMU_EWA_EDGE_COUNT];
extern const char *const tmu_me_mode_names[TMU_ME_MODE_COUNT];
extern const char *const tmu_me_variant_names[TMU_ME_VARIANT_COUNT];
extern const char *const tmu_me_below_names[TMU_ME_BELOW_COUNT];

const char *tmu_filter_name(enum tmu_filter f);
const char *tmu_wrap_name(enum tmu_wrap w);
const char *tmu_mip_name(enum tmu_mip m);

#endif
