/* cli_draw.c — canvas, font, colour map, heat maps. */
#include "cli_draw.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_png.h"

/* 5x7 glyphs, one string of 7 rows of 5 columns each ('#' = ink). */
struct glyph {
	char ch;
	const char *rows;
};

static const struct glyph font[] = {
	{ '0', ".###.#...##..###.#.###..##...#.###." }, { '1', "..#...##....#....#....#....#...###." },
	{ '2', ".###.#...#....#...#...#...#...#####" }, { '3', "####.....#....#.###.....#....#####." },
	{ '4', "...#...##..#.#.#..#.#####...#....#." }, { '5', "######....####.....#....##...#.###." },
	{ '6', "..##..#...#....####.#...##...#.###." }, { '7', "#####....#...#...#...#....#....#..." },
	{ '8', ".###.#...##...#.###.#...##...#.###." }, { '9', ".###.#...##...#.####....#...#..##.." },
	{ 'A', ".###.#...##...#######...##...##...#" }, { 'B', "####.#...##...#####.#...##...#####." },
	{ 'C', ".###.#...##....#....#....#...#.###." }, { 'D', "###..#..#.#...##...##...##..#.###.." },
	{ 'E', "######....#....####.#....#....#####" }, { 'F', "######....#....####.#....#....#...." },
	{ 'G', ".###.#...##....#.####...##...#.####" }, { 'H', "#...##...##...#######...##...##...#" },
	{ 'I', ".###...#....#....#....#....#...###." }, { 'J', "..###...#....#....#....#.#..#..##.." },
	{ 'K', "#...##..#.#.#..##...#.#..#..#.#...#" }, { 'L', "#....#....#....#....#....#....#####" },
	{ 'M', "#...###.###.#.##...##...##...##...#" }, { 'N', "#...##...###..##.#.##..###...##...#" },
	{ 'O', ".###.#...##...##...##...##...#.###." }, { 'P', "####.#...##...#####.#....#....#...." },
	{ 'Q', ".###.#...##...##...##.#.##..#..##.#" }, { 'R', "####.#...##...#####.#.#..#..#.#...#" },
	{ 'S', ".#####....#.....###.....#....#####." }, { 'T', "#####..#....#....#....#....#....#.." },
	{ 'U', "#...##...##...##...##...##...#.###." }, { 'V', "#...##...##...##...##...#.#.#...#.." },
	{ 'W', "#...##...##...##.#.##.#.##.#.#.#.#." }, { 'X', "#...##...#.#.#...#...#.#.#...##...#" },
	{ 'Y', "#...##...#.#.#...#....#....#....#.." }, { 'Z', "#####....#...#...#...#...#....#####" },
	{ '.', "..............................##..." }, { '-', "...............#####..............." },
	{ ':', "......##...##........##...##......." }, { '/', "....#....#...#...#...#...#....#...." },
	{ '>', ".#.....#.....#.....#...#...#...#..." }, { '|', "..#....#....#....#....#....#....#.." },
	{ '(', "...#...#...#....#....#.....#.....#." }, { ')', ".#.....#.....#....#....#...#...#..." },
	{ '%', "##...##..#...#...#...#...#..##...##" }, { '+', ".......#....#..#####..#....#......." },
	{ '=', "..........#####.....#####.........." }, { '_', "..............................#####" },
	{ ',', ".........................##...#..#." }, { '[', ".###..#....#....#....#....#....###." },
	{ ']', ".###....#....#....#....#....#..###." },
};

int cli_canvas_init(struct cli_canvas *c, uint32_t width, uint32_t height, const uint8_t bg[3])
{
	c->width = width;
	c->height = height;
	c->rgb = malloc((size_t)width * height * 3);
	if (!c->rgb)
		return -1;
	for (size_t i = 0; i < (size_t)width * height; i++)
		memcpy(c->rgb + 3 * i, bg, 3);
	return 0;
}

void cli_canvas_free(struct cli_canvas *c)
{
	free(c->rgb);
	c->rgb = NULL;
}

void cli_canvas_rect(struct cli_canvas *c, int x, int y, int w, int h, const uint8_t rgb[3])
{
	for (int j = y; j < y + h; j++)
		for (int i = x; i < x + w; i++)
			if (i >= 0 && j >= 0 && (uint32_t)i < c->width && (uint32_t)j < c->height)
				memcpy(c->rgb + 3 * ((size_t)j * c->width + i), rgb, 3);
}

