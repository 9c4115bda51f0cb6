/*
 * mem_request.h — the request type that crosses from a texture unit into the
 * memory model.
 *
 * Models: one read of a span of bytes in texture memory, issued on behalf of
 * one bilinear (or point) operation of one pixel. Textures are read-only, so
 * there are no writes. Leaves out: everything about where the address came
 * from (layouts live in memsim/ but know nothing of filtering) and when the
 * request issues (the timed pipeline decides that).
 */
#ifndef MEM_REQUEST_H
#define MEM_REQUEST_H

#include <stdint.h>

enum mem_request_kind {
	MEM_REQUEST_TEXEL,      /* demand read of texels for a filter op */
	MEM_REQUEST_LINE_FILL,  /* fill of a whole line from the next level */
	MEM_REQUEST_KIND_COUNT
};

struct mem_request {
	uint64_t addr;          /* byte address in texture memory */
	uint32_t size;          /* bytes, > 0 */
	uint32_t pixel;         /* index of the pixel (request) that caused it */
	uint16_t tmu;           /* texture unit that issued it, 0-based */
	uint8_t  kind;          /* enum mem_request_kind */
	uint8_t  level;         /* mip level of the texels, for statistics */
};

const char *mem_request_kind_name(enum mem_request_kind kind);

#endif
