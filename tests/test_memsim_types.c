/* test_memsim_types.c — the memory side of texture types and of several
 * textures: layouts with slices (arrays, cube maps, 3D) and their tables,
 * rebasing, the allocator, and per-texture counters with their
 * conservation laws in functional and timed mode. */
#include <stdlib.h>
#include <string.h>

#include "mem_alloc.h"
#include "mem_hier.h"
#include "mem_layout.h"
#include "tmu_mem.h"
#include "tmu_pipe.h"
#include "tmu_texture.h"
#include "tmusim_alloc.h"
#include "test.h"

enum ttype { T_2D, T_ARRAY, T_CUBE, T_3D, T_COUNT };
static const char *const ttype_names[T_COUNT] = { "2d", "array", "cube", "3d" };

/* A full chain of w x h (x d for 3D; d layers for arrays and cubes). */
static unsigned chain(enum ttype t, uint32_t w0, uint32_t h0, uint32_t d0, uint32_t *w,
		      uint32_t *h, uint32_t *d)
{
	unsigned n = 0;
	for (uint32_t x = w0, y = h0, z = t == T_3D ? d0 : 1;;) {
		w[n] = x;
		h[n] = y;
		d[n++] = t == T_3D ? z : t == T_2D ? 1 : d0;
		if (x == 1 && y == 1 && z == 1)
			break;
		x = x > 1 ? x / 2 : 1;
		y = y > 1 ? y / 2 : 1;
		z = z > 1 ? z / 2 : 1;
	}
	return n;
}

static int init_typed(struct mem_layout *l, const struct mem_layout_config *c, enum ttype t,
		      unsigned n, const uint32_t *w, const uint32_t *h, const uint32_t *d,
		      uint32_t eb, uint32_t ew, uint32_t eh)
{
	char msg[300];
	int rc = mem_layout_init_typed(l, c, n, w, h, d, t == T_3D, eb, ew, eh, msg, sizeof(msg));
	if (rc < 0)
		fprintf(stderr, "  init: %s\n", msg);
	return rc;
}

/*
 * Every element of every level and slice gets a distinct, element-aligned
 * address inside its level's extent (an array layer's level: [base + z *
 * layer_stride, + span); a 3D level: [base, base + span)); no two elements
 * share a byte; the levels of a layer do not overlap and keep their
 * alignment; end and data_bytes are right.
 */
static bool typed_is_bijection(const struct mem_layout *l, const uint32_t *w, const uint32_t *h,
			       const uint32_t *d)
{
	uint64_t total = l->end - l->cfg.base;
	uint8_t *seen = calloc(total ? total : 1, 1);
	if (!seen)
		return false;
	bool ok = true;
	uint32_t ew = 1u << l->elem_wshift, eh = 1u << l->elem_hshift, eb = l->elem_bytes;
	uint64_t elems = 0, prev_end = l->cfg.base;
	for (unsigned k = 0; k < l->levels && ok; k++) {
		const struct mem_layout_level *v = &l->lvl[k];
		ok &= v->base >= prev_end && v->base % l->cfg.level_align == 0;
		prev_end = v->base + v->span;
		for (uint32_t z = 0; z < d[k] && ok; z++) {
			uint64_t lo = v->base + (l->volume ? 0 : z * l->layer_stride);
			uint64_t hi = lo + v->span;
			for (uint32_t y = 0; y < h[k] && ok; y += eh) {
				for (uint32_t x = 0; x < w[k] && ok; x += ew) {
					uint64_t a = mem_layout_addr3(l, k, x, y, z);
					ok &= a >= lo && a + eb <= hi && (a - v->base) % eb == 0;
					if (!ok) {
						fprintf(stderr, "  level %u (%u,%u,%u) at %llu outside [%llu,%llu)\n",
							k, x, y, z, (unsigned long long)a,
							(unsigned long long)lo, (unsigned long long)hi);
						break;
					}
					for (uint32_t b = 0; b < eb; b++) {
						ok &= !seen[a - l->cfg.base + b];
						seen[a - l->cfg.base + b] = 1;
					}
					/* every texel of the element maps to it */
					if (ew > 1 || eh > 1)
						ok &= mem_layout_addr3(l, k, x + ew - 1 < w[k] ? x + ew - 1 : x,
								       y + eh - 1 < h[k] ? y + eh - 1 : y,
								       z) == a;
					if (z == 0)
						ok &= mem_layout_addr(l, k, x, y) == a;
					elems++;
				}
			}
		}
	}
	ok &= l->end == (l->layers > 1 ? prev_end + (l->layers - 1) * l->layer_stride : prev_end);
	if (l->layers > 1)
		ok &= l->layer_stride % l->cfg.level_align == 0 &&
		      l->layer_stride >= prev_end - l->cfg.base;
	ok &= l->data_bytes == elems * eb;
	ok &= mem_layout_padding(l) >= 0;
	free(seen);
	return ok;
}

TEST(typed_layouts_are_bijections)
{
	static const uint32_t sizes[][3] = { { 16, 16, 4 }, { 37, 23, 5 }, { 7, 9, 3 }, { 1, 1, 1 },
					     { 12, 3, 17 } };
	static const uint32_t ebytes[] = { 1, 4, 16 };
	static const uint32_t bds[] = { 1, 2, 4 };
	unsigned bad = 0, runs = 0;
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++)
		for (int t = 0; t < T_COUNT; t++)
			for (size_t s = 0; s < sizeof(sizes) / sizeof(sizes[0]); s++)
				for (size_t e = 0; e < 3; e++)
					for (size_t b = 0; b < 3; b++) {
						uint32_t w0 = sizes[s][0], h0 = sizes[s][1], d0 = sizes[s][2];
						if (t == T_CUBE) {
							h0 = w0;
							d0 = 6;
						}
						struct mem_layout_config c = mem_layout_config_default();
						c.kind = (enum mem_layout_kind)kind;
						c.level_align = 256;
						c.super_w = 4;
						c.super_h = 2;
						c.gob_blocks = 4;
						c.block_d = bds[b];
						uint32_t w[16], h[16], d[16];
						unsigned n = chain((enum ttype)t, w0, h0, d0, w, h, d);
						struct mem_layout l;
						runs++;
						if (!CHECK(init_typed(&l, &c, (enum ttype)t, n, w, h, d,
								      ebytes[e], 1, 1) == 0))
							continue;
						if (!typed_is_bijection(&l, w, h, d)) {
							bad++;
							fprintf(stderr, "  %s %s %ux%ux%u %u B block_d %u\n",
								mem_layout_kind_name(c.kind), ttype_names[t],
								w0, h0, d0, ebytes[e], bds[b]);
						}
					}
	CHECK_EQ(bad, 0);
	CHECK(runs == MEM_LAYOUT_KIND_COUNT * T_COUNT * 5 * 3 * 3);
	/* 4x4 compressed-block elements of 8 and 16 bytes, every kind and type */
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++)
		for (int t = 0; t < T_COUNT; t++)
			for (uint32_t eb = 8; eb <= 16; eb += 8) {
				struct mem_layout_config c = mem_layout_config_default();
				c.kind = (enum mem_layout_kind)kind;
				c.block_d = 2;
				uint32_t w[16], h[16], d[16];
				unsigned n = chain((enum ttype)t, 64, t == T_CUBE ? 64 : 20,
						   t == T_CUBE ? 6 : 3, w, h, d);
				struct mem_layout l;
				if (CHECK(init_typed(&l, &c, (enum ttype)t, n, w, h, d, eb, 4, 4) == 0) &&
				    !CHECK(typed_is_bijection(&l, w, h, d)))
					fprintf(stderr, "  %s %s blocks of %u B\n",
						mem_layout_kind_name(c.kind), ttype_names[t], eb);
			}
}

