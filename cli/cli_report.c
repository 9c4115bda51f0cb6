/* cli_report.c — text and JSON reports. */
#include "cli_report.h"

#include <math.h>
#include <string.h>

#include "cli_output.h"

static double ratio(uint64_t a, uint64_t b)
{
	return b ? (double)a / (double)b : 0.0;
}

/* --- JSON emitter ------------------------------------------------------- */

struct jw {
	FILE *f;
	int depth;
	int count[32];      /* members written at each depth */
};

static void jw_str(FILE *f, const char *s)
{
	fputc('"', f);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '"' || c == '\\')
			fprintf(f, "\\%c", c);
		else if (c < 0x20)
			fprintf(f, "\\u%04x", c);
		else
			fputc(c, f);
	}
	fputc('"', f);
}

static void jw_key(struct jw *w, const char *key)
{
	if (w->count[w->depth]++)
		fputc(',', w->f);
	fprintf(w->f, "\n%*s", 2 * w->depth, "");
	if (key) {
		jw_str(w->f, key);
		fputs(": ", w->f);
	}
}

static void jw_open(struct jw *w, const char *key, char brace)
{
	if (key || w->depth)
		jw_key(w, key);
	fputc(brace, w->f);
	w->count[++w->depth] = 0;
}

static void jw_close(struct jw *w, char brace)
{
	int had = w->count[w->depth--];
	if (had)
		fprintf(w->f, "\n%*s", 2 * w->depth, "");
	fputc(brace, w->f);
}

static void jw_u64(struct jw *w, const char *key, uint64_t v)
{
	jw_key(w, key);
	fprintf(w->f, "%llu", (unsigned long long)v);
}

/* JSON has no infinity or NaN: non-finite values are written as null. */
static void jw_num(struct jw *w, const char *key, double v)
{
	jw_key(w, key);
	if (isfinite(v))
		fprintf(w->f, "%.6f", v);
	else
		fputs("null", w->f);
}

static void jw_text(struct jw *w, const char *key, const char *v)
{
	jw_key(w, key);
	jw_str(w->f, v);
}

static void json_hist(struct jw *w, const char *key, const struct tmu_hist *h)
{
	jw_open(w, key, '{');
	jw_num(w, "mean", ratio(h->sum, h->count));
	jw_u64(w, "p50", tmu_hist_quantile(h, 0.50));
	jw_u64(w, "p99", tmu_hist_quantile(h, 0.99));
	jw_u64(w, "max", h->max);
	jw_open(w, "histogram", '[');
	for (unsigned i = 0; i < TMU_HIST_BINS; i++) {
		if (!h->bins[i])
			continue;
		jw_key(w, NULL);
		fprintf(w->f, "[%llu, %llu]", (unsigned long long)tmu_hist_bin_lo(i),
			(unsigned long long)h->bins[i]);
	}
	jw_close(w, ']');
	jw_close(w, '}');
}

