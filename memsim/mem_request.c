/* mem_request.c — names for the memory request kinds (reports, traces). */
#include "mem_request.h"

const char *mem_request_kind_name(enum mem_request_kind kind)
{
	static const char *const names[MEM_REQUEST_KIND_COUNT] = {
		"texel", "line_fill",
	};
	if ((unsigned)kind >= MEM_REQUEST_KIND_COUNT)
		return "?";
	return names[kind];
}
