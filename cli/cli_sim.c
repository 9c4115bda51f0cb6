/* cli_sim.c — texture loading and the functional render loop. */
#include "cli_sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tmu_image.h"
#include "tmu_footprint.h"
#include "tmu_procedural.h"
#include "tmu_quality.h"
#include "tmu_unit.h"
#include "trace_scene.h"

static enum tmu_format resolve_format(enum cli_texformat f, unsigned channels)
{
	switch (f) {
	case CLI_TEXFORMAT_R8_UNORM: return TMU_FORMAT_R8_UNORM;
	case CLI_TEXFORMAT_RGBA8_UNORM: return TMU_FORMAT_RGBA8_UNORM;
	case CLI_TEXFORMAT_RGBA8_SRGB: return TMU_FORMAT_RGBA8_SRGB;
	default: return channels == 1 ? TMU_FORMAT_R8_UNORM : TMU_FORMAT_RGBA8_SRGB;
	}
}

struct tmu_texture *cli_texture_load(const struct cli_texture_config *cfg,
				     char *err, size_t errlen)
{
	char why[512];
	if (tmu_procedural_is(cfg->source)) {
		struct tmu_texture *t = tmu_procedural_create(cfg->source, cfg->size,
							      resolve_format(cfg->format, 4),
							      why, sizeof(why));
		if (!t)
			snprintf(err, errlen, "texture.source: %s", why);
		return t;
	}
	struct tmu_image img;
	if (tmu_image_load(cfg->source, &img, why, sizeof(why)) < 0) {
		if (access(cfg->source, F_OK) != 0)
			snprintf(err, errlen, "texture.source: %s; not a procedural texture either (expected checker[:N], grid[:N], mipcolors, noise[:SEED] or a netpbm file)",
				 why);
		else
			snprintf(err, errlen, "texture.source: %s", why);
		return NULL;
	}
	struct tmu_texture *t = tmu_texture_from_image(&img, resolve_format(cfg->format, img.channels),
						       why, sizeof(why));
	tmu_image_free(&img);
	if (!t)
		snprintf(err, errlen, "texture.source: %s: %s", cfg->source, why);
	return t;
}

int cli_sim_run(const struct cli_config *cfg, const struct tmu_sampler_config *smp,
		const struct tmu_texture *tex, struct cli_sim_result *res,
		char *err, size_t errlen)
{
	memset(res, 0, sizeof(*res));
	if (!smp)
		smp = &cfg->sampler;
	uint32_t w = cfg->scene.width, h = cfg->scene.height;
	struct tmu_unit *unit = tmu_unit_create(smp, tex, err, errlen);
	if (!unit)
		return -1;
	tmu_sampler_label(smp, res->filter_label, sizeof(res->filter_label));
	res->width = w;
	res->height = h;
	res->screen_pixels = (uint64_t)w * h;
	res->image = malloc((size_t)w * h * 3);
	res->mask = calloc((size_t)w * h, 1);
	res->hi_mask = calloc((size_t)w * h, 1);
	res->work = calloc((size_t)w * h, sizeof(uint32_t));
	if (!res->image || !res->mask || !res->hi_mask || !res->work) {
		tmu_unit_destroy(unit);
		cli_sim_result_free(res);
		snprintf(err, errlen, "out of memory for a %ux%u image", w, h);
		return -1;
	}
	for (size_t i = 0; i < (size_t)w * h; i++)
		memcpy(res->image + 3 * i, trace_scene_sky_rgb, 3);

	bool srgb = tmu_format_is_srgb(tex->format);
	struct trace_scene_stream st;
	struct trace_record rec;
	trace_scene_stream_start(&st, &cfg->scene, &cfg->raster, tex->width, tex->height);
	while (trace_scene_stream_next(&st, &rec)) {
		struct tmu_request req = { rec.s, rec.t, rec.dsdx, rec.dtdx, rec.dsdy, rec.dtdy,
					   rec.frame };
		float rgba[4];
		if (tmu_unit_sample(unit, &req, rgba) < 0) {
			snprintf(err, errlen, "out of memory planning pixel (%u, %u)", rec.x, rec.y);
			tmu_unit_destroy(unit);
			cli_sim_result_free(res);
			return -1;
		}
		size_t pi = (size_t)rec.y * w + rec.x;
		uint8_t *px = res->image + 3 * pi;
		for (int c = 0; c < 3; c++)
			px[c] = srgb ? tmu_srgb_encode8(rgba[c]) : tmu_unorm_encode8(rgba[c]);
		const struct tmu_plan *plan = tmu_unit_last_plan(unit);
		res->mask[pi] = 1;
		struct tmu_footprint fp;
		tmu_footprint_from_derivs(rec.dsdx, rec.dtdx, rec.dsdy, rec.dtdy, tex->width,
					  tex->height, &fp);
		res->hi_mask[pi] = fp.r_major > 16.0 * fp.r_minor;
		res->work[pi] = plan->n_bilinear + (plan->n_point + 3) / 4;
		res->covered_pixels++;
	}
	res->tmu = *tmu_unit_stats(unit);
	snprintf(res->texture.source, sizeof(res->texture.source), "%s", cfg->texture.source);
	res->texture.format = tex->format;
	res->texture.width = tex->width;
	res->texture.height = tex->height;
	res->texture.levels = tex->levels;
	tmu_unit_destroy(unit);
	return 0;
}

void cli_sim_result_free(struct cli_sim_result *res)
{
	free(res->image);
	free(res->mask);
	free(res->hi_mask);
	free(res->work);
	res->image = NULL;
	res->mask = NULL;
	res->hi_mask = NULL;
	res->work = NULL;
}

void cli_sim_quality(struct cli_sim_result *res, const struct cli_sim_result *ref)
{
	res->quality.valid = true;
	res->quality.mse = tmu_quality_mse(res->image, ref->image, ref->mask, res->width, res->height);
	res->quality.psnr_db = tmu_quality_psnr(res->quality.mse);
	res->quality.ssim = tmu_quality_ssim(res->image, ref->image, ref->mask, res->width, res->height);
	uint64_t n = 0;
	for (size_t i = 0; i < (size_t)res->width * res->height; i++)
		n += ref->hi_mask[i];
	res->quality.hi_pixels = n;
	res->quality.hi_mse = tmu_quality_mse(res->image, ref->image, ref->hi_mask, res->width, res->height);
	res->quality.hi_psnr_db = tmu_quality_psnr(res->quality.hi_mse);
	res->quality.hi_ssim = n ? tmu_quality_ssim(res->image, ref->image, ref->hi_mask, res->width,
						    res->height) : 1.0;
}