int cli_report_write_json(const char *path, const char *command, const struct cli_config *cfg,
			  const struct cli_sim_result *res, char *err, size_t errlen)
{
	struct cli_output out;
	if (cli_output_open(&out, path, err, errlen) < 0)
		return -1;
	struct jw w = { out.f, 0, { 0 } };
	const struct tmu_stats *t = &res->tmu;
	char val[CLI_PATH_MAX + 8];

	jw_open(&w, NULL, '{');
	jw_open(&w, "tmusim", '{');
	jw_text(&w, "version", TMUSIM_VERSION);
	jw_text(&w, "command", command);
	jw_close(&w, '}');
	jw_open(&w, "config", '{');
	for (size_t i = 0; i < cli_config_key_count(); i++) {
		cli_config_key_format(cfg, i, val, sizeof(val));
		jw_text(&w, cli_config_key_name(i), val);
	}
	jw_close(&w, '}');
	jw_open(&w, "texture", '{');
	jw_text(&w, "source", res->texture.source);
	jw_text(&w, "format", tmu_format_name(res->texture.format));
	jw_u64(&w, "width", res->texture.width);
	jw_u64(&w, "height", res->texture.height);
	jw_u64(&w, "levels", res->texture.levels);
	jw_close(&w, '}');
	jw_open(&w, "screen", '{');
	jw_u64(&w, "width", res->width);
	jw_u64(&w, "height", res->height);
	jw_u64(&w, "pixels", res->screen_pixels);
	jw_u64(&w, "covered_pixels", res->covered_pixels);
	jw_close(&w, '}');
	jw_open(&w, "tmu", '{');
	jw_u64(&w, "pixels", res->covered_pixels);
	jw_u64(&w, "requests", t->requests);
	jw_u64(&w, "bad_requests", t->bad_requests);
	jw_u64(&w, "probes", t->probes);
	jw_u64(&w, "samples", t->samples);
	jw_u64(&w, "ops", t->ops);
	jw_u64(&w, "bilinear_ops", t->bilinear_ops);
	jw_u64(&w, "point_ops", t->point_ops);
	jw_u64(&w, "taps", t->taps);
	jw_u64(&w, "texel_reads", t->taps);
	jw_u64(&w, "distinct_texels", t->distinct_texels);
	jw_u64(&w, "ewa_cap_hits", t->ewa_cap_hits);
	jw_text(&w, "filter", res->filter_label);
	jw_close(&w, '}');
	if (res->quality.valid) {
		jw_open(&w, "quality", '{');
		jw_text(&w, "reference", "ewa_ideal");
		jw_num(&w, "mse", res->quality.mse);
		jw_num(&w, "psnr_db", res->quality.psnr_db);
		jw_num(&w, "ssim", res->quality.ssim);
		jw_u64(&w, "hi_aniso_pixels", res->quality.hi_pixels);
		jw_num(&w, "hi_aniso_mse", res->quality.hi_mse);
		jw_num(&w, "hi_aniso_psnr_db", res->quality.hi_psnr_db);
		jw_num(&w, "hi_aniso_ssim", res->quality.hi_ssim);
		jw_close(&w, '}');
	}
	jw_open(&w, "workload", '{');
	json_hist(&w, "bilinear_ops_per_pixel", &t->hist_bilinear);
	json_hist(&w, "texel_reads_per_pixel", &t->hist_taps);
	jw_num(&w, "probes_per_pixel", ratio(t->probes, t->requests));
	jw_num(&w, "samples_per_pixel", ratio(t->samples, t->requests));
	jw_num(&w, "distinct_texels_per_pixel", ratio(t->distinct_texels, t->requests));
	jw_close(&w, '}');
	jw_close(&w, '}');
	fputc('\n', out.f);
	return cli_output_commit(&out, err, errlen);
}

static void txt_hist(FILE *f, const char *name, const struct tmu_hist *h)
{
	fprintf(f, "%s.mean = %.6f\n", name, ratio(h->sum, h->count));
	fprintf(f, "%s.p50 = %llu\n", name, (unsigned long long)tmu_hist_quantile(h, 0.50));
	fprintf(f, "%s.p99 = %llu\n", name, (unsigned long long)tmu_hist_quantile(h, 0.99));
	fprintf(f, "%s.max = %llu\n", name, (unsigned long long)h->max);
}

