/*
 * mem_layout.h — texture memory layouts: (level, x, y) -> byte address.
 *
 * Models: how a texture's texels sit in memory. An element is the unit the
 * layout places: one texel for uncompressed formats, one block of
 * elem_w x elem_h texels for block-compressed ones (a texel access touches its
 * block). Every layout is a bijection from a level's elements onto distinct,
 * element-aligned byte addresses inside that level's span; levels are placed
 * one after another, each base aligned to level_align. Padding (pitch, partial
 * blocks and tiles, power-of-two Morton squares, alignment gaps) is counted.
 *   linear       row-major, row pitch rounded up to pitch_align bytes
 *   blocked      block_w x block_h elements stored contiguously (row-major
 *                inside), blocks row-major
 *   6d           Hakura & Gupta 1997: blocks grouped into super_w x super_h
 *                superblocks, row-major at every level
 *   morton       Z-order over the level padded to powers of two per axis
 *                (square Morton core, the longer axis's high bits on top)
 *   ytile        Intel Y-tile-like: 4 KB tiles of 128 B x 32 rows, made of
 *                16 B-wide columns of 32 rows (a 64 B line = 16 B x 4 rows)
 *   blocklinear  NVIDIA block-linear-like: GOBs of 64 B x 8 rows (sectors of
 *                16 B x 2 rows swizzled inside), blocks of 1 x gob_blocks GOBs
 *                stacked vertically, block height shrunk for short levels
 *                as drivers do
 *   xorblock     blocked, with each element's column inside its block XORed
 *                with its row shifted left by one (mod block_w): a 2x2 quad
 *                lands on four distinct words mod 4, as GPUs swizzle to
 *                spread banks; not separable (docs/memory.md gives the formula)
 * Slices (docs/memory.md, "Arrays, cube maps and 3D textures"):
 *   arrays, cube maps (6 faces = layers 0..5): every layer holds its whole
 *                mip chain placed exactly as a 2D texture's, layer z at
 *                z * layer_stride, layer_stride = the chain's span rounded
 *                up to level_align (D3D's subresource order)
 *   3D           level k holds depth_k slices. blocked: 3D blocks of
 *                block_w x block_h x block_d elements (x, then y, then z
 *                inside), blocks in x, then y, then z order; morton: Z-order
 *                over the level padded to powers of two per axis, the bits
 *                of x, y, z interleaved round-robin while an axis has bits;
 *                every other kind: its 2D layout per slice, slices one after
 *                another at slice_pitch = the slice's 2D span (for linear
 *                that is the exact layout; for 6d, ytile, blocklinear and
 *                xorblock a shortcut: real drivers tile 3D differently)
 * Leaves out: bank/channel swizzles applied by real memory controllers (the
 * DRAM model maps addresses itself), cube-map arrays (an array of 6n
 * layers places them the same way), 3D block compression (a slice's
 * elements are 2D blocks).
 * References: Hakura & Gupta, ISCA 1997; Intel PRM "Memory Views / Tiling";
 * NVIDIA Tegra TRM block-linear description.
 */
#ifndef MEM_LAYOUT_H
#define MEM_LAYOUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define MEM_LAYOUT_MAX_LEVELS 16

/*
 * The kinds, one row each: the enum value and the key name (layout.kind).
 * Each kind's placement and address function are its row in mem_layout.c's
 * table; a new layout is one line here plus its row there (docs/memory.md,
 * "Layouts").
 */
#define MEM_LAYOUT_KINDS(X)                                                     \
	X(LINEAR, "linear") X(BLOCKED, "blocked") X(6D, "6d") X(MORTON, "morton")  \
	X(YTILE, "ytile") X(BLOCKLINEAR, "blocklinear") X(XORBLOCK, "xorblock")

enum mem_layout_kind {
#define MEM_LAYOUT_ENUM(id, name) MEM_LAYOUT_##id,
	MEM_LAYOUT_KINDS(MEM_LAYOUT_ENUM)
#undef MEM_LAYOUT_ENUM
	MEM_LAYOUT_KIND_COUNT
};

struct mem_layout_config {
	enum mem_layout_kind kind;
	uint32_t pitch_align;     /* bytes, power of two: linear row pitch multiple */
	uint32_t block_w, block_h;/* elements per block, powers of two (blocked, 6d) */
	uint32_t super_w, super_h;/* blocks per superblock, powers of two (6d) */
	uint32_t gob_blocks;      /* GOBs per block vertically, power of two 1..32 (blocklinear) */
	uint32_t level_align;     /* bytes, power of two: each level's base is a multiple */
	uint64_t base;            /* byte address of level 0, a multiple of level_align */
	uint32_t block_d;         /* slices per block, power of two 1..256 (blocked on 3D
	                             textures only; default 1: 2D blocks stacked) */
};

