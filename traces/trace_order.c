/* trace_order.c — scanline and tiled (quads inside) pixel walks. */
#include "trace_order.h"

#include <stdio.h>
#include <string.h>

const char *const trace_order_names[TRACE_ORDER_KIND_COUNT] = { "scanline", "tiled" };

void trace_order_config_default(struct trace_order_config *cfg)
{
	cfg->kind = TRACE_ORDER_TILED;
	cfg->tile = 8;
}

int trace_order_config_check(const struct trace_order_config *cfg, char *err, size_t errlen)
{
	if ((unsigned)cfg->kind >= TRACE_ORDER_KIND_COUNT) {
		snprintf(err, errlen, "raster.order: unknown order %d", (int)cfg->kind);
		return -1;
	}
	if (cfg->tile < 2 || cfg->tile > 256 || (cfg->tile & 1)) {
		snprintf(err, errlen, "raster.tile: bad tile size (got %u, expected an even number 2..256)",
			 cfg->tile);
		return -1;
	}
	return 0;
}

void trace_order_start(struct trace_order *o, const struct trace_order_config *cfg,
		       uint32_t width, uint32_t height)
{
	memset(o, 0, sizeof(*o));
	o->cfg = *cfg;
	o->width = width;
	o->height = height;
	o->done = width == 0 || height == 0;
}

static bool next_scanline(struct trace_order *o, uint32_t *x, uint32_t *y)
{
	*x = o->sx;
	*y = o->sy;
	if (++o->sx == o->width) {
		o->sx = 0;
		if (++o->sy == o->height)
			o->done = true;
	}
	return true;
}

/* Advances the tiled walk by one position (which may lie off screen). */
static void advance_tiled(struct trace_order *o)
{
	uint32_t n = o->cfg.tile, qpr = n / 2;
	if (++o->pi < 4)
		return;
	o->pi = 0;
	if (++o->qi < qpr * qpr)
		return;
	o->qi = 0;
	o->tx += n;
	if (o->tx >= o->width) {
		o->tx = 0;
		o->ty += n;
		if (o->ty >= o->height)
			o->done = true;
	}
}

static bool next_tiled(struct trace_order *o, uint32_t *x, uint32_t *y)
{
	uint32_t qpr = o->cfg.tile / 2;
	while (!o->done) {
		uint32_t px = o->tx + 2 * (o->qi % qpr) + (o->pi & 1);
		uint32_t py = o->ty + 2 * (o->qi / qpr) + (o->pi >> 1);
		advance_tiled(o);
		if (px < o->width && py < o->height) {
			*x = px;
			*y = py;
			return true;
		}
	}
	return false;
}

bool trace_order_next(struct trace_order *o, uint32_t *x, uint32_t *y)
{
	if (o->done)
		return false;
	o->index++;
	if (o->cfg.kind == TRACE_ORDER_SCANLINE)
		return next_scanline(o, x, y);
	return next_tiled(o, x, y);
}
