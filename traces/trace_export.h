/*
 * trace_export.h — memory request streams written for other simulators, so
 * the cache and DRAM models can be cross-checked.
 *
 * Formats (one request per line):
 *   din       Dinero IV extended din (-informat D): "r ADDR SIZE", address
 *             and size in hexadecimal without 0x; every request is a read.
 *             A sectored L1 access (trace_export_din_access) is one record
 *             per run of touched sectors: the first "r" (a run with a
 *             sector to fetch first, if any), the others "m" (Dinero's misc
 *             reads), so Dinero's read column counts tmusim's accesses and
 *             misses and its bytes from memory tmusim's bytes in.
 *   dramsim3  DRAMsim3 trace: "0xADDR READ CYCLE"; tmusim's functional mode
 *             has no time, so CYCLE is the request's index (one per cycle);
 *             timed mode gives the cycle (trace_export_write_at).
 *   ramulator Ramulator DRAM trace: "0xADDR R".
 * Leaves out: writes (textures are read-only).
 */
#ifndef TRACE_EXPORT_H
#define TRACE_EXPORT_H

#include <stdint.h>
#include <stdio.h>

enum trace_export_format {
	TRACE_EXPORT_DIN,
	TRACE_EXPORT_DRAMSIM3,
	TRACE_EXPORT_RAMULATOR,
	TRACE_EXPORT_FORMAT_COUNT
};

struct trace_export {
	FILE *f;
	enum trace_export_format format;
	uint64_t count;           /* requests written */
};

const char *trace_export_format_name(enum trace_export_format f);
int trace_export_format_parse(const char *s);

/* Writes one read request of `size` bytes at `addr`. */
void trace_export_write(struct trace_export *e, uint64_t addr, uint32_t size);
/* The same at a known cycle (DRAMsim3's CYCLE field; the other formats have
 * none and keep the order). */
void trace_export_write_at(struct trace_export *e, uint64_t addr, uint32_t size, uint64_t cycle);

/*
 * Writes one L1 line access for Dinero: an unsectored line (sector_bytes ==
 * line_bytes) as "r LINE SIZE"; a sectored one as its runs of touched
 * sectors (`want`, bit i = sector i), the run holding the lowest sector to
 * fetch (`fetch`) first as "r", the rest in address order as "m".
 */
void trace_export_din_access(struct trace_export *e, uint64_t line, uint32_t line_bytes,
			     uint32_t sector_bytes, uint64_t want, uint64_t fetch);

#endif