struct mem_layout_level {
	uint64_t base;            /* first byte of the level (of layer 0 for arrays) */
	uint64_t span;            /* bytes the level occupies, padding included: of one
	                             layer for arrays and cube maps (layer z's level is
	                             [base + z * layer_stride, + span)), of every slice
	                             for 3D */
	uint32_t width, height;   /* elements */
	uint32_t depth;           /* slices: 3D depth of the level; 1 for 2D and arrays */
	uint32_t row_units;       /* linear: pitch bytes; tiled kinds: tiles/blocks per row;
	                             3D morton: log2 of the padded width */
	uint32_t rows;            /* linear: rows; tiled kinds: tile/block rows;
	                             3D morton: log2 of the padded height */
	uint32_t shift;           /* blocklinear: log2 GOBs per block for this level;
	                             morton: log2 of the square core's side;
	                             3D morton: log2 of the padded depth */
	uint32_t x_major;         /* morton: 1 when the padded width exceeds the height */
	uint64_t slice_pitch;     /* 3D kinds stacked per slice: bytes from slice z to
	                             z + 1 (the 2D span of one slice); 0 otherwise */
};

struct mem_layout {
	struct mem_layout_config cfg;
	unsigned levels;
	uint32_t elem_bytes;          /* bytes per element */
	uint32_t elem_wshift, elem_hshift; /* log2 of texels per element per axis */
	uint32_t bw_shift, bh_shift;  /* log2 block_w, block_h */
	uint32_t sw_shift, sh_shift;  /* log2 super_w, super_h */
	uint32_t bd_shift;            /* log2 block_d (3D blocked) */
	bool volume;                  /* a 3D texture: slices are a third axis */
	uint32_t layers;              /* array layers or cube faces; 1 for 2D and 3D */
	uint64_t layer_stride;        /* bytes from layer z to z + 1 (0 with one layer) */
	struct mem_layout_level lvl[MEM_LAYOUT_MAX_LEVELS];
	uint64_t end;                 /* one past the last byte of the last level (of
	                                 the last layer) */
	uint64_t data_bytes;          /* elements * elem_bytes over all levels and slices */
};

const char *mem_layout_kind_name(enum mem_layout_kind k);
extern const char *const mem_layout_kind_names[MEM_LAYOUT_KIND_COUNT];
/* Parses a kind name; returns the kind or -1. */
int mem_layout_kind_parse(const char *s);

struct mem_layout_config mem_layout_config_default(void);
/* Returns 0, or -1 with a reason naming the field. */
int mem_layout_config_check(const struct mem_layout_config *cfg, char *err, size_t errlen);

/*
 * Places a texture: `levels` levels of widths[k] x heights[k] texels, elements
 * of elem_w x elem_h texels (powers of two; 1 x 1 for uncompressed) and
 * elem_bytes bytes. Returns 0, or -1 with a reason (bad configuration, an
 * element size the layout cannot hold, a span that overflows 64 bits).
 */
int mem_layout_init(struct mem_layout *l, const struct mem_layout_config *cfg,
		    unsigned levels, const uint32_t *widths, const uint32_t *heights,
		    uint32_t elem_bytes, uint32_t elem_w, uint32_t elem_h,
		    char *err, size_t errlen);

/*
 * The same for any texture type: depths[k] is level k's slices (NULL: one
 * each). With volume false the slices are layers (an array or a cube map's
 * faces) and every level must have the same count; with volume true (a 3D
 * texture) depths[k] is level k's depth (max(1, D >> k)). Depth 1 with
 * volume false is exactly mem_layout_init. Slices are 1..65536.
 */
int mem_layout_init_typed(struct mem_layout *l, const struct mem_layout_config *cfg,
			  unsigned levels, const uint32_t *widths, const uint32_t *heights,
			  const uint32_t *depths, bool volume, uint32_t elem_bytes,
			  uint32_t elem_w, uint32_t elem_h, char *err, size_t errlen);

/*
 * Moves a placed layout to start at `base` (a multiple of level_align):
 * every level and the end shift by base - cfg.base, which is exactly the
 * layout mem_layout_init would place with cfg.base = base. Rebuild the
 * mem_layout_sep tables afterwards. Returns 0, or -1 (base misaligned, or
 * the end would pass 2^64) with a reason.
 */
int mem_layout_rebase(struct mem_layout *l, uint64_t base, char *err, size_t errlen);

