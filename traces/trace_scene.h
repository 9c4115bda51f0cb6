/*
 * trace_scene.h — the built-in scenes: one texture request per covered pixel
 * with the exact analytic texture coordinate and derivatives (the Jacobian of
 * (s, t) with respect to screen (x, y) at the pixel centre, not quad
 * differences). Definitions are docs/architecture.md's, so results compare with other
 * renderers:
 *   camera ray dc = (xi - W/2, H/2 - yi, -f), f = (H/2) / tan(30 deg),
 *   d = Rx(pitch) Rz(roll) dc, pixel centre (xi, yi) = (x + 0.5, y + 0.5)
 *   plane    eye (0,1,0), pitch -10 deg; hit y = 0; s = P.x/2, t = -P.z/2;
 *            covered where -P.z <= far
 *   plane45  the same with roll 45 deg
 *   tunnel   eye at the origin in the cylinder x^2 + y^2 = 1 (no rotation);
 *            s = atan2(P.y, P.x) * 4 / (2 pi), t = -P.z/2; covered where
 *            -P.z <= 400
 *   quad     screen-filling; with (px, py) = (xi - W/2, yi - H/2), c, s the
 *            cosine and sine of rotate_deg and zoom texels per pixel:
 *            u = Wt/2 + zoom (c px + s py), v = Ht/2 + zoom (-s px + c py),
 *            (s, t) = (u / Wt, v / Ht)
 *   sky      every pixel looks up a cube map (texture.type = cube) by its
 *            view ray d = Ry(yaw) Rx(15 deg) dc, not normalised: (s, t, r)
 *            = d, the derivatives dd/dx = R (1, 0, 0), dd/dy = R (0, -1, 0);
 *            frame k turns the camera k x move degrees about +y
 * Uncovered pixels get no request and the sky colour.
 * Frames: frame k moves the camera k x move along the view: the eye of the
 * plane scenes and the tunnel goes k x move world units along -z (t grows by
 * k x move / 2; coverage is measured from the eye), the quad slides k x move
 * texels along +u. Derivatives do not change with the frame.
 */
#ifndef TRACE_SCENE_H
#define TRACE_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "trace_order.h"
#include "trace_record.h"

enum trace_scene_kind {
	TRACE_SCENE_PLANE,
	TRACE_SCENE_PLANE45,
	TRACE_SCENE_TUNNEL,
	TRACE_SCENE_QUAD,
	TRACE_SCENE_SKY,
	TRACE_SCENE_KIND_COUNT
};

#define TRACE_MAX_SCREEN 16384u   /* largest width or height */

struct trace_scene_config {
	enum trace_scene_kind name;
	uint32_t width, height;     /* screen, pixels, 1..TRACE_MAX_SCREEN */
	double far;                 /* plane: coverage cut, world units, (0, 1e6] */
	double zoom;                /* quad: texels per pixel, [1e-4, 1e4] */
	double rotate_deg;          /* quad: rotation about the screen centre, degrees */
	uint32_t frames;            /* frames of the stream, 1..1e5 */
	double move;                /* camera motion per frame: world units (plane, tunnel), texels (quad),
				     * degrees of yaw (sky) */
	bool material;              /* sample every bound texture per pixel (the driver's; scenes ignore it) */
	uint32_t material_bindings; /* material: the first N bindings, 0 = all (the driver's) */
};

extern const char *const trace_scene_names[TRACE_SCENE_KIND_COUNT];
extern const uint8_t trace_scene_sky_rgb[3];   /* (64, 96, 160), sRGB */

void trace_scene_config_default(struct trace_scene_config *cfg);
int trace_scene_config_check(const struct trace_scene_config *cfg, char *err, size_t errlen);

/*
 * Evaluates one pixel of a scene for a texture of tex_w x tex_h texels (the
 * quad is defined in texels). Returns true and fills rec (frame and texture
 * 0) if the pixel is covered.
 */
bool trace_scene_eval(const struct trace_scene_config *cfg, uint32_t tex_w, uint32_t tex_h,
		      uint32_t x, uint32_t y, struct trace_record *rec);
/* The same in frame `frame` (rec->frame set). */
bool trace_scene_eval_frame(const struct trace_scene_config *cfg, uint32_t tex_w, uint32_t tex_h,
			    uint32_t x, uint32_t y, uint32_t frame, struct trace_record *rec);

/* The requests of a scene in a raster order, one at a time. */
struct trace_scene_stream {
	struct trace_scene_config cfg;
	uint32_t tex_w, tex_h;
	struct trace_order_config order_cfg;
	struct trace_order order;
	uint32_t frame;
};

void trace_scene_stream_start(struct trace_scene_stream *st,
			      const struct trace_scene_config *cfg,
			      const struct trace_order_config *order,
			      uint32_t tex_w, uint32_t tex_h);
/* Next covered pixel's request, frame after frame; false at the end. */
bool trace_scene_stream_next(struct trace_scene_stream *st, struct trace_record *rec);

#endif
