/* sim_cachesim.c — din records through one L1 and the L2 (see sim_cachesim.h). */
#include "sim_cachesim.h"

#include <stdlib.h>
#include <string.h>

struct sim_cachesim {
	struct mem_cache *l1, *l2;
	uint32_t l1_line, l1_sector, l2_line, l2_sector;
	bool pending;                 /* an access waiting for a continuing misc record */
	uint64_t p_line, p_want;
	enum trace_din_label p_label;
	struct sim_cachesim_stats st;
};

struct sim_cachesim *sim_cachesim_create(const struct mem_hier_config *cfg, char *err, size_t errlen)
{
	struct sim_cachesim *cs = calloc(1, sizeof(*cs));
	if (!cs) {
		snprintf(err, errlen, "cachesim: out of memory");
		return NULL;
	}
	cs->l1 = mem_cache_create(&cfg->l1, "l1", err, errlen);
	if (!cs->l1)
		goto out_free;
	if (cfg->l2_enabled && !(cs->l2 = mem_cache_create(&cfg->l2, "l2", err, errlen)))
		goto out_free;
	cs->l1_line = cfg->l1.line_bytes;
	cs->l1_sector = cfg->l1.sector_bytes ? cfg->l1.sector_bytes : cfg->l1.line_bytes;
	if (cs->l2) {
		cs->l2_line = cfg->l2.line_bytes;
		cs->l2_sector = cfg->l2.sector_bytes ? cfg->l2.sector_bytes : cfg->l2.line_bytes;
	}
	return cs;
out_free:
	sim_cachesim_destroy(cs);
	return NULL;
}

void sim_cachesim_destroy(struct sim_cachesim *cs)
{
	if (!cs)
		return;
	mem_cache_destroy(cs->l1);
	mem_cache_destroy(cs->l2);
	free(cs);
}

/* The sectors of a line that bytes [off, off + size) of it cover. */
static uint64_t span(uint64_t off, uint64_t size, uint32_t sector)
{
	uint64_t s0 = off / sector, n = (off + size - 1) / sector - s0 + 1;
	return (n >= 64 ? UINT64_MAX : (1ull << n) - 1) << s0;
}

/* [addr, addr + size) for an L1 fill: from the L2 line by line, as
 * mem_hier's functional fill serves it, or from memory. */
static void fill(struct sim_cachesim *cs, uint64_t addr, uint64_t size)
{
	cs->st.l2_bytes_requested += size;
	if (!cs->l2) {
		cs->st.mem_bytes_requested += size;
		return;
	}
	uint64_t end = addr + size;
	for (uint64_t line = addr & ~(uint64_t)(cs->l2_line - 1); line < end; line += cs->l2_line) {
		uint64_t lo = addr > line ? addr : line;
		uint64_t hi = end < line + cs->l2_line ? end : line + cs->l2_line;
		uint64_t fetch;
		if (!mem_cache_access(cs->l2, line, span(lo - line, hi - lo, cs->l2_sector), &fetch))
			cs->st.mem_bytes_requested += (uint64_t)__builtin_popcountll(fetch) * cs->l2_sector;
	}
}

static void flush(struct sim_cachesim *cs)
{
	if (!cs->pending)
		return;
	cs->pending = false;
	uint64_t fetch;
	cs->st.l1_accesses[cs->p_label]++;
	if (mem_cache_access(cs->l1, cs->p_line, cs->p_want, &fetch))
		return;
	cs->st.l1_misses[cs->p_label]++;
	/* the missing sectors, run by run */
	while (fetch) {
		unsigned s = (unsigned)__builtin_ctzll(fetch);
		uint64_t rest = ~(fetch >> s);
		unsigned n = rest ? (unsigned)__builtin_ctzll(rest) : 64 - s;
		fill(cs, cs->p_line + (uint64_t)s * cs->l1_sector, (uint64_t)n * cs->l1_sector);
		fetch &= n >= 64 ? 0 : ~(((1ull << n) - 1) << s);
	}
}

int sim_cachesim_record(struct sim_cachesim *cs, const struct trace_din_rec *rec, char *err,
			size_t errlen)
{
	switch (rec->label) {
	case TRACE_DIN_WRITE:
		snprintf(err, errlen, "a write record (w, 1): tmusim's caches are read-only texture caches (expected r, i, m or c; 0, 2, 3 or 4)");
		return -1;
	case TRACE_DIN_INVALIDATE:
		snprintf(err, errlen, "an invalidate record (v, 5): not modelled (expected r, i, m or c; 0, 2, 3 or 4)");
		return -1;
	case TRACE_DIN_COPYBACK:
		cs->st.records[rec->label]++;   /* nothing is dirty */
		return 0;
	default:
		break;
	}
	cs->st.records[rec->label]++;
	cs->st.record_bytes += rec->size;
	uint64_t lmask = ~(uint64_t)(cs->l1_line - 1);
	uint64_t first = rec->addr & lmask, last = (rec->addr + rec->size - 1) & lmask;
	uint64_t end_in_last = rec->addr + rec->size - 1 - last;   /* last byte's offset */
	cs->st.multi_line += first != last;
	for (uint64_t line = first;; line += cs->l1_line) {
		uint64_t lo = line == first ? rec->addr - first : 0;
		uint64_t hi = line == last ? end_in_last : cs->l1_line - 1;
		uint64_t want = span(lo, hi - lo + 1, cs->l1_sector);
		if (line == first && rec->label == TRACE_DIN_MISC && cs->pending && cs->p_line == line) {
			cs->p_want |= want;
			cs->st.merged++;
		} else {
			flush(cs);
			cs->pending = true;
			cs->p_line = line;
			cs->p_want = want;
			cs->p_label = rec->label;
		}
		if (line == last)
			break;
	}
	return 0;
}

void sim_cachesim_finish(struct sim_cachesim *cs)
{
	flush(cs);
}

const struct sim_cachesim_stats *sim_cachesim_stats(const struct sim_cachesim *cs)
{
	return &cs->st;
}

const struct mem_cache *sim_cachesim_l1(const struct sim_cachesim *cs)
{
	return cs->l1;
}

const struct mem_cache *sim_cachesim_l2(const struct sim_cachesim *cs)
{
	return cs->l2;
}

bool sim_cachesim_lost_keys(const struct sim_cachesim *cs)
{
	return mem_cache_lost_keys(cs->l1) || (cs->l2 && mem_cache_lost_keys(cs->l2));
}
