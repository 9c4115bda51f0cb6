/*
 * test_golden.c — regression against stored results: small runs over the
 * model's main switches (filters, layouts, cache geometries and policies,
 * several units, block compression, timed mode, scenes, real textures) must
 * reproduce tests/golden/NAME.txt: the run's report.txt without its version
 * and folder lines, and a hash of image.png. A deliberate change to what the
 * model computes regenerates them:
 *   TMUSIM_GOLDEN_WRITE=1 ./build/tmusim_tests golden_runs_reproduce_stored_results
 * (and the commit says why the numbers moved).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test.h"

static const struct {
	const char *name, *args;
} runs[] = {
	{ "me5", "" },
	{ "trilinear_linear", "--set sampler.filter=trilinear --set layout.kind=linear" },
	{ "aniso_morton_sectors", "--set sampler.filter=aniso16 --set layout.kind=morton --set l1.sector_bytes=16" },
	{ "ewa_6d_classify", "--set sampler.filter=ewa --set layout.kind=6d --set l1.classify=true" },
	{ "me5_4tmus_plru", "--set memory.n_tmus=4 --set l1.repl=plru" },
	{ "me5_timed", "--mode timed" },
	{ "aniso_timed_2tmus", "--set sampler.filter=aniso16 --mode timed --set memory.n_tmus=2 --set l1.sector_bytes=32" },
	{ "me5_bc1_decoded", "--set texture.format=bc1 --set memory.l1_holds=decoded" },
	{ "me5_bc7_decoded_timed", "--set texture.format=bc7 --set memory.l1_holds=decoded --mode timed" },
	{ "feline_fifo_clamp", "--set sampler.filter=feline --set l1.repl=fifo --set sampler.wrap_s=clamp" },
	{ "me5_random_xor", "--set l1.repl=random --set l1.set_hash=xor --set l1.bank_map=linear" },
	{ "nearest_pixel_order", "--set sampler.filter=nearest --set memory.issue=pixel" },
	{ "bilinear_no_l2_mirror", "--set sampler.filter=bilinear --set l2.size_kb=0 --set sampler.wrap_t=mirror" },
	{ "me5_tunnel_8ops", "--set scene.name=tunnel --set timing.bilinear_ops_per_clock=8 --set memory.n_tmus=2" },
	{ "me5_quad_coffee", "--set scene.name=quad --set scene.rotate_deg=30 --set scene.zoom=3 --texture textures/coffee.ppm" },
	{ "aniso_blocklinear_timed", "--set sampler.filter=aniso16 --set layout.kind=blocklinear --set memory.n_tmus=3 --mode timed" },
	{ "me5_brick_ytile", "--texture textures/brick.pgm --set layout.kind=ytile" },
};

static uint64_t fnv1a(const unsigned char *p, size_t n)
{
	uint64_t h = 0xcbf29ce484222325ull;
	for (size_t i = 0; i < n; i++)
		h = (h ^ p[i]) * 0x100000001b3ull;
	return h;
}

/* report.txt's results (from its first [result.*] section on: the echo of
 * the configuration above them is left out, so a new key does not rewrite
 * every golden), then the image's hash; NULL if a file is missing. Caller
 * frees. */
static char *digest(const char *dir)
{
	char path[1200];
	size_t n, m;
	snprintf(path, sizeof(path), "%s/report.txt", dir);
	char *rep = test_read_file(path, &n);
	snprintf(path, sizeof(path), "%s/image.png", dir);
	char *img = test_read_file(path, &m);
	char *out = rep && img ? malloc(n + 64) : NULL;
	if (out) {
		size_t k = 0;
		bool results = false;
		for (char *line = rep, *next; line && *line; line = next) {
			next = strchr(line, '\n');
			size_t len = next ? (size_t)(next - line) + 1 : strlen(line);
			next = next ? next + 1 : NULL;
			results |= strncmp(line, "[result.", 8) == 0;
			if (!results)
				continue;
			memcpy(out + k, line, len);
			k += len;
		}
		k += (size_t)sprintf(out + k, "image.png fnv1a64 = %016llx\n",
				     (unsigned long long)fnv1a((const unsigned char *)img, m));
		out[k] = '\0';
	}
	free(rep);
	free(img);
	return out;
}

TEST(golden_runs_reproduce_stored_results)
{
	const char *w = getenv("TMUSIM_GOLDEN_WRITE");
	bool write = w && w[0] == '1';
	for (size_t i = 0; i < sizeof(runs) / sizeof(runs[0]); i++) {
		char dir[1100], args[1800], out[256], err[512], golden[300];
		snprintf(dir, sizeof(dir), "%s", test_tmpdir("golden"));
		snprintf(args, sizeof(args), "run --quiet --width 48 --height 32 --out %s %s", dir,
			 runs[i].args);
		const char *argv[40];
		int n = 0;
		for (char *t = strtok(args, " "); t && n < 40; t = strtok(NULL, " "))
			argv[n++] = t;
		if (!CHECK(test_cli_args(out, sizeof(out), err, sizeof(err), n, argv) == 0)) {
			printf("    %s: %s\n", runs[i].name, err);
			continue;
		}
		char *got = digest(dir);
		snprintf(golden, sizeof(golden), "tests/golden/%s.txt", runs[i].name);
		if (!CHECK(got != NULL))
			continue;
		if (write) {
			CHECK(test_write_file(golden, got, strlen(got)));
			free(got);
			continue;
		}
		size_t len;
		char *want = test_read_file(golden, &len);
		bool same = want && strcmp(want, got) == 0;
		if (!same) {
			/* name the first line that differs */
			const char *a = got, *b = want ? want : "";
			while (*a && *a == *b) {
				a++;
				b++;
			}
			while (a > got && a[-1] != '\n')
				a--;
			printf("    %s differs from %s at: %.*s\n", runs[i].name, golden,
			       (int)strcspn(a, "\n"), a);
		}
		CHECK(same);
		free(want);
		free(got);
	}
}