void cli_canvas_text(struct cli_canvas *c, int x, int y, int scale, const char *text,
		     const uint8_t rgb[3])
{
	for (; *text; text++, x += 6 * scale) {
		char ch = *text >= 'a' && *text <= 'z' ? (char)(*text - 32) : *text;
		const char *rows = NULL;
		for (size_t g = 0; g < sizeof(font) / sizeof(font[0]); g++)
			if (font[g].ch == ch)
				rows = font[g].rows;
		if (!rows)
			continue;   /* space and anything unknown */
		for (int r = 0; r < 7; r++)
			for (int col = 0; col < 5; col++)
				if (rows[r * 5 + col] == '#')
					cli_canvas_rect(c, x + col * scale, y + r * scale, scale, scale, rgb);
	}
}

void cli_canvas_blit(struct cli_canvas *c, int x, int y, const uint8_t *src, uint32_t src_w,
		     int sx, int sy, int w, int h)
{
	for (int j = 0; j < h; j++)
		for (int i = 0; i < w; i++) {
			int dx = x + i, dy = y + j;
			if (dx < 0 || dy < 0 || (uint32_t)dx >= c->width || (uint32_t)dy >= c->height)
				continue;
			memcpy(c->rgb + 3 * ((size_t)dy * c->width + dx),
			       src + 3 * ((size_t)(sy + j) * src_w + sx + i), 3);
		}
}

void cli_colormap(double t, uint8_t rgb[3])
{
	static const double stops[5][3] = {
		{ 0, 0, 4 }, { 87, 16, 110 }, { 188, 55, 84 }, { 249, 142, 9 }, { 252, 255, 164 },
	};
	if (!(t > 0))
		t = 0;
	if (t > 1)
		t = 1;
	double f = t * 4;
	int i = (int)f;
	if (i > 3)
		i = 3;
	f -= i;
	for (int c = 0; c < 3; c++)
		rgb[c] = (uint8_t)floor(stops[i][c] + (stops[i + 1][c] - stops[i][c]) * f + 0.5);
}

static void format_tick(double v, char *buf, size_t n)
{
	if (v == floor(v) && fabs(v) < 1e9)
		snprintf(buf, n, "%.0f", v);
	else
		snprintf(buf, n, "%.3g", v);
}

int cli_heatmap_write(const char *path, const double *values, const uint8_t *mask,
		      uint32_t width, uint32_t height, double vmax, const char *title,
		      char *err, size_t errlen)
{
	static const uint8_t bg[3] = { 255, 255, 255 }, ink[3] = { 0, 0, 0 }, off[3] = { 96, 96, 96 };
	const uint32_t legend = 44;
	struct cli_canvas c;
	if (!(vmax > 0))
		vmax = 1;
	if (cli_canvas_init(&c, width, height + legend, bg) < 0) {
		snprintf(err, errlen, "%s: out of memory", path);
		return -1;
	}
	for (size_t i = 0; i < (size_t)width * height; i++) {
		if (mask && !mask[i])
			memcpy(c.rgb + 3 * i, off, 3);
		else
			cli_colormap(values[i] / vmax, c.rgb + 3 * i);
	}
	/* colour bar: left 60% of the width, ticks at 0, 1/4 .. 1 */
	int bx = 8, bw = (int)(width * 6 / 10) - 16, by = (int)height + 6;
	if (bw < 40)
		bw = 40;
	for (int i = 0; i < bw; i++) {
		uint8_t col[3];
		cli_colormap((double)i / (bw - 1), col);
		cli_canvas_rect(&c, bx + i, by, 1, 12, col);
	}
	for (int k = 0; k <= 4; k++) {
		char t[32];
		int tx = bx + (bw - 1) * k / 4;
		format_tick(vmax * k / 4, t, sizeof(t));
		cli_canvas_rect(&c, tx, by + 12, 1, 4, ink);
		int tw = (int)strlen(t) * 6 - 1;
		int lx = k == 0 ? tx : k == 4 ? tx - tw + 1 : tx - tw / 2;
		cli_canvas_text(&c, lx, by + 18, 1, t, ink);
	}
	cli_canvas_text(&c, bx + bw + 12, by + 2, 1, title, ink);
	int rc = cli_png_write(path, c.rgb, c.width, c.height, 3, err, errlen);
	cli_canvas_free(&c);
	return rc;
}