/* The alignment a base of this layout keeps its tiles at: level_align, or
 * the kind's tile (block, superblock, Y tile, block-linear block) when
 * larger — the largest power of two dividing the tile's bytes, at most
 * 2^30. A power of two. */
uint64_t mem_layout_align(const struct mem_layout *l);

/* Byte address of the element holding texel (x, y) of a level; x, y in range.
 * Slice 0 of a texture with slices. */
uint64_t mem_layout_addr(const struct mem_layout *l, unsigned level, uint32_t x, uint32_t y);
/* The same in slice z (layer, face or 3D slice) of the level; z < its slices. */
uint64_t mem_layout_addr3(const struct mem_layout *l, unsigned level, uint32_t x, uint32_t y,
			  uint32_t z);

/* Padding overhead: (end - base) / data_bytes - 1, a fraction >= 0. */
double mem_layout_padding(const struct mem_layout *l);

/* Whether a kind's address is separable (see mem_layout_sep). */
bool mem_layout_kind_separable(enum mem_layout_kind k);

/*
 * The hot path's addresses. For a separable kind the byte address of texel
 * (x, y) of level k is col[k][x] + row[k][y] (row includes the level's base),
 * because the layout's address is a sum of terms that each depend on x alone
 * or on y alone. The tables hold the two parts in texel coordinates, so a hot
 * loop's address is two loads and an add. They are built from
 * mem_layout_addr, and tests/test_memsim.c checks the sum against it at every
 * texel of every separable kind. A kind that is not separable (xorblock) has
 * no tables (col and row are NULL, separable is false): mem_layout_sep_addr
 * calls the general address function on the copy of the layout kept here.
 * A texture with slices (sliced: layers > 1 or 3D) has a third table per
 * level, slc[k][z], and the address is col + row + slc: arrays' slc[k][z] =
 * z * layer_stride; 3D linear, blocked and morton are sums of an x, a y and a
 * z term too, as is every stacked kind (z * slice_pitch). A 2D layout has no
 * slc tables (NULL), so the 2D hot path is the two-term sum.
 */
struct mem_layout_sep {
	unsigned levels;
	bool separable;
	bool sliced;              /* the texture has slices (layers > 1 or 3D); a
	                             separable one has the slc tables */
	uint32_t width[MEM_LAYOUT_MAX_LEVELS], height[MEM_LAYOUT_MAX_LEVELS]; /* texels */
	uint32_t depth[MEM_LAYOUT_MAX_LEVELS]; /* slices (layers for arrays, 1 for 2D) */
	const uint64_t *col[MEM_LAYOUT_MAX_LEVELS], *row[MEM_LAYOUT_MAX_LEVELS];
	const uint64_t *slc[MEM_LAYOUT_MAX_LEVELS]; /* NULL unless sliced (and separable) */
	uint64_t *store;
	struct mem_layout layout; /* the general path */
};

/* Tabulates layout l; returns 0, or -1 (out of memory) with a reason. */
int mem_layout_sep_init(struct mem_layout_sep *t, const struct mem_layout *l, char *err,
			size_t errlen);
void mem_layout_sep_free(struct mem_layout_sep *t);

/* The tables' sum alone: only for a separable t (a loop that checked
 * t->separable once, and wants no call in its body). */
static inline uint64_t mem_layout_sep_table_addr(const struct mem_layout_sep *t, unsigned level,
						 uint32_t x, uint32_t y)
{
	return t->col[level][x] + t->row[level][y];
}

/* Any layout: the tables' sum, or the address function when not separable. */
static inline uint64_t mem_layout_sep_addr(const struct mem_layout_sep *t, unsigned level,
					   uint32_t x, uint32_t y)
{
	if (__builtin_expect(!t->separable, 0))
		return mem_layout_addr(&t->layout, level, x, y);
	return t->col[level][x] + t->row[level][y];
}

/* The tables' three-term sum: only for a separable, sliced t. */
static inline uint64_t mem_layout_sep_table_addr3(const struct mem_layout_sep *t, unsigned level,
						  uint32_t x, uint32_t y, uint32_t z)
{
	return t->col[level][x] + t->row[level][y] + t->slc[level][z];
}

/* Any layout, any slice: the tables' sum (two terms for 2D, three with
 * slices), or the address function when not separable. */
static inline uint64_t mem_layout_sep_addr3(const struct mem_layout_sep *t, unsigned level,
					    uint32_t x, uint32_t y, uint32_t z)
{
	if (__builtin_expect(!t->separable, 0))
		return mem_layout_addr3(&t->layout, level, x, y, z);
	uint64_t a = t->col[level][x] + t->row[level][y];
	return t->sliced ? a + t->slc[level][z] : a;
}

#endif
