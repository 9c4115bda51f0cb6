/* mem_dram.c — DRAM presets, address mapping, functional row accounting. */
#include "mem_dram.h"
#include "mem_bits.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "tmusim_alloc.h"

struct mem_dram {
	struct mem_dram_config cfg;
	uint32_t banks_per_channel;
	int64_t *open_row;        /* per flat bank: open row or -1 */
	mem_dram_burst_fn hook;
	void *hook_ctx;
	struct mem_dram_stats st;
};

const char *const mem_dram_preset_names[MEM_DRAM_PRESET_COUNT] = {
	"gddr6", "gddr5", "lpddr4", "hbm2", "fixed", "perfect",
};
const char *const mem_page_policy_names[MEM_PAGE_POLICY_COUNT] = { "open", "close" };
const char *const mem_dram_sched_names[MEM_SCHED_COUNT] = { "frfcfs", "fifo" };

static int parse_name(const char *s, const char *const *names, int n)
{
	for (int i = 0; i < n; i++)
		if (strcmp(s, names[i]) == 0)
			return i;
	return -1;
}

const char *mem_dram_preset_name(enum mem_dram_preset p)
{
	return (unsigned)p < MEM_DRAM_PRESET_COUNT ? mem_dram_preset_names[p] : "?";
}

int mem_dram_preset_parse(const char *s)
{
	return parse_name(s, mem_dram_preset_names, MEM_DRAM_PRESET_COUNT);
}

const char *mem_page_policy_name(enum mem_page_policy p)
{
	return (unsigned)p < MEM_PAGE_POLICY_COUNT ? mem_page_policy_names[p] : "?";
}

int mem_page_policy_parse(const char *s)
{
	return parse_name(s, mem_page_policy_names, MEM_PAGE_POLICY_COUNT);
}

const char *mem_dram_sched_name(enum mem_dram_sched s)
{
	return (unsigned)s < MEM_SCHED_COUNT ? mem_dram_sched_names[s] : "?";
}

int mem_dram_sched_parse(const char *s)
{
	return parse_name(s, mem_dram_sched_names, MEM_SCHED_COUNT);
}

/*
 * Device table, one row per preset. tCK, BL, banks, CL, tRCD, tRP, tRAS and
 * bytes per burst are docs/memory.md's. tCCD, tRRD and tFAW: hbm2 from
 * DRAMsim3's HBM2_8Gb_x128, gddr5 from its GDDR5_8Gb_x32; gddr6 reuses the
 * gddr5 values and lpddr4 uses tCCD = BL/2, tRRD = 10 ns, tFAW = 40 ns
 * (choices, docs/decisions.md). Row bytes: 2 KB pages, 1 KB for an HBM2
 * pseudo channel. memsim/devices/ holds the banked rows as device files.
 */
#define DEV(tck, bl_, groups, banks, cl_, trcd_, trp_, tras_, burst, tccds, tccdl, trrds,  \
	    trrdl, tfaw_, rowb, rows_)                                                     \
	{ .tck_ns = tck, .bl = bl_, .bank_groups = groups, .banks_per_group = banks,      \
	  .rows = rows_, .row_bytes = rowb, .burst_bytes = burst, .cl = cl_, .trcd = trcd_, \
	  .trp = trp_, .tras = tras_, .tccd_s = tccds, .tccd_l = tccdl, .trrd_s = trrds,   \
	  .trrd_l = trrdl, .tfaw = tfaw_ }

static const struct mem_dram_device presets[MEM_DRAM_PRESET_COUNT] = {
	/*                   tCK    BL  BG  B  CL tRCD tRP tRAS burst CCD_S/L RRD_S/L FAW row B  rows */
	[MEM_DRAM_GDDR6]  = DEV(0.66, 16, 4, 4, 24, 24, 24, 54, 32, 2, 3, 10, 10, 40, 2048, 16384),
	[MEM_DRAM_GDDR5]  = DEV(0.667, 8, 4, 4, 24, 24, 24, 56, 32, 2, 3, 10, 10, 40, 2048, 16384),
	[MEM_DRAM_LPDDR4] = DEV(0.83, 16, 2, 4, 17, 15, 15, 32, 32, 8, 8, 12, 12, 48, 2048, 16384),
	[MEM_DRAM_HBM2]   = DEV(1.0, 4, 4, 4, 14, 14, 14, 34, 32, 1, 2, 4, 6, 30, 1024, 32768),
	/* fixed and perfect: no banks are modelled; the geometry only maps
	 * addresses for the export. */
	[MEM_DRAM_FIXED]  = DEV(1.0, 2, 1, 1, 0, 0, 0, 0, 32, 0, 0, 0, 0, 0, 2048, 16384),
	[MEM_DRAM_PERFECT] = DEV(1.0, 2, 1, 1, 0, 0, 0, 0, 32, 0, 0, 0, 0, 0, 2048, 16384),
};
#undef DEV

