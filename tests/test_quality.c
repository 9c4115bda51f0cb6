/* test_quality.c — MSE, PSNR, SSIM known values; the ideal EWA reference
 * against the supersampled one; run and compare outputs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "test.h"
#include "tmu_procedural.h"
#include "tmu_quality.h"
#include "tmu_unit.h"

static char out[1 << 16], err[1 << 14];

TEST(quality_mse_psnr_ssim_known_values)
{
	enum { W = 32, H = 24 };
	static uint8_t a[W * H * 3], b[W * H * 3], mask[W * H];
	for (int i = 0; i < W * H * 3; i++) {
		a[i] = (uint8_t)((i * 37) % 251);
		b[i] = a[i];
	}
	CHECK_NEAR(tmu_quality_mse(a, b, NULL, W, H), 0, 0);
	CHECK(isinf(tmu_quality_psnr(0)));
	CHECK_NEAR(tmu_quality_ssim(a, b, NULL, W, H), 1.0, 1e-12);
	/* constant images 100 and 110: MSE 100, PSNR 28.13 dB, and with zero
	 * variance SSIM = (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1) */
	memset(a, 100, sizeof(a));
	memset(b, 110, sizeof(b));
	CHECK_NEAR(tmu_quality_mse(a, b, NULL, W, H), 100, 1e-12);
	CHECK_NEAR(tmu_quality_psnr(100), 10 * log10(65025.0 / 100), 1e-12);
	CHECK_NEAR(tmu_quality_psnr(100), 28.1308, 1e-4);
	double c1 = 6.5025;
	CHECK_NEAR(tmu_quality_ssim(a, b, NULL, W, H), (22000 + c1) / (10000 + 12100 + c1), 1e-9);
	/* a mask restricts MSE to the marked pixels */
	memset(mask, 0, sizeof(mask));
	mask[5] = 1;
	b[15] = 100;   /* pixel 5, channel 0 */
	CHECK_NEAR(tmu_quality_mse(a, b, mask, W, H), (0 + 100 + 100) / 3.0, 1e-12);
	/* an inverted checker against itself shifted in contrast: structure
	 * term -1, so SSIM is negative */
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++)
			for (int c = 0; c < 3; c++) {
				a[3 * (y * W + x) + c] = ((x + y) & 1) ? 200 : 50;
				b[3 * (y * W + x) + c] = ((x + y) & 1) ? 50 : 200;
			}
	CHECK(tmu_quality_ssim(a, b, NULL, W, H) < -0.9);
}

TEST(ideal_reference_agrees_with_supersampled)
{
	/* A moderate scene: the plane at 48x36 with the far cut at 12 world
	 * units (eccentricity up to ~10), on a smooth noise texture. */
	struct sim_config cfg;
	sim_config_default(&cfg);
	cfg.scene.width = 48;
	cfg.scene.height = 36;
	cfg.scene.far = 12;
	strcpy(cfg.texture.source, "noise:4");
	cfg.texture.size = 256;
	char msg[600];
	struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
	if (!CHECK(tex))
		return;
	struct tmu_sampler_config smp = cfg.sampler;
	smp.filter = TMU_FILTER_EWA_IDEAL;
	struct tmu_unit *u = tmu_unit_create(&smp, tex, msg, sizeof(msg));
	size_t n = (size_t)cfg.scene.width * cfg.scene.height;
	uint8_t *a = calloc(n, 3), *b = calloc(n, 3), *mask = calloc(n, 1);
	struct trace_scene_stream st;
	struct trace_record rec;
	trace_scene_stream_start(&st, &cfg.scene, &cfg.raster, tex->width, tex->height);
	unsigned max_grid = 0;
	while (u && a && b && mask && trace_scene_stream_next(&st, &rec)) {
		struct tmu_request r = { .s = rec.s, .t = rec.t, .dsdx = rec.dsdx, .dtdx = rec.dtdx,
					  .dsdy = rec.dsdy, .dtdy = rec.dtdy };
		float x[4], y[4];
		tmu_unit_sample(u, &r, x);
		unsigned g = tmu_supersample(tex, &smp, rec.s, rec.t, rec.dsdx, rec.dtdx, rec.dsdy,
					     rec.dtdy, 256, y);
		max_grid = g > max_grid ? g : max_grid;
		size_t i = (size_t)rec.y * cfg.scene.width + rec.x;
		mask[i] = 1;
		for (int c = 0; c < 3; c++) {
			a[3 * i + c] = tmu_srgb_encode8(x[c]);
			b[3 * i + c] = tmu_srgb_encode8(y[c]);
		}
	}
	double psnr = tmu_quality_psnr(tmu_quality_mse(a, b, mask, cfg.scene.width, cfg.scene.height));
	fprintf(stderr, "  ideal vs supersampled: PSNR %.2f dB (grid up to %u^2)\n", psnr, max_grid);
	CHECK(psnr > 45.0);   /* measured 54.17 dB (57.96 at 128x96, grid 512) */
	free(a);
	free(b);
	free(mask);
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(run_writes_quality_and_heat_maps)
{
	char dir[1100], p[1200];
	snprintf(dir, sizeof(dir), "%s", test_tmpdir("run_quality"));
	int rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "96",
			  "--height", "64", "--out", dir, NULL);
	CHECK_EQ(rc, 0);
	static const char *const files[] = { "image.png", "reference.png", "error.png", "workload.png" };
	for (int i = 0; i < 4; i++) {
		snprintf(p, sizeof(p), "%s/%s", dir, files[i]);
		CHECK(test_file_exists(p));
	}
	size_t len;
	snprintf(p, sizeof(p), "%s/report.json", dir);
	char *json = test_read_file(p, &len);
	CHECK_CONTAINS(json, "\"quality\": {");
	CHECK_CONTAINS(json, "\"mse\": ");
	CHECK_CONTAINS(json, "\"psnr_db\": ");
	CHECK_CONTAINS(json, "\"ssim\": ");
	CHECK_CONTAINS(json, "\"filter\": \"me5\"");
	CHECK_CONTAINS(json, "\"distinct_texels\": ");
	free(json);
	/* the reference filter against itself: identical, PSNR null, SSIM 1 */
	rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "64",
		      "--height", "48", "--filter", "ewa_ideal", "--out", dir, NULL);
	CHECK_EQ(rc, 0);
	json = test_read_file(p, &len);
	CHECK_CONTAINS(json, "\"psnr_db\": null");
	CHECK_CONTAINS(json, "\"ssim\": 1.000000");
	free(json);
}

