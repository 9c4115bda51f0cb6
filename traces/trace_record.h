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
	uint32_t texture;               /* texture binding, 0-based */
	/* trace format v2 (docs/trace-format.md); zero in a v1 record */
	uint32_t sampler;               /* sampler binding, 0-based */
	uint32_t kind;                  /* request kind: 0 implicit, 1 grad, 2 lod, 3 fetch, 4 gather */
	float r, drdx, drdy;            /* 3D: r; cube: the direction's third component */
	float lod;                      /* LOD kind: the explicit level of detail */
	int32_t layer;                  /* array: layer; fetch of a 3D texture: slice */
	int32_t ix, iy, level;          /* fetch: texel and level; gather: level */
	uint32_t comp;                  /* gather: component 0..3 */
	float rgba[4];                  /* a capture's trace (header "colours"): the colour the
					 * capturing renderer's sampler returned; else 0 */
};

#endif