TEST(typed_2d_equals_the_2d_layout)
{
	/* depth 1 (NULL depths, or ones, not a volume) is mem_layout_init exactly */
	uint32_t w[16], h[16], d[16];
	unsigned n = chain(T_2D, 37, 23, 1, w, h, d);
	char msg[300];
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++) {
		struct mem_layout_config c = mem_layout_config_default();
		c.kind = (enum mem_layout_kind)kind;
		c.block_d = 4;   /* ignored by 2D */
		struct mem_layout a, b, e;
		CHECK(mem_layout_init(&a, &c, n, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
		CHECK(mem_layout_init_typed(&b, &c, n, w, h, d, false, 4, 1, 1, msg, sizeof(msg)) == 0);
		CHECK(mem_layout_init_typed(&e, &c, n, w, h, NULL, false, 4, 1, 1, msg, sizeof(msg)) == 0);
		CHECK(memcmp(&a, &b, sizeof(a)) == 0);
		CHECK(memcmp(&a, &e, sizeof(a)) == 0);
		CHECK_EQ(a.layers, 1);
		CHECK_EQ(a.layer_stride, 0);
		struct mem_layout_sep t;
		if (CHECK(mem_layout_sep_init(&t, &a, msg, sizeof(msg)) == 0)) {
			CHECK(!t.sliced);
			for (unsigned k = 0; k < n; k++)
				CHECK(t.slc[k] == NULL);
			mem_layout_sep_free(&t);
		}
	}
}

TEST(typed_tables_equal_the_address_function)
{
	/* col[x] + row[y] + slc[z] == addr3(x, y, z) at every texel of every
	 * level and slice, every kind and type, odd sizes, texels and blocks */
	struct { uint32_t eb, ew, eh, bw, bh, bd; } el[] = {
		{ 4, 1, 1, 4, 4, 4 }, { 1, 1, 1, 8, 2, 2 }, { 16, 1, 1, 2, 8, 1 }, { 8, 4, 4, 4, 4, 2 },
	};
	char msg[300];
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++)
		for (int tt = 0; tt < T_COUNT; tt++)
			for (size_t e = 0; e < sizeof(el) / sizeof(el[0]); e++) {
				struct mem_layout_config c = mem_layout_config_default();
				c.kind = (enum mem_layout_kind)kind;
				c.block_w = el[e].bw;
				c.block_h = el[e].bh;
				c.block_d = el[e].bd;
				c.super_w = 2;
				c.gob_blocks = 2;
				uint32_t w[16], h[16], d[16];
				unsigned n = chain((enum ttype)tt, tt == T_CUBE ? 19 : 37,
						   19, tt == T_CUBE ? 6 : 7, w, h, d);
				struct mem_layout l;
				struct mem_layout_sep t;
				if (!CHECK(init_typed(&l, &c, (enum ttype)tt, n, w, h, d, el[e].eb, el[e].ew,
						      el[e].eh) == 0) ||
				    !CHECK(mem_layout_sep_init(&t, &l, msg, sizeof(msg)) == 0))
					continue;
				CHECK(t.separable == mem_layout_kind_separable(c.kind));
				CHECK(t.sliced == (tt != T_2D));
				uint64_t bad = 0;
				for (unsigned k = 0; k < n; k++) {
					CHECK_EQ(t.depth[k], d[k]);
					CHECK((t.slc[k] != NULL) == (t.sliced && t.separable));
					for (uint32_t z = 0; z < d[k]; z++)
						for (uint32_t y = 0; y < t.height[k]; y++)
							for (uint32_t x = 0; x < t.width[k]; x++) {
								uint64_t a = mem_layout_addr3(&l, k, x, y, z);
								bad += mem_layout_sep_addr3(&t, k, x, y, z) != a;
								if (t.separable && t.sliced)
									bad += mem_layout_sep_table_addr3(&t, k, x, y, z) != a;
								if (z == 0)
									bad += mem_layout_sep_addr(&t, k, x, y) !=
									       mem_layout_addr(&l, k, x, y);
							}
				}
				if (!CHECK_EQ(bad, 0))
					fprintf(stderr, "  %s %s element %zu\n", mem_layout_kind_name(c.kind),
						ttype_names[tt], e);
				mem_layout_sep_free(&t);
			}
}