TEST(compare_writes_table_csv_and_contact_sheet)
{
	char dir[1100], p[1200];
	snprintf(dir, sizeof(dir), "%s", test_tmpdir("compare"));
	int rc = test_cli(out, sizeof(out), err, sizeof(err), "compare", "--width", "128",
			  "--height", "96", "--filters", "trilinear,aniso16,me5,ewa", "--out", dir, NULL);
	if (!CHECK_EQ(rc, 0))
		fprintf(stderr, "  %s\n", err);
	CHECK_CONTAINS(out, "me5");
	size_t len;
	snprintf(p, sizeof(p), "%s/compare.csv", dir);
	char *csv = test_read_file(p, &len);
	CHECK_CONTAINS(csv, "filter,mse,psnr_db,ssim,cost_mean,cost_p99,cost_max,");
	CHECK_CONTAINS(csv, "\nme5,");
	int lines = 0;
	for (size_t i = 0; csv && i < len; i++)
		lines += csv[i] == '\n';
	CHECK_EQ(lines, 5);
	free(csv);
	snprintf(p, sizeof(p), "%s/contact.png", dir);
	CHECK(test_file_exists(p));
	/* two threads, same bytes as before: run it again elsewhere */
	char dir2[1200], p2[1300];
	snprintf(dir2, sizeof(dir2), "%s/again", dir);
	rc = test_cli(out, sizeof(out), err, sizeof(err), "compare", "--width", "128", "--height", "96",
		      "--filters", "trilinear,aniso16,me5,ewa", "--out", dir2, NULL);
	CHECK_EQ(rc, 0);
	static const char *const files[] = { "compare.csv", "contact.png" };
	for (int i = 0; i < 2; i++) {
		size_t la, lb;
		snprintf(p, sizeof(p), "%s/%s", dir, files[i]);
		snprintf(p2, sizeof(p2), "%s/%s", dir2, files[i]);
		char *a = test_read_file(p, &la), *b = test_read_file(p2, &lb);
		CHECK(a && b && la == lb && memcmp(a, b, la) == 0);
		free(a);
		free(b);
	}
	rc = test_cli(out, sizeof(out), err, sizeof(err), "compare", "--width", "64", "--height", "48",
		      "--filters", "me5,sinc", "--out", dir, NULL);
	CHECK_EQ(rc, 2);
	CHECK_CONTAINS(err, "--filters: unknown filter (got \"sinc\"");
	rc = test_cli(out, sizeof(out), err, sizeof(err), "compare", "--filters", "me5,,ewa", NULL);
	CHECK_EQ(rc, 2);
	CHECK_CONTAINS(err, "--filters: bad list");
}