const struct mem_dram_device *mem_dram_preset_device(enum mem_dram_preset p)
{
	return (unsigned)p < MEM_DRAM_PRESET_COUNT ? &presets[p] : NULL;
}

void mem_dram_apply_device(struct mem_dram_config *c, const struct mem_dram_device *r)
{
	c->bank_groups = r->bank_groups;
	c->banks_per_group = r->banks_per_group;
	c->rows = r->rows;
	c->row_bytes = r->row_bytes;
	c->burst_bytes = r->burst_bytes;
	c->timing = (struct mem_dram_timing){
		.tck_ns = r->tck_ns, .bl = r->bl, .cl = r->cl, .trcd = r->trcd,
		.trp = r->trp, .tras = r->tras, .tccd_s = r->tccd_s, .tccd_l = r->tccd_l,
		.trrd_s = r->trrd_s, .trrd_l = r->trrd_l, .tfaw = r->tfaw,
		.burst_cycles = r->bl / 2,
	};
}

void mem_dram_apply_preset(struct mem_dram_config *c, enum mem_dram_preset p)
{
	c->preset = p;
	mem_dram_apply_device(c, &presets[p]);
	if (p == MEM_DRAM_PERFECT)
		c->fixed_latency_ns = 0.0;
}

struct mem_dram_config mem_dram_config_default(void)
{
	struct mem_dram_config c = {
		.channels = 4,
		.interleave_bytes = 256,
		.page_policy = MEM_PAGE_OPEN,
		.bank_xor = false,
		.sched = MEM_SCHED_FRFCFS,
		.queue_depth = 64,
		.fixed_latency_ns = 100.0,
	};
	mem_dram_apply_preset(&c, MEM_DRAM_GDDR6);
	return c;
}

int mem_dram_config_check(const struct mem_dram_config *c, char *err, size_t errlen)
{
	if ((unsigned)c->preset >= MEM_DRAM_PRESET_COUNT) {
		snprintf(err, errlen, "dram.preset: unknown preset");
		return -1;
	}
	struct { const char *name; uint64_t v, lo, hi; } p2[] = {
		{ "dram.channels", c->channels, 1, 64 },
		{ "dram.bank_groups", c->bank_groups, 1, 16 },
		{ "dram.banks_per_group", c->banks_per_group, 1, 16 },
		{ "dram.rows", c->rows, 1, 1u << 20 },
		{ "dram.row_bytes", c->row_bytes, 32, 65536 },
		{ "dram.burst_bytes", c->burst_bytes, 4, 1024 },
		{ "dram.interleave_bytes", c->interleave_bytes, 4, 1u << 20 },
	};
	for (size_t i = 0; i < sizeof(p2) / sizeof(p2[0]); i++) {
		if (!mem_is_pow2(p2[i].v) || p2[i].v < p2[i].lo || p2[i].v > p2[i].hi) {
			snprintf(err, errlen, "%s: not a power of two in %llu..%llu (got %llu)",
				 p2[i].name, (unsigned long long)p2[i].lo,
				 (unsigned long long)p2[i].hi, (unsigned long long)p2[i].v);
			return -1;
		}
	}
	if (c->interleave_bytes < c->burst_bytes) {
		snprintf(err, errlen, "dram.interleave_bytes: smaller than a burst (got %u, expected >= %u)",
			 c->interleave_bytes, c->burst_bytes);
		return -1;
	}
	if (c->row_bytes < c->interleave_bytes && c->row_bytes < c->burst_bytes) {
		snprintf(err, errlen, "dram.row_bytes: smaller than a burst (got %u)", c->row_bytes);
		return -1;
	}
	if ((unsigned)c->page_policy >= MEM_PAGE_POLICY_COUNT) {
		snprintf(err, errlen, "dram.page_policy: unknown policy");
		return -1;
	}
	if ((unsigned)c->sched >= MEM_SCHED_COUNT) {
		snprintf(err, errlen, "dram.sched: unknown scheduler");
		return -1;
	}
	if (c->queue_depth < 1 || c->queue_depth > 4096) {
		snprintf(err, errlen, "dram.queue_depth: out of range (got %u, expected 1..4096)",
			 c->queue_depth);
		return -1;
	}
	if (!isfinite(c->fixed_latency_ns) || c->fixed_latency_ns < 0 ||
	    c->fixed_latency_ns > 1e6) {
		snprintf(err, errlen, "dram.fixed_latency_ns: out of range (got %g, expected 0..1e6)",
			 c->fixed_latency_ns);
		return -1;
	}
	return 0;
}

