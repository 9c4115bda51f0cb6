/*
 * tmu_mem.h — where a texture unit meets memsim: a texture's memory layout,
 * and a tap plan turned into the element addresses of each op.
 *
 * Models: the address stage of a texture unit. Every op of the plan (a
 * bilinear quad or a point read) becomes one memsim op with the addresses
 * of its texels' elements, in plan order, so the traffic is exactly the
 * image's. A tap's slice (z: array layer, cube face, 3D slice) is part of
 * its address; a 2D texture's layout has no slices and keeps the two-term
 * (column + row) address loop, chosen once per plan.
 * Leaves out: time (the timed pipeline issues the same ops).
 */
#ifndef TMU_MEM_H
#define TMU_MEM_H

#include <stdbool.h>
#include <stddef.h>

#include "mem_hier.h"
#include "mem_layout.h"
#include "tmu_op.h"
#include "tmu_plan.h"
#include "tmu_texture.h"

/* Places every level of tex: its 4x4 blocks when it is block-compressed
 * and `blocks`, else its RGBA8/R8 texels; with its slices (tex->type and
 * level[k].depth: layers of an array, 6 faces of a cube map, a 3D level's
 * depth; mem_layout_init_typed), at cfg->base. Returns 0, or -1 with a
 * reason. */
int tmu_mem_layout(struct mem_layout *l, const struct mem_layout_config *cfg,
		   const struct tmu_texture *tex, bool blocks, char *err, size_t errlen);

/*
 * Presents every op of plan p to the hierarchy as texture unit `tmu`, with
 * the element addresses from the layout's tables (elements of elem_bytes);
 * adds the per-op results into *acc (accesses, misses, array cycles).
 * Returns 0, or -1 if an op was refused (tmu out of range).
 */
int tmu_mem_issue(const struct tmu_plan *p, const struct mem_layout_sep *l, uint32_t elem_bytes,
		  struct mem_hier *h, unsigned tmu, struct mem_op_result *acc);
/* The same when the L1 holds decoded texels (layout l) of a texture whose
 * blocks (layout fill, fill_bytes each) are what the levels below hold. */
int tmu_mem_issue_fill(const struct tmu_plan *p, const struct mem_layout_sep *l,
		       uint32_t elem_bytes, const struct mem_layout_sep *fill, uint32_t fill_bytes,
		       struct mem_hier *h, unsigned tmu, struct mem_op_result *acc);

/*
 * The ops of plan p as the pipeline takes them: element addresses per op from
 * the layout's tables, and with fill non-NULL each texel's block address too,
 * into *buf (grown as needed with tmusim_realloc, so the caller frees it with
 * tmusim_free; *cap is its capacity in ops). A 4-tap op is a
 * bilinear quad in tmu_plan.h's order. Returns the number of ops, or -1 when
 * the buffer cannot grow.
 */
int64_t tmu_mem_plan_ops(const struct tmu_plan *p, const struct mem_layout_sep *l,
			 const struct mem_layout_sep *fill, struct tmu_pipe_op **buf, uint32_t *cap);

#endif
