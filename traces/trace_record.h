/*
 * trace_record.h — one texture request as it travels in a trace or comes out
 * of a built-in scene: the pixel, the normalised texture coordinate and the
 * screen-space derivatives (normalised units per pixel). fp32, as a GPU's
 * interpolators hand them to the texture unit.
 */
#ifndef TRACE_RECORD_H
#define TRACE_RECORD_H

#include <stdint.h>

/* Frames of a run or a trace, the one limit of every trace reader, writer
 * and importer and of scene.frames: frame indexes 0..TRACE_MAX_FRAMES - 1. */
#define TRACE_MAX_FRAMES 100000u

struct trace_record {
	uint32_t x, y;                  /* pixel, y down, 0-based */
	float s, t;                     /* normalised texture coordinate */
	float dsdx, dtdx, dsdy, dtdy;   /* derivatives per screen pixel */
	uint32_t frame;                 /* 0-based frame index */
	uint32_t texture;               /* texture id, 0-based */
};

#endif