void mem_dram_destroy(struct mem_dram *d)
{
	if (!d)
		return;
	tmusim_free(d->open_row);
	tmusim_free(d);
}

void mem_dram_reset(struct mem_dram *d)
{
	for (uint32_t i = 0; i < d->cfg.channels * d->banks_per_channel; i++)
		d->open_row[i] = -1;
	memset(&d->st, 0, sizeof(d->st));
}

struct mem_dram *mem_dram_create(const struct mem_dram_config *cfg, char *err, size_t errlen)
{
	if (mem_dram_config_check(cfg, err, errlen) < 0)
		return NULL;
	struct mem_dram *d = tmusim_calloc(1, sizeof(*d));
	if (!d) {
		snprintf(err, errlen, "dram: out of memory");
		return NULL;
	}
	d->cfg = *cfg;
	d->banks_per_channel = cfg->bank_groups * cfg->banks_per_group;
	d->open_row = tmusim_malloc((size_t)cfg->channels * d->banks_per_channel * sizeof(*d->open_row));
	if (!d->open_row) {
		tmusim_free(d);
		snprintf(err, errlen, "dram: out of memory");
		return NULL;
	}
	mem_dram_reset(d);
	return d;
}

void mem_dram_decode(const struct mem_dram *d, uint64_t addr, struct mem_dram_addr *o)
{
	const struct mem_dram_config *c = &d->cfg;
	uint64_t ilv = c->interleave_bytes;
	uint64_t chunk = addr / ilv;
	uint64_t local = (chunk / c->channels) * ilv + addr % ilv;
	uint64_t r = local / c->row_bytes;
	uint32_t nb = d->banks_per_channel;
	uint32_t fb = (uint32_t)(r % nb);
	uint32_t row = (uint32_t)((r / nb) % c->rows);
	if (c->bank_xor)
		fb ^= row % nb;
	o->channel = (uint32_t)(chunk % c->channels);
	/* Bank-group bits lowest, so consecutive rows alternate groups. */
	o->bank_group = fb % c->bank_groups;
	o->bank = fb / c->bank_groups;
	o->row = row;
	o->column = (uint32_t)(local % c->row_bytes);
	o->flat_bank = o->channel * nb + fb;
}

void mem_dram_set_burst_hook(struct mem_dram *d, mem_dram_burst_fn fn, void *ctx)
{
	d->hook = fn;
	d->hook_ctx = ctx;
}

bool mem_dram_is_banked(const struct mem_dram *d)
{
	return d->cfg.preset != MEM_DRAM_FIXED && d->cfg.preset != MEM_DRAM_PERFECT;
}

void mem_dram_read(struct mem_dram *d, uint64_t addr, uint32_t size)
{
	uint64_t bb = d->cfg.burst_bytes;
	uint64_t first = addr / bb, last = (addr + size - 1) / bb;
	bool banked = mem_dram_is_banked(d);
	d->st.requests++;
	for (uint64_t b = first; b <= last; b++) {
		uint64_t a = b * bb;
		d->st.bursts++;
		d->st.bytes += bb;
		if (d->hook)
			d->hook(d->hook_ctx, a, (uint32_t)bb);
		if (!banked)
			continue;
		struct mem_dram_addr m;
		mem_dram_decode(d, a, &m);
		int64_t *open = &d->open_row[m.flat_bank];
		if (*open == (int64_t)m.row) {
			d->st.row_hits++;
		} else if (*open < 0) {
			d->st.row_misses++;
			d->st.activates++;
		} else {
			d->st.row_conflicts++;
			d->st.precharges++;
			d->st.activates++;
		}
		if (d->cfg.page_policy == MEM_PAGE_CLOSE) {
			d->st.precharges++;
			*open = -1;
		} else {
			*open = m.row;
		}
	}
}

void mem_dram_count_request(struct mem_dram *d)
{
	d->st.requests++;
}

const struct mem_dram_config *mem_dram_cfg(const struct mem_dram *d)
{
	return &d->cfg;
}

const struct mem_dram_stats *mem_dram_stats(const struct mem_dram *d)
{
	return &d->st;
}