/* SSIM as it was computed before the strip-wise passes: whole-image luma and
 * whole-image horizontal sums (56 bytes per pixel). Kept here as the
 * definition the strip-wise version must reproduce bit for bit. */
static double ssim_whole_image(const uint8_t *a, const uint8_t *b, const uint8_t *mask,
			       uint32_t width, uint32_t height)
{
	enum { R = 5, W = 2 * R + 1 };
	if (width < W || height < W)
		return -2;
	double g[W], gs = 0;
	for (int i = 0; i < W; i++) {
		g[i] = exp(-(double)((i - R) * (i - R)) / (2 * 1.5 * 1.5));
		gs += g[i];
	}
	for (int i = 0; i < W; i++)
		g[i] /= gs;
	size_t n = (size_t)width * height;
	double *x = malloc(sizeof(double) * n * 2), *h = malloc(sizeof(double) * n * 5);
	double *y = x + n;
	for (size_t i = 0; i < n; i++) {
		x[i] = 0.2126 * a[3 * i] + 0.7152 * a[3 * i + 1] + 0.0722 * a[3 * i + 2];
		y[i] = 0.2126 * b[3 * i] + 0.7152 * b[3 * i + 1] + 0.0722 * b[3 * i + 2];
	}
	for (uint32_t r = 0; r < height; r++)
		for (uint32_t c = R; c + R < width; c++) {
			double s[5] = { 0, 0, 0, 0, 0 };
			for (int k = -R; k <= R; k++) {
				size_t i = (size_t)r * width + c + k;
				double w = g[k + R];
				s[0] += w * x[i];
				s[1] += w * y[i];
				s[2] += w * x[i] * x[i];
				s[3] += w * y[i] * y[i];
				s[4] += w * x[i] * y[i];
			}
			for (int m = 0; m < 5; m++)
				h[m * n + (size_t)r * width + c] = s[m];
		}
	const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
	double total = 0;
	uint64_t count = 0;
	for (uint32_t r = R; r + R < height; r++)
		for (uint32_t c = R; c + R < width; c++) {
			size_t centre = (size_t)r * width + c;
			if (mask && !mask[centre])
				continue;
			double s[5] = { 0, 0, 0, 0, 0 };
			for (int k = -R; k <= R; k++)
				for (int m = 0; m < 5; m++)
					s[m] += g[k + R] * h[m * n + centre + (ptrdiff_t)k * width];
			double mx = s[0], my = s[1];
			double vx = s[2] - mx * mx, vy = s[3] - my * my, cov = s[4] - mx * my;
			total += ((2 * mx * my + c1) * (2 * cov + c2)) /
				 ((mx * mx + my * my + c1) * (vx + vy + c2));
			count++;
		}
	free(x);
	free(h);
	return count ? total / count : -2;
}

static bool stop_at_third_row(void *ctx)
{
	return ++*(int *)ctx >= 3;
}

TEST(ssim_strips_equal_whole_image_bit_for_bit)
{
	static const uint32_t sizes[][2] = { { 11, 11 }, { 11, 30 }, { 40, 11 }, { 12, 13 },
					     { 97, 61 }, { 256, 23 }, { 10, 50 }, { 50, 10 } };
	uint32_t seed = 12345;
	for (size_t k = 0; k < sizeof(sizes) / sizeof(sizes[0]); k++) {
		uint32_t w = sizes[k][0], h = sizes[k][1];
		size_t n = (size_t)w * h;
		uint8_t *a = malloc(3 * n), *b = malloc(3 * n), *mask = malloc(n);
		for (size_t i = 0; i < 3 * n; i++) {
			seed = seed * 1664525u + 1013904223u;
			a[i] = (uint8_t)(seed >> 24);
			/* b: a plus noise of a few units, like a filtered image */
			b[i] = (uint8_t)(a[i] + (int)((seed >> 8) & 7) - 3);
		}
		for (size_t i = 0; i < n; i++) {
			seed = seed * 1664525u + 1013904223u;
			mask[i] = (seed >> 20) % 3 != 0;
		}
		for (int m = 0; m < 2; m++) {
			const uint8_t *mk = m ? mask : NULL;
			double want = ssim_whole_image(a, b, mk, w, h);
			double got = tmu_quality_ssim(a, b, mk, w, h);
			if (!CHECK(memcmp(&want, &got, sizeof(got)) == 0))
				fprintf(stderr, "  %ux%u mask %d: %.17g against %.17g\n", w, h, m, got, want);
		}
		int calls = 0;
		if (w >= 11 && h >= 11)
			CHECK(tmu_quality_ssim_stop(a, b, NULL, w, h, stop_at_third_row, &calls) == -3);
		free(a);
		free(b);
		free(mask);
	}
}