int cli_report_write_txt(const char *path, const char *command, const struct cli_config *cfg,
			 const struct cli_sim_result *res, char *err, size_t errlen)
{
	struct cli_output out;
	if (cli_output_open(&out, path, err, errlen) < 0)
		return -1;
	FILE *f = out.f;
	const struct tmu_stats *t = &res->tmu;
	fprintf(f, "; tmusim %s %s report\n", TMUSIM_VERSION, command);
	fprintf(f, "; resolved configuration: this file is a valid --config ([result.*] sections are ignored)\n\n");
	cli_config_write_ini(cfg, f);
	fprintf(f, "\n[result.texture]\nsource = %s\nformat = %s\nwidth = %u\nheight = %u\nlevels = %u\n",
		res->texture.source, tmu_format_name(res->texture.format), res->texture.width,
		res->texture.height, res->texture.levels);
	fprintf(f, "\n[result.screen]\nwidth = %u\nheight = %u\npixels = %llu\ncovered_pixels = %llu\n",
		res->width, res->height, (unsigned long long)res->screen_pixels,
		(unsigned long long)res->covered_pixels);
	fprintf(f, "\n[result.tmu]\npixels = %llu\nrequests = %llu\nbad_requests = %llu\n"
		"probes = %llu\nsamples = %llu\nops = %llu\nbilinear_ops = %llu\n"
		"point_ops = %llu\ntaps = %llu\ntexel_reads = %llu\ndistinct_texels = %llu\n"
		"ewa_cap_hits = %llu\nfilter = %s\n",
		(unsigned long long)res->covered_pixels, (unsigned long long)t->requests,
		(unsigned long long)t->bad_requests, (unsigned long long)t->probes,
		(unsigned long long)t->samples, (unsigned long long)t->ops,
		(unsigned long long)t->bilinear_ops, (unsigned long long)t->point_ops,
		(unsigned long long)t->taps, (unsigned long long)t->taps,
		(unsigned long long)t->distinct_texels, (unsigned long long)t->ewa_cap_hits,
		res->filter_label);
	if (res->quality.valid)
		fprintf(f, "\n[result.quality]\nreference = ewa_ideal\nmse = %.6f\npsnr_db = %.6f\nssim = %.6f\n"
			"hi_aniso_pixels = %llu\nhi_aniso_mse = %.6f\nhi_aniso_psnr_db = %.6f\nhi_aniso_ssim = %.6f\n",
			res->quality.mse, res->quality.psnr_db, res->quality.ssim,
			(unsigned long long)res->quality.hi_pixels, res->quality.hi_mse,
			res->quality.hi_psnr_db, res->quality.hi_ssim);
	fprintf(f, "\n[result.workload]\n");
	txt_hist(f, "bilinear_ops_per_pixel", &t->hist_bilinear);
	txt_hist(f, "texel_reads_per_pixel", &t->hist_taps);
	fprintf(f, "probes_per_pixel = %.6f\nsamples_per_pixel = %.6f\ndistinct_texels_per_pixel = %.6f\n",
		ratio(t->probes, t->requests), ratio(t->samples, t->requests),
		ratio(t->distinct_texels, t->requests));
	return cli_output_commit(&out, err, errlen);
}

void cli_report_summary(FILE *out, const struct cli_config *cfg,
			const struct cli_sim_result *res)
{
	const struct tmu_stats *t = &res->tmu;
	fprintf(out, "scene %s %ux%u, texture %s %ux%u %s (%u levels), filter %s\n",
		trace_scene_names[cfg->scene.name], res->width, res->height,
		res->texture.source, res->texture.width, res->texture.height,
		tmu_format_name(res->texture.format), res->texture.levels,
		res->filter_label);
	fprintf(out, "  %llu of %llu pixels textured; per pixel: bilinear ops mean %.3f p99 %llu max %llu, texel reads mean %.3f\n",
		(unsigned long long)res->covered_pixels, (unsigned long long)res->screen_pixels,
		ratio(t->hist_bilinear.sum, t->hist_bilinear.count),
		(unsigned long long)tmu_hist_quantile(&t->hist_bilinear, 0.99),
		(unsigned long long)t->hist_bilinear.max,
		ratio(t->hist_taps.sum, t->hist_taps.count));
	if (res->quality.valid)
		fprintf(out, "  quality against the ideal EWA reference: PSNR %.2f dB, SSIM %.4f, MSE %.3f;"
			" where eccentricity > 16 (%llu px): PSNR %.2f dB, SSIM %.4f\n",
			res->quality.psnr_db, res->quality.ssim, res->quality.mse,
			(unsigned long long)res->quality.hi_pixels, res->quality.hi_psnr_db,
			res->quality.hi_ssim);
}
