/* trace_export.c — request streams for Dinero IV, DRAMsim3 and Ramulator. */
#include "trace_export.h"

#include <stdbool.h>
#include <string.h>

static const char *const names[TRACE_EXPORT_FORMAT_COUNT] = { "din", "dramsim3", "ramulator" };

const char *trace_export_format_name(enum trace_export_format f)
{
	return (unsigned)f < TRACE_EXPORT_FORMAT_COUNT ? names[f] : "?";
}

int trace_export_format_parse(const char *s)
{
	for (int i = 0; i < TRACE_EXPORT_FORMAT_COUNT; i++)
		if (strcmp(s, names[i]) == 0)
			return i;
	return -1;
}

void trace_export_write(struct trace_export *e, uint64_t addr, uint32_t size)
{
	trace_export_write_at(e, addr, size, e->count);
}

void trace_export_din_access(struct trace_export *e, uint64_t line, uint32_t line_bytes,
			     uint32_t sector_bytes, uint64_t want, uint64_t fetch)
{
	if (sector_bytes >= line_bytes || !sector_bytes) {
		fprintf(e->f, "r %llx %x\n", (unsigned long long)line, line_bytes);
		e->count++;
		return;
	}
	/* Runs of consecutive touched sectors that are all to fetch or all
	 * present: Dinero fetches every sub-block of a record that misses, so
	 * a record must not mix the two. The first record is the lowest run to
	 * fetch (if any), so Dinero's read column misses where tmusim does. */
	uint32_t lo[64], n[64];
	bool miss[64];
	unsigned runs = 0, first = 0;
	bool have_miss = false;
	uint32_t ns = line_bytes / sector_bytes;
	for (uint32_t s = 0; s < ns && s < 64; s++) {
		if (!(want >> s & 1))
			continue;
		bool m = fetch >> s & 1;
		if (runs && lo[runs - 1] + n[runs - 1] == s && miss[runs - 1] == m) {
			n[runs - 1]++;
			continue;
		}
		if (m && !have_miss) {
			have_miss = true;
			first = runs;
		}
		lo[runs] = s;
		n[runs] = 1;
		miss[runs++] = m;
	}
	for (unsigned i = 0; i < runs; i++) {
		unsigned r = i == 0 ? first : (i <= first ? i - 1 : i);
		fprintf(e->f, "%c %llx %llx\n", i == 0 ? 'r' : 'm',
			(unsigned long long)(line + (uint64_t)lo[r] * sector_bytes),
			(unsigned long long)((uint64_t)n[r] * sector_bytes));
	}
	e->count++;
}

void trace_export_write_at(struct trace_export *e, uint64_t addr, uint32_t size, uint64_t cycle)
{
	unsigned long long a = (unsigned long long)addr;
	switch (e->format) {
	case TRACE_EXPORT_DIN:
		fprintf(e->f, "r %llx %x\n", a, size);
		break;
	case TRACE_EXPORT_DRAMSIM3:
		fprintf(e->f, "0x%llx READ %llu\n", a, (unsigned long long)cycle);
		break;
	default:
		fprintf(e->f, "0x%llx R\n", a);
		break;
	}
	e->count++;
}
