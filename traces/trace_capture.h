/*
 * trace_capture.h — the capture format that capture/'s instrumented Mesa
 * softpipe writes (docs/capture.md, "The capture format"): a folder with
 * capture.tmc, a stream of chunks (frame ends, draws, texture versions,
 * sampler states, quads of four lanes with the colours softpipe returned),
 * and one DDS file per texture version. The reader streams one chunk at a
 * time in bounded memory and refuses anything malformed with the file and
 * byte offset: bad magic or version, unknown tags, wrong sizes, truncated
 * chunks, ids out of order, quads before any draw or naming what was not
 * declared, pixels outside the draw's framebuffer, non-finite values,
 * unsafe file names.
 */
#ifndef TRACE_CAPTURE_H
#define TRACE_CAPTURE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TRACE_CAPTURE_MAGIC "TMUSIMC"    /* 8 bytes with the NUL */
#define TRACE_CAPTURE_VERSION 1
#define TRACE_CAPTURE_MAX_IDS 65536      /* texture versions or sampler states */

enum trace_capture_tag {
	TRACE_CAPTURE_FRAME = 1,
	TRACE_CAPTURE_DRAW = 2,
	TRACE_CAPTURE_TEXTURE = 3,
	TRACE_CAPTURE_SAMPLER = 4,
	TRACE_CAPTURE_QUAD = 5,
};

/* wrap modes of a SAMPLER chunk */
enum { TRACE_CAPTURE_WRAP_REPEAT, TRACE_CAPTURE_WRAP_EDGE, TRACE_CAPTURE_WRAP_BORDER,
       TRACE_CAPTURE_WRAP_MIRROR, TRACE_CAPTURE_WRAP_OTHER };

/* the words of a lane, in file order */
enum { TCL_S, TCL_T, TCL_R, TCL_LAYER, TCL_LOD, TCL_DSDX, TCL_DTDX, TCL_DRDX, TCL_DSDY,
       TCL_DTDY, TCL_DRDY, TCL_RED, TCL_GREEN, TCL_BLUE, TCL_ALPHA, TCL_OFFSETS, TCL_WORDS };

/* A fetch has no sampler state: its QUAD names this sampler. */
#define TRACE_CAPTURE_NO_SAMPLER 0xffffffffu

struct trace_capture_draw {
	uint32_t frame, draw, fb_width, fb_height, target;   /* target 0 window, 1 other */
};

struct trace_capture_texture {
	uint32_t id, type;               /* type: enum trace_tex_type */
	uint32_t width, height, depth, levels;
	bool srgb;
	char file[65];                   /* DDS file in the capture's folder */
	char format[33];                 /* Mesa's format name (informative) */
};

struct trace_capture_sampler {
	uint32_t id;
	uint32_t wrap[3];                /* s, t, r: TRACE_CAPTURE_WRAP_* */
	uint32_t min_img, min_mip, mag_img;   /* 0 nearest 1 linear; mip 0 none 1 nearest 2 linear */
	uint32_t max_aniso;              /* 0 or 1: off */
	float lod_bias, min_lod, max_lod, border[4];
	bool seamless, compare, normalized;
};

struct trace_capture_quad {
	uint32_t x0, y0, texture, sampler;   /* sampler: TRACE_CAPTURE_NO_SAMPLER for a fetch */
	uint32_t kind;                   /* 0 implicit, 1 grad, 2 lod, 3 fetch, 4 gather */
	uint32_t mask;                   /* bit i: lane i recorded */
	uint32_t comp;                   /* gather's component */
	uint32_t word[4][TCL_WORDS];     /* the lanes' words, raw (floats or, fetch, ints) */
};

struct trace_capture_chunk {
	uint32_t tag;
	uint64_t offset;                 /* of the chunk in capture.tmc */
	union {
		uint32_t frame;              /* FRAME */
		struct trace_capture_draw draw;
		struct trace_capture_texture texture;
		struct trace_capture_sampler sampler;
		struct trace_capture_quad quad;
	} u;
};

struct trace_capture;

/* Opens DIR/capture.tmc (or a capture.tmc given itself) and checks its
 * header. NULL with the reason naming the file. */
struct trace_capture *trace_capture_open(const char *path, char *err, size_t errlen);
/* The same on bytes in memory; `name` is used in messages. */
struct trace_capture *trace_capture_open_mem(const void *data, size_t len, const char *name,
					     char *err, size_t errlen);
/* The next chunk: 1, 0 at the end, -1 with the reason (file and byte). */
int trace_capture_next(struct trace_capture *c, struct trace_capture_chunk *ch, char *err,
		       size_t errlen);
/* The capture's folder ("." for a file given without one), and its stream's name. */
const char *trace_capture_dir(const struct trace_capture *c);
const char *trace_capture_name(const struct trace_capture *c);
/* A texture or sampler declared so far (NULL if id is not). */
const struct trace_capture_texture *trace_capture_texture(const struct trace_capture *c, uint32_t id);
const struct trace_capture_sampler *trace_capture_sampler(const struct trace_capture *c, uint32_t id);
void trace_capture_close(struct trace_capture *c);

/* A lane's word as a float / an integer. */
float trace_capture_f(uint32_t word);

#endif