TEST(typed_known_addresses)
{
	struct mem_layout_config c = mem_layout_config_default();
	struct mem_layout l;
	char msg[300];
	/* an array of 3 layers, 16x16 RGBA8 + 8x8 + ... blocked, levels at
	 * 4096: chain = 5 levels, last at 4 * 4096, span 64 (1x1 padded to a
	 * 4x4 block): stride = 5 * 4096 */
	uint32_t w[16], h[16], d[16];
	unsigned n = chain(T_ARRAY, 16, 16, 3, w, h, d);
	CHECK_EQ(n, 5);
	CHECK(init_typed(&l, &c, T_ARRAY, n, w, h, d, 4, 1, 1) == 0);
	CHECK_EQ(l.layer_stride, 5 * 4096);
	CHECK_EQ(l.end, 2 * 5 * 4096 + 4 * 4096 + 64);
	CHECK_EQ(mem_layout_addr3(&l, 0, 1, 1, 2), 2 * 5 * 4096 + 20);
	CHECK_EQ(mem_layout_addr3(&l, 1, 0, 0, 1), 5 * 4096 + 4096);
	CHECK_EQ(l.data_bytes, 3 * 4 * (256 + 64 + 16 + 4 + 1));

	/* 3D linear 10x10x3: pitch 64 B (40 rounded), slice pitch 640 */
	c.kind = MEM_LAYOUT_LINEAR;
	n = chain(T_3D, 10, 10, 3, w, h, d);
	CHECK(init_typed(&l, &c, T_3D, n, w, h, d, 4, 1, 1) == 0);
	CHECK_EQ(l.lvl[0].slice_pitch, 640);
	CHECK_EQ(l.lvl[0].span, 3 * 640);
	CHECK_EQ(mem_layout_addr3(&l, 0, 3, 1, 2), 2 * 640 + 64 + 12);
	CHECK_EQ(l.lvl[1].depth, 1);   /* max(1, 3 >> 1) */

	/* 3D blocked 4x4x2 blocks of RGBA8 (128 B) over 8x4x4: blocks in x, y, z */
	c.kind = MEM_LAYOUT_BLOCKED;
	c.block_d = 2;
	n = chain(T_3D, 8, 4, 4, w, h, d);
	CHECK(init_typed(&l, &c, T_3D, n, w, h, d, 4, 1, 1) == 0);
	CHECK_EQ(mem_layout_addr3(&l, 0, 1, 0, 0), 4);
	CHECK_EQ(mem_layout_addr3(&l, 0, 0, 1, 0), 16);
	CHECK_EQ(mem_layout_addr3(&l, 0, 0, 0, 1), 64);     /* the block's second slice */
	CHECK_EQ(mem_layout_addr3(&l, 0, 4, 0, 0), 128);    /* next block in x */
	CHECK_EQ(mem_layout_addr3(&l, 0, 0, 0, 2), 256);    /* next slab of two slices */
	CHECK_EQ(mem_layout_addr3(&l, 0, 5, 2, 3), 256 + 128 + 64 + 2 * 16 + 4);
	CHECK_EQ(mem_layout_align(&l), 4096);
	/* block_d 1: 2D blocks stacked slice after slice */
	c.block_d = 1;
	CHECK(init_typed(&l, &c, T_3D, n, w, h, d, 4, 1, 1) == 0);
	CHECK_EQ(mem_layout_addr3(&l, 0, 0, 0, 1), 128);

	/* 3D morton 4x4x4 RGBA8: bits x0 y0 z0 x1 y1 z1 */
	c.kind = MEM_LAYOUT_MORTON;
	n = chain(T_3D, 4, 4, 4, w, h, d);
	CHECK(init_typed(&l, &c, T_3D, n, w, h, d, 4, 1, 1) == 0);
	CHECK_EQ(mem_layout_addr3(&l, 0, 1, 0, 0), 4);
	CHECK_EQ(mem_layout_addr3(&l, 0, 0, 1, 0), 8);
	CHECK_EQ(mem_layout_addr3(&l, 0, 0, 0, 1), 16);
	CHECK_EQ(mem_layout_addr3(&l, 0, 2, 0, 0), 32);
	CHECK_EQ(mem_layout_addr3(&l, 0, 3, 3, 3), 63 * 4);
	/* 8x2x2: the cube's bits (x0 y0 z0), then x's two more on top */
	n = chain(T_3D, 8, 2, 2, w, h, d);
	CHECK(init_typed(&l, &c, T_3D, n, w, h, d, 4, 1, 1) == 0);
	CHECK_EQ(mem_layout_addr3(&l, 0, 2, 0, 0), 32);
	CHECK_EQ(mem_layout_addr3(&l, 0, 4, 1, 1), (16 + 2 + 4) * 4);
	/* a volume of depth 1 orders like 2D morton (its round-robin rule) */
	uint32_t w2[1] = { 8 }, h2[1] = { 4 }, d1[1] = { 1 };
	struct mem_layout m2;
	CHECK(mem_layout_init(&m2, &c, 1, w2, h2, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK(init_typed(&l, &c, T_3D, 1, w2, h2, d1, 4, 1, 1) == 0);
	unsigned diff = 0;
	for (uint32_t y = 0; y < 4; y++)
		for (uint32_t x = 0; x < 8; x++)
			diff += mem_layout_addr(&m2, 0, x, y) != mem_layout_addr3(&l, 0, x, y, 0);
	CHECK_EQ(diff, 0);

	/* bad inputs */
	c = mem_layout_config_default();
	c.block_d = 3;
	CHECK(mem_layout_init_typed(&l, &c, 1, w2, h2, d1, true, 4, 1, 1, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "layout.block_d");
	c = mem_layout_config_default();
	uint32_t dd[2] = { 6, 5 }, ww[2] = { 4, 2 }, hh[2] = { 4, 2 };
	CHECK(mem_layout_init_typed(&l, &c, 2, ww, hh, dd, false, 4, 1, 1, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "layers");
	dd[0] = 0;
	CHECK(mem_layout_init_typed(&l, &c, 1, ww, hh, dd, true, 4, 1, 1, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "slices");
	/* 65536 layers of a 65536 x 65536 level of 64 B texels: 2^54 B, from
	 * 2^64 - 2^50 */
	uint32_t big[1] = { 65536 }, many[1] = { 65536 };
	c.base = UINT64_MAX - (1ull << 50) + 1;
	msg[0] = 0;
	CHECK(mem_layout_init_typed(&l, &c, 1, big, big, many, false, 64, 1, 1, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "64-bit");
	c.base = 0;
	CHECK(mem_layout_init_typed(&l, &c, 1, big, big, many, false, 64, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(l.end, 65536ull << 38);
	/* the second level's aligned base passes 2^64 */
	c.base = UINT64_MAX - 4095;
	msg[0] = 0;
	CHECK(mem_layout_init_typed(&l, &c, 2, ww, hh, NULL, false, 4, 1, 1, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "64-bit");
}

TEST(layout_rebase_equals_placing_at_the_base)
{
	char msg[300];
	uint32_t w[16], h[16], d[16];
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++)
		for (int t = 0; t < T_COUNT; t++) {
			struct mem_layout_config c = mem_layout_config_default();
			c.kind = (enum mem_layout_kind)kind;
			c.block_d = 2;
			unsigned n = chain((enum ttype)t, 24, t == T_CUBE ? 24 : 10, t == T_CUBE ? 6 : 3,
					   w, h, d);
			struct mem_layout a, b;
			CHECK(init_typed(&a, &c, (enum ttype)t, n, w, h, d, 4, 1, 1) == 0);
			c.base = 7 * 4096;
			CHECK(init_typed(&b, &c, (enum ttype)t, n, w, h, d, 4, 1, 1) == 0);
			CHECK(mem_layout_rebase(&a, 7 * 4096, msg, sizeof(msg)) == 0);
			CHECK(memcmp(&a, &b, sizeof(a)) == 0);
			CHECK(mem_layout_rebase(&a, 0, msg, sizeof(msg)) == 0);
			CHECK_EQ(a.lvl[0].base, 0);
			CHECK(mem_layout_rebase(&a, 100, msg, sizeof(msg)) < 0);
			CHECK_CONTAINS(msg, "layout.level_align");
			CHECK(mem_layout_rebase(&a, UINT64_MAX - 4095, msg, sizeof(msg)) < 0);
			CHECK_CONTAINS(msg, "64-bit");
			CHECK_EQ(a.cfg.base, 0);
			uint64_t al = mem_layout_align(&a);
			CHECK(al >= c.level_align && (al & (al - 1)) == 0);
		}
	/* a tile larger than level_align decides the alignment */
	struct mem_layout_config c = mem_layout_config_default();
	c.kind = MEM_LAYOUT_YTILE;
	c.level_align = 256;
	struct mem_layout l;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_align(&l), 4096);
	c.kind = MEM_LAYOUT_MORTON;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_align(&l), 256);
}

/* A plan by hand: quads at (x, y) of a level and slice, a point op, and a
 * quad whose taps sit in two slices (a cube-map quad across faces). */
static void hand_plan(struct tmu_plan *p, struct tmu_tap *taps, struct tmu_op *ops,
		      const struct tmu_texture *tex)
{
	uint32_t nt = 0, no = 0;
	for (unsigned k = 0; k < tex->levels; k++) {
		const struct tmu_level *lv = &tex->level[k];
		for (uint32_t z = 0; z < lv->depth; z++) {
			uint32_t x0 = (3 * z + k) % lv->width, y0 = (5 * z + 1) % lv->height;
			uint32_t x1 = (x0 + 1) % lv->width, y1 = (y0 + 1) % lv->height;
			ops[no++] = (struct tmu_op){ nt, 4, 0 };
			uint32_t xs[4] = { x0, x1, x0, x1 }, ys[4] = { y0, y0, y1, y1 };
			for (unsigned i = 0; i < 4; i++)
				taps[nt++] = (struct tmu_tap){ xs[i], ys[i], 0.25f, (uint16_t)k, (uint16_t)z };
			ops[no++] = (struct tmu_op){ nt, 1, 0 };
			taps[nt++] = (struct tmu_tap){ x1, y0, 1.0f, (uint16_t)k, (uint16_t)z };
		}
	}
	if (tex->level[0].depth > 1) {
		ops[no++] = (struct tmu_op){ nt, 4, 0 };
		taps[nt++] = (struct tmu_tap){ 0, 0, 0.25f, 0, 0 };
		taps[nt++] = (struct tmu_tap){ 1, 0, 0.25f, 0, 0 };
		taps[nt++] = (struct tmu_tap){ 0, 1, 0.25f, 0, 1 };
		taps[nt++] = (struct tmu_tap){ 2, 2, 0.25f, 0, 1 };
	}
	memset(p, 0, sizeof(*p));
	p->taps = taps;
	p->ops = ops;
	p->n_taps = p->cap_taps = nt;
	p->n_ops = p->cap_ops = no;
}

TEST(tmu_mem_addresses_use_the_slice)
{
	static const enum tmu_tex_type types[] = { TMU_TEX_2D, TMU_TEX_2D_ARRAY, TMU_TEX_CUBE, TMU_TEX_3D };
	static const uint32_t dims[][3] = { { 32, 16, 1 }, { 32, 16, 5 }, { 16, 16, 6 }, { 16, 8, 8 } };
	static struct tmu_tap taps[4096];
	static struct tmu_op ops[1024];
	char msg[300];
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++)
		for (size_t t = 0; t < 4; t++)
			for (int dec = 0; dec < 2; dec++) {
				struct tmu_texture *tex = tmu_texture_create_typed(
					TMU_FORMAT_RGBA8_SRGB, types[t], dims[t][0], dims[t][1], dims[t][2], 0,
					msg, sizeof(msg));
				if (!CHECK(tex != NULL))
					continue;
				if (dec && !CHECK(tmu_texture_compress(tex, TMU_COMPRESSION_BC1, msg,
									 sizeof(msg)) == 0)) {
					tmu_texture_destroy(tex);
					continue;
				}
				struct mem_layout_config c = mem_layout_config_default();
				c.kind = (enum mem_layout_kind)kind;
				c.block_d = 2;
				struct mem_layout l, fl;
				struct mem_layout_sep s, fs;
				CHECK(tmu_mem_layout(&l, &c, tex, false, msg, sizeof(msg)) == 0);
				CHECK(tmu_mem_layout(&fl, &c, tex, true, msg, sizeof(msg)) == 0);
				CHECK_EQ(l.volume, types[t] == TMU_TEX_3D);
				CHECK_EQ(l.layers, types[t] == TMU_TEX_3D ? 1 : dims[t][2]);
				CHECK(mem_layout_sep_init(&s, &l, msg, sizeof(msg)) == 0);
				CHECK(mem_layout_sep_init(&fs, &fl, msg, sizeof(msg)) == 0);
				struct tmu_plan p;
				hand_plan(&p, taps, ops, tex);
				const struct mem_layout_sep *fill = dec ? &fs : NULL;
				struct tmu_pipe_op *buf = NULL;
				uint32_t cap = 0;
				int64_t n = tmu_mem_plan_ops(&p, &s, fill, &buf, &cap);
				CHECK_EQ(n, p.n_ops);
				unsigned bad = 0;
				for (uint32_t i = 0; n > 0 && i < p.n_ops; i++)
					for (unsigned k = 0; k < ops[i].count; k++) {
						const struct tmu_tap *tp = &taps[ops[i].first + k];
						bad += buf[i].addr[k] != mem_layout_addr3(&l, tp->level, tp->x, tp->y, tp->z);
						if (dec)
							bad += buf[i].fill[k] !=
							       mem_layout_addr3(&fl, tp->level, tp->x, tp->y, tp->z);
					}
				if (!CHECK_EQ(bad, 0))
					fprintf(stderr, "  %s type %zu decoded %d\n", mem_layout_kind_name(c.kind),
						t, dec);
				/* tmu_mem_issue_fill presents the same addresses: the same counts
				 * as the ops given to mem_hier_op_fill directly */
				struct mem_hier_config hc = mem_hier_config_default();
				struct mem_hier *a = mem_hier_create(&hc, msg, sizeof(msg));
				struct mem_hier *b = mem_hier_create(&hc, msg, sizeof(msg));
				struct mem_op_result ra = { 0 }, rb = { 0 };
				uint32_t eb = l.elem_bytes, fb = dec ? fl.elem_bytes : 0;
				CHECK(tmu_mem_issue_fill(&p, &s, eb, fill, fb, a, 0, &ra) == 0);
				for (uint32_t i = 0; n > 0 && i < p.n_ops; i++) {
					struct mem_op_result r;
					CHECK(mem_hier_op_fill(b, 0, buf[i].addr, dec ? buf[i].fill : NULL,
							       buf[i].count, eb, fb, &r) == 0);
					rb.l1_accesses += r.l1_accesses;
					rb.l1_misses += r.l1_misses;
					rb.l2_misses += r.l2_misses;
				}
				CHECK_EQ(ra.l1_accesses, rb.l1_accesses);
				CHECK_EQ(ra.l1_misses, rb.l1_misses);
				CHECK_EQ(ra.l2_misses, rb.l2_misses);
				CHECK_EQ(mem_dram_stats(mem_hier_dram(a))->bytes,
					 mem_dram_stats(mem_hier_dram(b))->bytes);
				CHECK(ra.l1_misses > 0);
				mem_hier_destroy(a);
				mem_hier_destroy(b);
				tmusim_free(buf);
				mem_layout_sep_free(&s);
				mem_layout_sep_free(&fs);
				tmu_texture_destroy(tex);
			}
}

TEST(alloc_places_textures_in_order_aligned_and_disjoint)
{
	char msg[300];
	/* crafted items: spans and alignments */
	const struct mem_alloc_item it[4] = {
		{ 5000, 4096 }, { 100, 256 }, { 70000, 4096 }, { 1, 64 },
	};
	struct mem_alloc_config c = mem_alloc_config_default();
	CHECK_EQ(c.row_bytes, 2048 * 4);  /* gddr6 rows of 2 KB, 4 channels */
	CHECK_EQ(c.policy, MEM_ALLOC_ROW);
	uint64_t b[4], end;
	static const uint64_t want[MEM_ALLOC_POLICY_COUNT][4] = {
		[MEM_ALLOC_ROW] = { 0, 8192, 16384, 90112 },
		[MEM_ALLOC_PACKED] = { 0, 5120, 8192, 78208 },
		[MEM_ALLOC_PAGE] = { 0, 65536, 131072, 262144 },
		[MEM_ALLOC_STAGGER] = { 0, 16384, 32768, 114688 },
	};
	for (int p = 0; p < MEM_ALLOC_POLICY_COUNT; p++) {
		c.policy = (enum mem_alloc_policy)p;
		CHECK(mem_alloc_policy_parse(mem_alloc_policy_name(c.policy)) == p);
		if (!CHECK(mem_alloc_place(&c, 4, it, b, &end, msg, sizeof(msg)) == 0))
			continue;
		for (unsigned i = 0; i < 4; i++) {
			CHECK_EQ(b[i], want[p][i]);
			uint64_t a = it[i].align;
			if (p == MEM_ALLOC_ROW || p == MEM_ALLOC_STAGGER)
				a = a > c.row_bytes ? a : c.row_bytes;
			if (p == MEM_ALLOC_PAGE)
				a = 65536;
			CHECK(b[i] % a == 0);
			if (i)
				CHECK(b[i] >= b[i - 1] + it[i - 1].bytes);
		}
		CHECK_EQ(end, b[3] + 1);
		/* a single texture at base 0 stays at 0 */
		CHECK(mem_alloc_place(&c, 1, &it[2], b, &end, msg, sizeof(msg)) == 0);
		CHECK_EQ(b[0], 0);
		CHECK_EQ(end, 70000);
	}
	/* stagger: with spans of whole bank rotations the bases' banks differ */
	struct mem_dram_config dc = mem_dram_config_default();
	struct mem_dram *dram = mem_dram_create(&dc, msg, sizeof(msg));
	if (CHECK(dram != NULL)) {
		uint32_t banks = dc.bank_groups * dc.banks_per_group;
		struct mem_alloc_item big[4];
		for (unsigned i = 0; i < 4; i++)
			big[i] = (struct mem_alloc_item){ (uint64_t)banks * c.row_bytes * (i + 1), 4096 };
		c.policy = MEM_ALLOC_STAGGER;
		CHECK(mem_alloc_place(&c, 4, big, b, NULL, msg, sizeof(msg)) == 0);
		uint32_t seen = 0;
		for (unsigned i = 0; i < 4; i++) {
			struct mem_dram_addr m;
			mem_dram_decode(dram, b[i], &m);
			seen |= 1u << (m.bank_group * dc.banks_per_group + m.bank);
		}
		CHECK_EQ(__builtin_popcount(seen), 4);
		c.policy = MEM_ALLOC_ROW;
		CHECK(mem_alloc_place(&c, 4, big, b, NULL, msg, sizeof(msg)) == 0);
		seen = 0;
		for (unsigned i = 0; i < 4; i++) {
			struct mem_dram_addr m;
			mem_dram_decode(dram, b[i], &m);
			seen |= 1u << (m.bank_group * dc.banks_per_group + m.bank);
		}
		CHECK_EQ(__builtin_popcount(seen), 1);   /* row: all in bank 0 */
		mem_dram_destroy(dram);
	}
	/* errors: the space passing 2^64, a bad alignment, a bad row size */
	c = mem_alloc_config_default();
	const struct mem_alloc_item huge[2] = { { UINT64_MAX - 10000, 4096 }, { 9000, 4096 } };
	CHECK(mem_alloc_place(&c, 2, huge, b, NULL, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "64-bit");
	c.base = UINT64_MAX - 100;
	CHECK(mem_alloc_place(&c, 1, &it[3], b, NULL, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "texture 0");
	c = mem_alloc_config_default();
	const struct mem_alloc_item odd[1] = { { 10, 48 } };
	CHECK(mem_alloc_place(&c, 1, odd, b, NULL, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "alignment");
	c.row_bytes = 3000;
	CHECK(mem_alloc_place(&c, 1, it, b, NULL, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "row bytes");
	c = mem_alloc_config_default();
	c.policy = MEM_ALLOC_POLICY_COUNT;
	CHECK(mem_alloc_config_check(&c, msg, sizeof(msg)) < 0);
	CHECK(mem_alloc_policy_parse("nope") == -1);

	/* the driver's sequence on real layouts: build at 0, place, rebase;
	 * the first texture keeps every address, the others do not overlap */
	struct tmu_texture *tex[3] = {
		tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 64, 64, 0, msg, sizeof(msg)),
		tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_CUBE, 32, 32, 6, 0, msg, sizeof(msg)),
		tmu_texture_create_typed(TMU_FORMAT_R8_UNORM, TMU_TEX_3D, 16, 16, 16, 0, msg, sizeof(msg)),
	};
	if (!CHECK(tex[0] && tex[1] && tex[2]))
		return;
	struct mem_layout_config lc = mem_layout_config_default();
	for (int p = 0; p < MEM_ALLOC_POLICY_COUNT; p++) {
		struct mem_layout l[3], l0;
		struct mem_alloc_item items[3];
		for (unsigned i = 0; i < 3; i++) {
			CHECK(tmu_mem_layout(&l[i], &lc, tex[i], true, msg, sizeof(msg)) == 0);
			items[i] = mem_alloc_item_of(&l[i]);
		}
		l0 = l[0];
		c = mem_alloc_config_default();
		c.policy = (enum mem_alloc_policy)p;
		CHECK(mem_alloc_place(&c, 3, items, b, NULL, msg, sizeof(msg)) == 0);
		for (unsigned i = 0; i < 3; i++)
			CHECK(mem_layout_rebase(&l[i], b[i], msg, sizeof(msg)) == 0);
		CHECK(memcmp(&l0, &l[0], sizeof(l0)) == 0);
		CHECK(l[1].cfg.base >= l[0].end && l[2].cfg.base >= l[1].end);
		CHECK_EQ(mem_layout_addr3(&l[2], 0, 0, 0, 0), b[2]);
	}
	for (unsigned i = 0; i < 3; i++)
		tmu_texture_destroy(tex[i]);
	/* two views at one base: the larger of each */
	struct mem_alloc_item m = mem_alloc_item_merge((struct mem_alloc_item){ 100, 4096 },
						       (struct mem_alloc_item){ 800, 256 });
	CHECK_EQ(m.bytes, 800);
	CHECK_EQ(m.align, 4096);
}

/* Several textures in one space, as the driver will place them: each
 * texture's L1 view (and, decoded, its block view) built at 0, placed by
 * the allocator, rebased, tabulated; regions [base, base + item bytes). */
#define NTEX 4
struct scene {
	unsigned n;
	struct tmu_texture *tex[NTEX];
	bool decoded[NTEX];
	struct mem_layout l[NTEX], fl[NTEX];
	struct mem_layout_sep s[NTEX], fs[NTEX];
	uint64_t base[NTEX], end[NTEX];
};

static void scene_free(struct scene *sc)
{
	for (unsigned i = 0; i < sc->n; i++) {
		tmu_texture_destroy(sc->tex[i]);
		mem_layout_sep_free(&sc->s[i]);
		mem_layout_sep_free(&sc->fs[i]);
	}
	memset(sc, 0, sizeof(*sc));
}

static bool scene_make(struct scene *sc, bool with_decoded, enum mem_alloc_policy policy,
		       uint32_t level_align)
{
	char msg[300];
	memset(sc, 0, sizeof(*sc));
	sc->n = with_decoded ? 4 : 3;
	sc->tex[0] = tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 64, 64, 0, msg, sizeof(msg));
	sc->tex[1] = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_CUBE, 32, 32, 6, 0,
					      msg, sizeof(msg));
	sc->tex[2] = tmu_texture_create_typed(TMU_FORMAT_RGBA8_UNORM, TMU_TEX_3D, 16, 16, 16, 0,
					      msg, sizeof(msg));
	if (with_decoded) {
		sc->tex[3] = tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 64, 32, 0, msg, sizeof(msg));
		if (!sc->tex[3] || tmu_texture_compress(sc->tex[3], TMU_COMPRESSION_BC1, msg,
							 sizeof(msg)) < 0)
			return false;
		sc->decoded[3] = true;
	}
	struct mem_layout_config lc = mem_layout_config_default();
	lc.level_align = level_align;
	lc.block_d = 2;
	struct mem_alloc_item items[NTEX];
	for (unsigned i = 0; i < sc->n; i++) {
		if (!sc->tex[i] || tmu_mem_layout(&sc->l[i], &lc, sc->tex[i], !sc->decoded[i], msg,
						  sizeof(msg)) < 0)
			return false;
		items[i] = mem_alloc_item_of(&sc->l[i]);
		if (sc->decoded[i]) {
			if (tmu_mem_layout(&sc->fl[i], &lc, sc->tex[i], true, msg, sizeof(msg)) < 0)
				return false;
			items[i] = mem_alloc_item_merge(items[i], mem_alloc_item_of(&sc->fl[i]));
		}
	}
	struct mem_alloc_config ac = mem_alloc_config_default();
	ac.policy = policy;
	if (mem_alloc_place(&ac, sc->n, items, sc->base, NULL, msg, sizeof(msg)) < 0)
		return false;
	for (unsigned i = 0; i < sc->n; i++) {
		sc->end[i] = sc->base[i] + items[i].bytes;
		if (mem_layout_rebase(&sc->l[i], sc->base[i], msg, sizeof(msg)) < 0 ||
		    mem_layout_sep_init(&sc->s[i], &sc->l[i], msg, sizeof(msg)) < 0)
			return false;
		if (sc->decoded[i] &&
		    (mem_layout_rebase(&sc->fl[i], sc->base[i], msg, sizeof(msg)) < 0 ||
		     mem_layout_sep_init(&sc->fs[i], &sc->fl[i], msg, sizeof(msg)) < 0))
			return false;
	}
	return true;
}

static uint64_t rng_next(uint64_t *st)
{
	uint64_t x = *st;
	x ^= x >> 12;
	x ^= x << 25;
	x ^= x >> 27;
	*st = x;
	return x * 0x2545f4914f6cdd1dull;
}

/* Pixel i's plan: texture i % n (interleaved), a few quads and a point
 * op at pseudo-random levels, positions and slices. */
static unsigned pixel_plan(const struct scene *sc, uint32_t i, uint64_t *rng,
			   struct tmu_plan *p, struct tmu_tap *taps, struct tmu_op *ops)
{
	unsigned t = i % sc->n;
	const struct tmu_texture *tex = sc->tex[t];
	uint32_t nt = 0, no = 0;
	for (unsigned q = 0; q < 3; q++) {
		unsigned k = (unsigned)(rng_next(rng) % tex->levels);
		const struct tmu_level *lv = &tex->level[k];
		uint32_t x0 = (uint32_t)(rng_next(rng) % lv->width), y0 = (uint32_t)(rng_next(rng) % lv->height);
		uint32_t z = (uint32_t)(rng_next(rng) % lv->depth);
		uint32_t x1 = (x0 + 1) % lv->width, y1 = (y0 + 1) % lv->height;
		uint32_t xs[4] = { x0, x1, x0, x1 }, ys[4] = { y0, y0, y1, y1 };
		ops[no++] = (struct tmu_op){ nt, 4, 0 };
		for (unsigned j = 0; j < 4; j++)
			taps[nt++] = (struct tmu_tap){ xs[j], ys[j], 0.25f, (uint16_t)k, (uint16_t)z };
		if (q == 2) {
			ops[no++] = (struct tmu_op){ nt, 1, 0 };
			taps[nt++] = (struct tmu_tap){ x1, y1, 1.0f, (uint16_t)k, (uint16_t)z };
		}
	}
	memset(p, 0, sizeof(*p));
	p->taps = taps;
	p->ops = ops;
	p->n_taps = p->cap_taps = nt;
	p->n_ops = p->cap_ops = no;
	return t;
}

static bool region_stats_equal_totals(const struct mem_hier *h, const struct mem_region_stats *r)
{
	struct mem_cache_stats l1;
	mem_hier_l1_total(h, &l1);
	const struct mem_hier_stats *st = mem_hier_stats(h);
	const struct mem_dram_stats *d = mem_dram_stats(mem_hier_dram(h));
	const struct mem_cache_stats *l2 = mem_hier_l2(h) ? mem_cache_stats(mem_hier_l2(h)) : NULL;
	return r->ops == st->ops && r->texel_reads == st->texel_reads &&
	       r->texel_bytes == st->texel_bytes && r->l1_accesses == l1.accesses &&
	       r->l1_misses == l1.misses && r->l1_bytes_in == l1.bytes_in &&
	       r->l2_bytes_requested == st->l2_bytes_requested &&
	       r->l2_accesses == (l2 ? l2->accesses : 0) && r->l2_misses == (l2 ? l2->misses : 0) &&
	       r->dram_bytes_requested == st->dram_bytes_requested && r->dram_bursts == d->bursts &&
	       r->dram_bytes == d->bytes;
}

TEST(region_counters_conserve_in_functional_mode)
{
	static struct tmu_tap taps[64];
	static struct tmu_op ops[16];
	char msg[300];
	struct variant {
		const char *name;
		enum mem_alloc_policy policy;
		uint32_t level_align, sector, line;
		bool l2, decoded;
		unsigned tmus;
	} vs[] = {
		{ "row", MEM_ALLOC_ROW, 4096, 64, 64, true, true, 1 },
		{ "packed, level_align 32, sectored L1", MEM_ALLOC_PACKED, 32, 16, 128, true, true, 1 },
		{ "stagger, no L2, 2 units", MEM_ALLOC_STAGGER, 4096, 64, 64, false, true, 2 },
		{ "page, sectored", MEM_ALLOC_PAGE, 256, 32, 64, true, false, 3 },
	};
	for (size_t v = 0; v < sizeof(vs) / sizeof(vs[0]); v++) {
		struct scene sc;
		if (!CHECK(scene_make(&sc, vs[v].decoded, vs[v].policy, vs[v].level_align))) {
			scene_free(&sc);
			continue;
		}
		struct mem_hier_config hc = mem_hier_config_default();
		hc.n_tmus = vs[v].tmus;
		hc.l1.line_bytes = vs[v].line;
		hc.l1.sector_bytes = vs[v].sector;
		hc.l1.size_bytes = 2048;      /* small: misses and evictions */
		hc.l2.size_bytes = 16384;
		hc.l2_enabled = vs[v].l2;
		struct mem_hier *h = mem_hier_create(&hc, msg, sizeof(msg));
		if (!CHECK(h != NULL) ||
		    !CHECK(mem_hier_set_regions(h, sc.n, sc.base, sc.end, msg, sizeof(msg)) == 0)) {
			mem_hier_destroy(h);
			scene_free(&sc);
			continue;
		}
		CHECK_EQ(mem_hier_regions(h), sc.n);
		struct mem_region_stats want[NTEX];
		memset(want, 0, sizeof(want));
		uint64_t rng = 0x9e3779b97f4a7c15ull + v;
		struct tmu_pipe_op *buf = NULL;
		uint32_t cap = 0;
		for (uint32_t i = 0; i < 3000; i++) {
			struct tmu_plan p;
			unsigned t = pixel_plan(&sc, i, &rng, &p, taps, ops);
			const struct mem_layout_sep *fill = sc.decoded[t] ? &sc.fs[t] : NULL;
			int64_t n = tmu_mem_plan_ops(&p, &sc.s[t], fill, &buf, &cap);
			if (!CHECK(n > 0))
				break;
			for (int64_t j = 0; j < n; j++) {
				struct mem_op_result r;
				CHECK(mem_hier_op_fill(h, i % hc.n_tmus, buf[j].addr, fill ? buf[j].fill : NULL,
						       buf[j].count, sc.l[t].elem_bytes,
						       fill ? sc.fl[t].elem_bytes : 0, &r) == 0);
				want[t].ops++;
				want[t].texel_reads += buf[j].count;
				want[t].texel_bytes += buf[j].count * sc.l[t].elem_bytes;
				want[t].l1_accesses += r.l1_accesses;
				want[t].l1_misses += r.l1_misses;
				want[t].l2_misses += r.l2_misses;
			}
		}
		tmusim_free(buf);
		if (!CHECK(mem_hier_region_check(h, NULL, msg, sizeof(msg)) == 0))
			fprintf(stderr, "  %s: %s\n", vs[v].name, msg);
		bool aligned = vs[v].level_align >= 128;
		for (unsigned t = 0; t < sc.n; t++) {
			struct mem_region_stats r;
			CHECK(mem_hier_region_stats(h, t, &r) == 0);
			CHECK_EQ(r.ops, want[t].ops);
			CHECK_EQ(r.texel_reads, want[t].texel_reads);
			CHECK_EQ(r.texel_bytes, want[t].texel_bytes);
			CHECK_EQ(r.l1_accesses, want[t].l1_accesses);
			CHECK_EQ(r.l1_misses, want[t].l1_misses);
			if (aligned && vs[v].l2)
				CHECK_EQ(r.l2_misses, want[t].l2_misses);
			CHECK(r.l1_misses > 0 && r.dram_bursts > 0);
			CHECK(r.l2_bytes_requested >= (vs[v].decoded && t == 3 ? 8 : r.l1_bytes_in) ||
			      !vs[v].l2);
		}
		struct mem_region_stats out;
		CHECK(mem_hier_region_stats(h, sc.n, &out) == 0);
		CHECK_EQ(out.ops + out.l2_accesses + out.dram_bursts, 0);
		CHECK(mem_hier_region_stats(h, sc.n + 1, &out) < 0);
		/* set after traffic: refused */
		CHECK(mem_hier_set_regions(h, sc.n, sc.base, sc.end, msg, sizeof(msg)) < 0);
		CHECK_CONTAINS(msg, "after traffic");
		mem_hier_destroy(h);
		scene_free(&sc);
	}
}

TEST(region_counters_catch_an_unplaced_texture_and_bad_regions)
{
	static struct tmu_tap taps[64];
	static struct tmu_op ops[16];
	char msg[300];
	struct scene sc;
	if (!CHECK(scene_make(&sc, false, MEM_ALLOC_ROW, 4096))) {
		scene_free(&sc);
		return;
	}
	struct mem_hier_config hc = mem_hier_config_default();
	struct mem_hier *h = mem_hier_create(&hc, msg, sizeof(msg));
	/* bad region sets */
	uint64_t b[2] = { 100, 50 }, e[2] = { 200, 60 };
	CHECK(mem_hier_set_regions(h, 2, b, e, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "sorted");
	b[1] = 150;
	CHECK(mem_hier_set_regions(h, 2, b, e, msg, sizeof(msg)) < 0);
	e[0] = 100;
	CHECK(mem_hier_set_regions(h, 1, b, e, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "empty");
	/* regions of the first two textures only: the third's traffic is outside */
	CHECK(mem_hier_set_regions(h, 2, sc.base, sc.end, msg, sizeof(msg)) == 0);
	struct tmu_pipe_op *buf = NULL;
	uint32_t cap = 0;
	uint64_t rng = 7;
	for (uint32_t i = 0; i < 300; i++) {
		struct tmu_plan p;
		unsigned t = pixel_plan(&sc, i, &rng, &p, taps, ops);
		int64_t n = tmu_mem_plan_ops(&p, &sc.s[t], NULL, &buf, &cap);
		for (int64_t j = 0; j < n; j++)
			mem_hier_op(h, 0, buf[j].addr, buf[j].count, 4, NULL);
	}
	tmusim_free(buf);
	CHECK(mem_hier_region_check(h, NULL, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "outside every region");
	mem_hier_destroy(h);

	/* one region: its counters are the totals, with nothing counted apart */
	h = mem_hier_create(&hc, msg, sizeof(msg));
	CHECK(mem_hier_set_regions(h, 1, sc.base, sc.end, msg, sizeof(msg)) == 0);
	buf = NULL;
	cap = 0;
	for (uint32_t i = 0; i < 300; i++) {
		struct tmu_plan p;
		pixel_plan(&sc, 3 * i, &rng, &p, taps, ops);   /* texture 0 only */
		int64_t n = tmu_mem_plan_ops(&p, &sc.s[0], NULL, &buf, &cap);
		for (int64_t j = 0; j < n; j++)
			mem_hier_op(h, 0, buf[j].addr, buf[j].count, 4, NULL);
	}
	tmusim_free(buf);
	struct mem_region_stats r;
	CHECK(mem_hier_region_stats(h, 0, &r) == 0);
	CHECK(region_stats_equal_totals(h, &r));
	CHECK(r.ops > 0 && r.dram_bursts > 0);
	CHECK(mem_hier_region_check(h, NULL, msg, sizeof(msg)) == 0);
	mem_hier_destroy(h);
	scene_free(&sc);
}

/* The timed pipeline's source: the same interleaved pixels. */
struct tstream {
	const struct scene *sc;
	uint32_t next, pixels;
	uint64_t rng;
	struct tmu_tap taps[64];
	struct tmu_op ops[16];
	struct mem_region_stats want[NTEX];
};

static int tstream_src(void *ctx, unsigned tmu, struct tmu_pipe_pixel *px)
{
	struct tstream *s = ctx;
	(void)tmu;
	if (s->next == s->pixels)
		return 0;
	struct tmu_plan p;
	unsigned t = pixel_plan(s->sc, s->next, &s->rng, &p, s->taps, s->ops);
	int64_t n = tmu_mem_plan_ops(&p, &s->sc->s[t], NULL, &px->buf, &px->buf_cap);
	if (n < 0)
		return -1;
	px->id = s->next++;
	px->n_ops = (uint32_t)n;
	px->ops = px->buf;
	s->want[t].ops += (uint64_t)n;
	s->want[t].texel_reads += p.n_taps;
	return 1;
}

TEST(region_counters_conserve_in_timed_mode)
{
	char msg[300];
	for (int l2 = 0; l2 < 2; l2++) {
		struct scene sc;
		if (!CHECK(scene_make(&sc, false, l2 ? MEM_ALLOC_STAGGER : MEM_ALLOC_PACKED, 4096))) {
			scene_free(&sc);
			continue;
		}
		struct mem_hier_config hc = mem_hier_config_default();
		hc.l1.size_bytes = 2048;
		hc.l2.size_bytes = 16384;
		hc.l2_enabled = l2;
		struct mem_hier *h = mem_hier_create(&hc, msg, sizeof(msg));
		CHECK(mem_hier_set_regions(h, sc.n, sc.base, sc.end, msg, sizeof(msg)) == 0);
		static struct tstream s;
		memset(&s, 0, sizeof(s));
		s.sc = &sc;
		s.pixels = 2000;
		s.rng = 12345;
		struct tmu_pipe_config pc = tmu_pipe_config_default();
		struct tmu_timed_result res;
		if (!CHECK(tmu_timed_run(&pc, h, 4, tstream_src, NULL, &s, &res, msg, sizeof(msg)) == 0))
			fprintf(stderr, "  %s\n", msg);
		CHECK(res.dram.bursts > 0);
		if (!CHECK(mem_hier_region_check(h, &res.dram, msg, sizeof(msg)) == 0))
			fprintf(stderr, "  timed, l2 %d: %s\n", l2, msg);
		uint64_t bursts = 0;
		for (unsigned t = 0; t < sc.n; t++) {
			struct mem_region_stats r;
			mem_hier_region_stats(h, t, &r);
			CHECK_EQ(r.ops, s.want[t].ops);
			CHECK_EQ(r.texel_reads, s.want[t].texel_reads);
			CHECK(r.dram_bursts > 0 && r.l1_misses > 0);
			CHECK(!l2 || r.l2_accesses > 0);
			bursts += r.dram_bursts;
		}
		CHECK_EQ(bursts, res.dram.bursts);
		/* the controller's count must match: a wrong one is caught */
		struct mem_dsched_stats wrong = res.dram;
		wrong.bursts++;
		CHECK(mem_hier_region_check(h, &wrong, msg, sizeof(msg)) < 0);
		CHECK_CONTAINS(msg, "completed");
		mem_hier_destroy(h);
		scene_free(&sc);
	}
}
