/* trace_export.c — request streams for Dinero IV, DRAMsim3 and Ramulator. */
#include "trace_export.h"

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
