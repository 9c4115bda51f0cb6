/* test_bindings.c — texture bindings, material and sky scenes, per-texture
 * counters, trace format v2 (docs/config.md "Bindings",
 * docs/trace-format.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "test.h"
#include "trace_file.h"

static char out[1 << 16], err[1 << 14];

/* A configuration of three bindings sampled per pixel. */
static void material_config(struct sim_config *cfg)
{
	static const char *const sets[] = {
		"scene.material=true", "texture.source=checker:8", "texture.size=128",
		"texture1.source=noise:3", "texture1.size=64", "texture1.format=r8_unorm",
		"texture2.source=grid:16", "texture2.size=128", "texture2.uv_scale=8",
		"texture2.format=bc1", "sampler2.filter=trilinear", "sampler2.wrap_s=clamp",
	};
	char msg[300];
	sim_config_default(cfg);
	cfg->scene.width = 96;
	cfg->scene.height = 64;
	for (size_t i = 0; i < sizeof(sets) / sizeof(sets[0]); i++)
		CHECK(sim_config_set_assignment(cfg, sets[i], "test", msg, sizeof(msg)) == 0);
}

TEST(bindings_keys_rules_and_echo)
{
	struct sim_config cfg;
	char msg[300];
	sim_config_default(&cfg);
	CHECK_EQ(sim_config_n_textures(&cfg), 1);
	/* a gap in the bindings names the empty one */
	CHECK(sim_config_set(&cfg, "texture2.source", "checker", "test", msg, sizeof(msg)) == 0);
	CHECK(sim_config_check(&cfg, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "texture2.source: bound, but texture1.source is empty");
	CHECK(sim_config_set(&cfg, "texture1.source", "grid", "test", msg, sizeof(msg)) == 0);
	CHECK(sim_config_check(&cfg, msg, sizeof(msg)) == 0);
	CHECK_EQ(sim_config_n_textures(&cfg), 3);
	/* samplerN.filter: run or a spec; a bad spec names the key */
	CHECK(sim_config_set(&cfg, "sampler3.filter", "bogus", "x.ini:3", msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "x.ini:3: sampler3.filter:");
	CHECK(sim_config_set(&cfg, "sampler1.filter", "aniso4", "test", msg, sizeof(msg)) == 0);
	CHECK(sim_config_set(&cfg, "sampler1.wrap_t", "mirror", "test", msg, sizeof(msg)) == 0);
	struct tmu_sampler_config run, s1, s2;
	tmu_sampler_config_default(&run);
	run.filter = TMU_FILTER_EWA;
	run.wrap_s = TMU_WRAP_CLAMP;
	sim_config_sampler(&cfg, 1, &run, &s1);
	CHECK_EQ(s1.filter, TMU_FILTER_ANISO);
	CHECK_EQ(s1.max_aniso, 4);
	CHECK_EQ(s1.wrap_t, TMU_WRAP_MIRROR);
	CHECK_EQ(s1.wrap_s, TMU_WRAP_REPEAT);   /* its own state, not [sampler]'s */
	sim_config_sampler(&cfg, 2, &run, &s2);   /* filter = run */
	CHECK_EQ(s2.filter, TMU_FILTER_EWA);
	CHECK_EQ(s2.wrap_s, TMU_WRAP_REPEAT);
	/* the echo has the bindings in use only, and reads back */
	char *text = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);
	sim_config_write_ini(&cfg, f);
	fclose(f);
	CHECK_CONTAINS(text, "[texture2]\nsource = checker\n");
	CHECK_CONTAINS(text, "[sampler1]\nfilter = aniso4\n");
	CHECK(strstr(text, "[texture3]") == NULL);
	CHECK(strstr(text, "[sampler4]") == NULL);
	struct sim_config back;
	sim_config_default(&back);
	CHECK(sim_config_parse_ini(&back, text, len, "echo", msg, sizeof(msg)) == 0);
	char *again = NULL;
	size_t len2 = 0;
	f = open_memstream(&again, &len2);
	sim_config_write_ini(&back, f);
	fclose(f);
	CHECK(len2 == len && memcmp(again, text, len) == 0);
	CHECK_EQ(sim_config_n_textures(&back), 3);
	free(again);
	free(text);
}

TEST(material_scene_per_texture_counters_sum_to_totals)
{
	static const char *const modes[][2] = {
		{ "memory.issue=quad", NULL }, { "memory.issue=pixel", NULL },
		{ "memory.l1_holds=decoded", "memory.n_tmus=2" }, { "layout.kind=morton", "texture1.layout=linear" },
	};
	char msg[600];
	for (size_t m = 0; m < sizeof(modes) / sizeof(modes[0]); m++) {
		struct sim_config cfg;
		material_config(&cfg);
		for (int k = 0; k < 2 && modes[m][k]; k++)
			CHECK(sim_config_set_assignment(&cfg, modes[m][k], "test", msg, sizeof(msg)) == 0);
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		struct sim_result *res = calloc(1, sizeof(*res));
		if (!CHECK(tex && res) || !CHECK(sim_run(&cfg, NULL, tex, res, msg, sizeof(msg)) == 0)) {
			fprintf(stderr, "  %s\n", msg);
			tmu_texture_destroy(tex);
			free(res);
			return;
		}
		CHECK_EQ(res->n_textures, 3);
		uint64_t req = 0, ops = 0, acc = 0, miss = 0;
		for (unsigned b = 0; b < 3; b++) {
			req += res->textures[b].tmu.requests;
			ops += res->textures[b].tmu.ops;
			acc += res->textures[b].mem.l1_accesses;
			miss += res->textures[b].mem.l1_misses;
			/* every binding is sampled once per covered pixel */
			CHECK_EQ(res->textures[b].tmu.requests, res->covered_pixels);
			CHECK(res->textures[b].mem.l1_accesses > 0);
		}
		CHECK_EQ(req, res->tmu.requests);
		CHECK_EQ(ops, res->tmu.ops);
		CHECK_EQ(acc, res->mem.l1.accesses);
		CHECK_EQ(miss, res->mem.l1.misses);
		CHECK(sim_result_check(res, msg, sizeof(msg)) == 0);
		/* the textures lie apart, in order, aligned */
		for (unsigned b = 1; b < 3; b++)
			CHECK(res->textures[b].base >= res->textures[b - 1].base + res->textures[b - 1].layout_bytes);
		CHECK_EQ(res->textures[0].base, 0);
		/* the law notices a counter that does not add up */
		res->textures[1].tmu.ops++;
		CHECK(sim_result_check(res, msg, sizeof(msg)) < 0);
		CHECK_CONTAINS(msg, "ops do not sum");
		sim_result_free(res);
		free(res);
		tmu_texture_destroy(tex);
	}
}

/* Writes records through a writer into memory; returns the bytes. */
static char *write_trace(const struct trace_header *h, bool binary, const struct trace_record *r,
			 size_t n, size_t *len)
{
	char *buf = NULL, msg[300];
	FILE *f = open_memstream(&buf, len);
	if (binary) {   /* the binary writer seeks back: a real file */
		fclose(f);
		free(buf);
		buf = NULL;
		f = tmpfile();
	}
	struct trace_writer *w = trace_writer_open(f, binary, h, msg, sizeof(msg));
	CHECK(w != NULL);
	for (size_t i = 0; w && i < n; i++)
		CHECK(trace_writer_put(w, &r[i], msg, sizeof(msg)) == 0);
	if (w)
		CHECK(trace_writer_close(w, msg, sizeof(msg)) == 0);
	if (binary) {
		long sz = ftell(f);
		buf = malloc((size_t)sz + 1);
		rewind(f);
		*len = fread(buf, 1, (size_t)sz, f);
	}
	fclose(f);
	return buf;
}

static size_t read_all(const char *data, size_t len, struct trace_header *h, struct trace_record *r,
		       size_t cap, char *msg, size_t msglen)
{
	struct trace_reader *rd = trace_reader_open_mem(data, len, "mem", h, msg, msglen);
	size_t n = 0;
	if (!rd)
		return SIZE_MAX;
	int g;
	while (n < cap && (g = trace_reader_next(rd, &r[n], msg, msglen)) > 0)
		n++;
	trace_reader_close(rd);
	return g < 0 ? SIZE_MAX : n;
}

/* A v2 header: a 2D texture, an array of 3 layers, a cube map, a 3D
 * texture; 3 samplers. */
static void v2_header(struct trace_header *h)
{
	trace_header_init(h);
	h->width = 16;
	h->height = 8;
	h->frames = 2;
	h->n_textures = 4;
	h->n_samplers = 3;
	static const int types[4] = { TRACE_TEX_2D, TRACE_TEX_ARRAY, TRACE_TEX_CUBE, TRACE_TEX_3D };
	static const uint32_t depth[4] = { 1, 3, 6, 4 };
	for (int i = 0; i < 4; i++) {
		struct trace_texture *t = &h->tex[i];
		snprintf(t->format, sizeof(t->format), i == 1 ? "bc5" : "rgba8_srgb");
		t->width = t->height = 32;
		t->depth = depth[i];
		t->type = types[i];
		t->levels = i == 3 ? 3 : 0;
		snprintf(t->layout, sizeof(t->layout), i == 2 ? "morton" : "default");
		snprintf(t->source, sizeof(t->source), "noise:%d with a space", i);
	}
	trace_header_add_set(h, "sampler.filter=aniso8");
	trace_header_add_set(h, "sampler2.filter=trilinear");
}

TEST(trace_v2_round_trips_text_and_binary_bit_exact)
{
	struct trace_header h;
	v2_header(&h);
	/* every kind on every type that has it, with odd values */
	struct trace_record r[64];
	size_t n = 0;
	for (uint32_t tex = 0; tex < 4; tex++)
		for (uint32_t kind = 0; kind < 5; kind++) {
			if ((kind == 3 && tex == 2) || (kind == 4 && tex == 3))
				continue;   /* no fetch on a cube, no gather on 3D */
			struct trace_record *x = &r[n++];
			memset(x, 0, sizeof(*x));
			x->x = n % 16;
			x->y = (uint32_t)(n / 16) % 8;
			x->frame = n % 2;
			x->texture = tex;
			x->sampler = kind % 3;
			x->kind = kind;
			x->s = 0.1f * (float)n + 1e-7f;
			x->t = -0.3f / (float)(n + 1);
			x->r = tex >= 2 ? 0.77f + (float)n : 0;
			if (kind <= 1) {
				x->dsdx = 1.0f / 3.0f;
				x->dtdx = -2e-5f;
				x->dsdy = 3.5e-3f;
				x->dtdy = 1e-30f;
				if (tex >= 2) {
					x->drdx = 0.125f;
					x->drdy = -7.0f;
				}
			}
			if (kind == 2)
				x->lod = 2.75f;
			if (kind == 3) {
				x->ix = -3;
				x->iy = 40;
				x->s = x->t = x->r = 0;
			}
			if (kind == 3 || kind == 4)
				x->level = 1;
			if (kind == 4)
				x->comp = 2;
			if (tex == 1 || (tex == 3 && kind == 3))
				x->layer = (int32_t)(n % 3);
		}
	size_t lt, lb, lt2;
	char *text = write_trace(&h, false, r, n, &lt);
	char *bin = write_trace(&h, true, r, n, &lb);
	struct trace_header ht, hb;
	struct trace_record a[64], b[64];
	char msg[400];
	size_t na = read_all(text, lt, &ht, a, 64, msg, sizeof(msg));
	if (!CHECK_EQ(na, n))
		fprintf(stderr, "  %s\n", msg);
	size_t nb = read_all(bin, lb, &hb, b, 64, msg, sizeof(msg));
	if (!CHECK_EQ(nb, n))
		fprintf(stderr, "  %s\n", msg);
	/* the records as written, field for field, in both forms */
	CHECK(na == n && memcmp(a, r, n * sizeof(*r)) == 0);
	CHECK(nb == n && memcmp(b, r, n * sizeof(*r)) == 0);
	CHECK_EQ(ht.version, 2);
	CHECK_EQ(hb.n_samplers, 3);
	CHECK_EQ(hb.tex[1].depth, 3);
	CHECK_EQ(hb.tex[2].type, TRACE_TEX_CUBE);
	CHECK_EQ(hb.tex[3].levels, 3);
	CHECK(strcmp(hb.tex[2].layout, "morton") == 0);
	CHECK(strcmp(hb.tex[3].source, "noise:3 with a space") == 0);
	CHECK_EQ(hb.n_sets, 2);
	/* binary -> text is the text written directly, byte for byte */
	char *text2 = write_trace(&hb, false, b, n, &lt2);
	CHECK(lt2 == lt && memcmp(text2, text, lt) == 0);
	/* an implicit 2D record is 40 bytes, as in version 1 */
	struct trace_record one = r[0];
	size_t l1, l2;
	char *b1 = write_trace(&h, true, &one, 1, &l1);
	char *b2 = write_trace(&h, true, r, 0, &l2);
	CHECK_EQ(l1 - l2, 40);
	free(b1);
	free(b2);
	free(text);
	free(text2);
	free(bin);
}

static void expect_bad_v2(const char *records, const char *want)
{
	char t[4096], msg[600] = "";
	snprintf(t, sizeof(t),
		 "TMUSIM-TRACE 2\nscreen 4 4\nsamplers 2\n"
		 "texture 0 format=rgba8_srgb size=8x8 source=checker\n"
		 "texture 1 format=rgba8_srgb size=8x8x2 type=array source=checker\n"
		 "texture 2 format=rgba8_srgb size=8x8x6 type=cube source=checker\n"
		 "texture 3 format=rgba8_srgb size=8x8x4 type=3d source=checker\n"
		 "records\n%s", records);
	struct trace_header h;
	struct trace_record r[8];
	size_t n = read_all(t, strlen(t), &h, r, 8, msg, sizeof(msg));
	CHECK(n == SIZE_MAX);
	if (!CHECK_CONTAINS(msg, want))
		fprintf(stderr, "  wanted \"%s\"\n", want);
}

TEST(trace_v2_bad_records_and_headers_name_the_line)
{
	expect_bad_v2("0 0 0 1 0 implicit 0.5 0.5 0 0 0 0 2\n", ":9: layer 2 outside texture 1's 2 layers");
	expect_bad_v2("0 0 0 1 0 implicit 0.5 0.5 0 0 0 0 -1\n", ":9: layer -1 outside");
	expect_bad_v2("0 0 0 0 2 implicit 0.5 0.5 0 0 0 0\n", ":9: sampler 2 not in the header (2 samplers)");
	expect_bad_v2("0 0 0 4 0 implicit 0.5 0.5 0 0 0 0\n", ":9: texture 4 not in the header");
	expect_bad_v2("0 0 0 2 0 fetch 1 1 0\n", ":9: a fetch request on texture 2, a cube texture");
	expect_bad_v2("0 0 0 3 0 gather 0.5 0.5 0 0 0.5\n", ":9: a gather request on texture 3, a 3d texture");
	expect_bad_v2("0 0 0 2 0 lod 0 0 1 0\n", ":9: direction (0, 0, 0) on cube map 2");
	expect_bad_v2("0 0 0 0 0 gather 0.5 0.5 0 4\n", ":9: gather component 4");
	expect_bad_v2("0 0 0 0 0 frob 0.5 0.5\n", ":9: bad record");
	expect_bad_v2("0 0 0 0 0 implicit 0.5 0.5 0 0 0\n", ":9: bad dtdy (an implicit record on a 2d texture");
	expect_bad_v2("0 0 0 0 0 implicit 0.5 0.5 0 0 0 0 9\n", ":9: bad record: more fields");
	expect_bad_v2("0 0 0 3 0 implicit 0.5 0.5 0 0 0 0 nan 0 0\n", ":9: r is not finite");
	expect_bad_v2("0 0 5 0 0 implicit 0.5 0.5 0 0 0 0\n", ":9: frame 5 not below");
	/* headers */
	static const char *const hdrs[][2] = {
		{ "texture 0 format=rgba8_srgb size=8x8x2 type=cube source=c\n", "a cube map has 6 square faces" },
		{ "texture 0 format=rgba8_srgb size=8x8x2 source=c\n", "a 2d texture has depth 1" },
		{ "texture 0 format=rgba8_srgb size=8x8 type=sphere source=c\n", "bad type \"sphere\"" },
		{ "texture 0 format=rgba8_srgb size=8 source=c\n", "bad size \"8\"" },
		{ "texture 0 size=8x8 source=c\n", "needs format=, size= and source=" },
		{ "texture 0 format=rgba8_srgb size=8x8 colour=red source=c\n", "unknown or bad item \"colour=red\"" },
		{ "texture 0 format=rgba8_srgb size=8x8 source=c\nsamplers 33\n", "samplers: bad count" },
	};
	for (size_t i = 0; i < sizeof(hdrs) / sizeof(hdrs[0]); i++) {
		char t[1024], msg[600] = "";
		snprintf(t, sizeof(t), "TMUSIM-TRACE 2\nscreen 4 4\n%srecords\n", hdrs[i][0]);
		struct trace_header h;
		struct trace_record r[2];
		CHECK(read_all(t, strlen(t), &h, r, 2, msg, sizeof(msg)) == SIZE_MAX);
		if (!CHECK_CONTAINS(msg, hdrs[i][1]))
			fprintf(stderr, "  wanted \"%s\"\n", hdrs[i][1]);
	}
	/* binary: a truncated record, trailing bytes, a bad kind byte */
	struct trace_header h;
	v2_header(&h);
	struct trace_record r = { .x = 1, .y = 1, .texture = 1, .kind = 0, .s = 0.5f, .layer = 1 };
	size_t len;
	char *bin = write_trace(&h, true, &r, 1, &len);
	char msg[600];
	struct trace_record got[2];
	CHECK(read_all(bin, len - 3, &h, got, 2, msg, sizeof(msg)) == SIZE_MAX);
	CHECK_CONTAINS(msg, "truncated record 0 of 1");
	char *more = malloc(len + 4);
	memcpy(more, bin, len);
	memset(more + len, 0, 4);
	CHECK(read_all(more, len + 4, &h, got, 2, msg, sizeof(msg)) == SIZE_MAX);
	CHECK_CONTAINS(msg, "trailing bytes");
	more[len - 4 * 7 - 16 + 12] = 9;   /* the kind byte of the one record */
	CHECK(read_all(more, len, &h, got, 2, msg, sizeof(msg)) == SIZE_MAX);
	CHECK_CONTAINS(msg, "unknown request kind 9");
	/* a version 1 writer refuses what needs version 2 */
	struct trace_header h1;
	trace_header_init(&h1);
	h1.version = 1;
	h1.width = h1.height = 4;
	h1.n_textures = 1;
	snprintf(h1.tex[0].format, sizeof(h1.tex[0].format), "rgba8_srgb");
	snprintf(h1.tex[0].source, sizeof(h1.tex[0].source), "checker");
	struct trace_record lod = { .x = 1, .y = 1, .kind = 2, .lod = 1 };
	FILE *f = tmpfile();
	struct trace_writer *w = trace_writer_open(f, false, &h1, msg, sizeof(msg));
	CHECK(w && trace_writer_put(w, &lod, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "a lod request needs trace format version 2");
	if (w)
		trace_writer_close(w, msg, sizeof(msg));
	fclose(f);
	free(bin);
	free(more);
}

/* Replays of a v1 trace and of its v2 conversion give the same outputs;
 * a material trace replays to the run's image and counters. */
TEST(trace_v1_replays_identically_and_material_traces_replay)
{
	const char *dir = test_tmpdir("trace_v1v2");
	char v1[1100], v2[1100], o1[1100], o2[1100], p1[1200], p2[1200];
	snprintf(v1, sizeof(v1), "%s/one.trace", dir);
	snprintf(v2, sizeof(v2), "%s/two.tmt", dir);
	snprintf(o1, sizeof(o1), "%s/o1", dir);
	snprintf(o2, sizeof(o2), "%s/o2", dir);
	/* a version 1 trace of the plane, written as tmusim 0.x did */
	struct trace_header h;
	trace_header_init(&h);
	h.version = 1;
	h.width = 64;
	h.height = 48;
	h.n_textures = 1;
	snprintf(h.tex[0].format, sizeof(h.tex[0].format), "rgba8_srgb");
	h.tex[0].width = h.tex[0].height = 512;
	snprintf(h.tex[0].source, sizeof(h.tex[0].source), "checker:16");
	trace_header_add_set(&h, "sampler.filter=aniso8");
	struct sim_config cfg;
	sim_config_default(&cfg);
	cfg.scene.width = 64;
	cfg.scene.height = 48;
	struct trace_scene_stream st;
	trace_scene_stream_start(&st, &cfg.scene, &cfg.raster, 512, 512);
	FILE *f = fopen(v1, "wb");
	char msg[300];
	struct trace_writer *w = trace_writer_open(f, false, &h, msg, sizeof(msg));
	struct trace_record rec;
	while (w && trace_scene_stream_next(&st, &rec))
		CHECK(trace_writer_put(w, &rec, msg, sizeof(msg)) == 0);
	CHECK(w && trace_writer_close(w, msg, sizeof(msg)) == 0);
	fclose(f);
	size_t len;
	char *t = test_read_file(v1, &len);
	CHECK(t && strncmp(t, "TMUSIM-TRACE 1\n", 15) == 0);
	free(t);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "convert", v1, v2, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "info", v2, NULL), 0);
	CHECK_CONTAINS(out, "binary trace, version 2");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", v1, "--quiet", "--out", o1, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", v2, "--quiet", "--out", o2, NULL), 0);
	static const char *const files[] = { "image.png", "workload.png", "misses.png", "reference.png" };
	for (int i = 0; i < 4; i++) {
		snprintf(p1, sizeof(p1), "%s/%s", o1, files[i]);
		snprintf(p2, sizeof(p2), "%s/%s", o2, files[i]);
		CHECK(test_same_file(p1, p2));
	}
	/* a material trace: gen, then replay = run */
	char m[1100], om[1100], or[1100];
	snprintf(m, sizeof(m), "%s/mat.tmt", dir);
	snprintf(om, sizeof(om), "%s/om", dir);
	snprintf(or, sizeof(or), "%s/or", dir);
	const char *common[] = { "--width", "48", "--height", "32", "--set", "scene.material=true",
				 "--set", "texture1.source=noise:5", "--set", "texture1.size=64",
				 "--set", "sampler1.filter=trilinear", NULL };
	const char *argv[32];
	int n = 0;
	argv[n++] = "trace";
	argv[n++] = "gen";
	for (int i = 0; common[i]; i++)
		argv[n++] = common[i];
	argv[n++] = "-o";
	argv[n++] = m;
	CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, argv), 0);
	n = 0;
	argv[n++] = "run";
	for (int i = 0; common[i]; i++)
		argv[n++] = common[i];
	argv[n++] = "--quiet";
	argv[n++] = "--out";
	argv[n++] = or;
	CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, argv), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", m, "--quiet", "--out", om, NULL), 0);
	snprintf(p1, sizeof(p1), "%s/image.png", om);
	snprintf(p2, sizeof(p2), "%s/image.png", or);
	CHECK(test_same_file(p1, p2));
	/* the records name a texture the replay does not bind */
	CHECK(test_cli(out, sizeof(out), err, sizeof(err), "replay", m, "--quiet", "--out", om,
		       "--set", "texture1.source=", NULL) != 0);
	CHECK_CONTAINS(err, "the header binds 2 textures but the run 1");
}

/* Bad bindings, types and sampler state: one line naming the key, non-zero exit. */
TEST(bindings_and_types_bad_input_is_a_clear_error)
{
	static const char *const cases[][3] = {
		{ "texture2.source=checker", NULL, "texture2.source: bound, but texture1.source is empty" },
		{ "scene.name=sky", NULL, "scene.name: sky samples cube maps" },
		{ "texture.type=3d", "texture.size=16", "me does not sample 3D textures" },
		{ "texture.type=cube", "texture.source=textures/brick.pgm", "texture.type: a cube texture comes from a DDS file or a procedural source" },
		{ "texture.layers=0", NULL, "texture.layers: bad value" },
		{ "sampler1.filter=nope", NULL, "sampler1.filter: unknown filter" },
		{ "sampler.border=1,2,3", NULL, "sampler.border: bad value (got \"1,2,3\", expected four finite numbers" },
		{ "sampler.border=nan,0,0,0", NULL, "sampler.border: bad value" },
		{ "sampler.min_lod=5", "sampler.max_lod=1", "sampler.max_lod: out of range" },
		{ "texture.type=cube", "texture.size=32", "a cube map (texture 0) is sampled by the sky scene only" },
		{ "texture1.source=checker", "texture1.type=sphere", "texture1.type: bad value" },
		{ "scene.material_bindings=33", NULL, "scene.material_bindings: bad value" },
		{ "out.contact_crop=12", NULL, "out.contact_crop: bad value" },
	};
	const char *dir = test_tmpdir("bindings_bad");
	char o[1100];
	snprintf(o, sizeof(o), "%s/o", dir);
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		const char *argv[12];
		int n = 0;
		argv[n++] = "run";
		argv[n++] = "--quiet";
		argv[n++] = "--width";
		argv[n++] = "16";
		argv[n++] = "--height";
		argv[n++] = "16";
		argv[n++] = "--out";
		argv[n++] = o;
		for (int k = 0; k < 2 && cases[i][k]; k++) {
			argv[n++] = "--set";
			argv[n++] = cases[i][k];
		}
		CHECK(test_cli_args(out, sizeof(out), err, sizeof(err), n, argv) != 0);
		if (!CHECK_CONTAINS(err, cases[i][2]))
			fprintf(stderr, "  case %zu\n", i);
		CHECK(strchr(err, '\n') == err + strlen(err) - 1);   /* one line */
		char rep[1200];
		snprintf(rep, sizeof(rep), "%s/report.txt", o);
		CHECK(!test_file_exists(rep));   /* nothing written */
	}
}

/* The sky scene through a cube map: seamless and per-face clamped differ
 * only near the face edges; both conserve; a 3D texture under trilinear
 * and an array in a material run. */
TEST(sky_cube_array_and_3d_runs_conserve)
{
	char msg[600];
	static const char *const sets[][6] = {
		{ "scene.name=sky", "texture.type=cube", "texture.size=32", "sampler.filter=trilinear", NULL },
		{ "scene.name=sky", "texture.type=cube", "texture.size=32", "sampler.filter=trilinear",
		  "sampler.cube_seamless=false", NULL },
		{ "texture.type=3d", "texture.layers=8", "texture.size=32", "sampler.filter=trilinear", NULL },
		{ "scene.material=true", "texture1.source=noise:4", "texture1.type=array", "texture1.layers=3",
		  "texture1.size=64", NULL },
	};
	uint8_t *img[2] = { NULL, NULL };
	size_t np = 0;
	for (size_t c = 0; c < sizeof(sets) / sizeof(sets[0]); c++) {
		struct sim_config cfg;
		sim_config_default(&cfg);
		cfg.scene.width = 64;
		cfg.scene.height = 48;
		for (int k = 0; k < 6 && sets[c][k]; k++)
			CHECK(sim_config_set_assignment(&cfg, sets[c][k], "test", msg, sizeof(msg)) == 0);
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		struct sim_result *res = calloc(1, sizeof(*res));
		if (!CHECK(tex && res) || !CHECK(sim_run(&cfg, NULL, tex, res, msg, sizeof(msg)) == 0)) {
			fprintf(stderr, "  case %zu: %s\n", c, msg);
			tmu_texture_destroy(tex);
			free(res);
			continue;
		}
		const struct tmu_stats *t = &res->tmu;
		CHECK_EQ(t->taps, 4 * t->bilinear_ops + t->point_ops);
		CHECK_EQ(t->requests, res->covered_pixels * (c == 3 ? 2 : 1));
		CHECK(sim_result_check(res, msg, sizeof(msg)) == 0);
		if (c < 2) {
			np = (size_t)res->width * res->height * 3;
			img[c] = malloc(np);
			memcpy(img[c], res->image, np);
			CHECK_EQ(res->covered_pixels, 64 * 48);   /* the sky covers every pixel */
		}
		sim_result_free(res);
		free(res);
		tmu_texture_destroy(tex);
	}
	if (img[0] && img[1]) {
		size_t diff = 0;
		for (size_t i = 0; i < np; i++)
			diff += img[0][i] != img[1][i];
		CHECK(diff > 0 && diff < np / 4);   /* the seams only */
	}
	free(img[0]);
	free(img[1]);
}

/* The review's cases: a material of three textures in timed mode on two
 * units is the same image as on one (a pixel's requests stay one group);
 * samplerN.lod_formula holds with filter = run; a sampler only records
 * name is in the header; the > 16 band is the hi_aniso subset at e = 16 and
 * for a footprint of no size; a texture line's size takes no trailing junk. */
TEST(review_fixes_groups_samplers_bands_sizes)
{
	char msg[600];
	static const char *const common[] = { "scene.material=true", "texture1.source=noise:2",
					      "texture2.source=grid:8", "sampler.filter=trilinear",
					      "timing.mode=timed", NULL };
	struct sim_result *r[2] = { NULL, NULL };
	for (int k = 0; k < 2; k++) {
		struct sim_config cfg;
		sim_config_default(&cfg);
		cfg.scene.width = 64;
		cfg.scene.height = 48;
		for (int i = 0; common[i]; i++)
			CHECK(sim_config_set_assignment(&cfg, common[i], "test", msg, sizeof(msg)) == 0);
		cfg.memory.n_tmus = k ? 2 : 1;
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		r[k] = calloc(1, sizeof(*r[k]));
		if (!CHECK(tex && r[k] && sim_run(&cfg, NULL, tex, r[k], msg, sizeof(msg)) == 0))
			fprintf(stderr, "  %s\n", msg);
		tmu_texture_destroy(tex);
	}
	if (r[0] && r[1] && r[0]->image && r[1]->image) {
		CHECK_EQ(r[0]->covered_pixels, r[1]->covered_pixels);
		CHECK(memcmp(r[0]->image, r[1]->image, (size_t)64 * 48 * 3) == 0);
		CHECK(memcmp(r[0]->work, r[1]->work, (size_t)64 * 48 * sizeof(uint32_t)) == 0);
	}
	for (int k = 0; k < 2; k++) {
		if (r[k])
			sim_result_free(r[k]);
		free(r[k]);
	}
	/* samplerN.lod_formula with filter = run */
	struct sim_config cfg;
	sim_config_default(&cfg);
	CHECK(sim_config_set(&cfg, "sampler1.lod_formula", "maxcomp", "test", msg, sizeof(msg)) == 0);
	struct tmu_sampler_config sres;
	sim_config_sampler(&cfg, 1, &cfg.sampler, &sres);
	CHECK(sres.lod_formula != cfg.sampler.lod_formula);
	/* a sampler set but named by no texture is echoed */
	sim_config_default(&cfg);
	CHECK(sim_config_set(&cfg, "sampler2.filter", "nearest", "test", msg, sizeof(msg)) == 0);
	char *text = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);
	sim_config_write_ini(&cfg, f);
	fclose(f);
	CHECK_CONTAINS(text, "[sampler2]\nfilter = nearest\n");
	CHECK(strstr(text, "[sampler3]") == NULL);
	free(text);
	/* bands and hi_aniso agree at e = 16 and for a zero footprint */
	const char *dir = test_tmpdir("review_bands");
	char tr[1100], o[1100];
	snprintf(tr, sizeof(tr), "%s/b.trace", dir);
	snprintf(o, sizeof(o), "%s/o", dir);
	static const char t[] = "TMUSIM-TRACE 2\nscreen 4 1\ntexture 0 format=rgba8_srgb size=64x64 source=checker:8\nrecords\n"
				"0 0 0 0 0 implicit 0.25 0.5 0 0 0 0\n"
				"1 0 0 0 0 implicit 0.25 0.5 0.25 0 0 0.015625\n"
				"2 0 0 0 0 implicit 0.25 0.5 0.5 0 0 0.015625\n"
				"3 0 0 0 0 implicit 0.25 0.5 0.01 0 0 0.01\n";
	CHECK(test_write_file(tr, t, sizeof(t) - 1));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", o, NULL), 0);
	char rep[1200];
	snprintf(rep, sizeof(rep), "%s/report.txt", o);
	char *rt = test_read_file(rep, &len);
	if (CHECK(rt != NULL)) {
		CHECK_CONTAINS(rt, "hi_aniso_pixels = 1\n");   /* e = 32 only */
		CHECK_CONTAINS(rt, "e16_inf_pixels = 1\n");
		CHECK_CONTAINS(rt, "e8_16_pixels = 1\n");      /* e = 16 */
		CHECK_CONTAINS(rt, "e1_8_pixels = 2\n");       /* e = 1 and no footprint */
	}
	free(rt);
	/* a size with trailing junk */
	static const char bad[] = "TMUSIM-TRACE 2\nscreen 4 1\ntexture 0 format=rgba8_srgb size=64x64junk source=checker:8\nrecords\n";
	struct trace_header h;
	char m2[600];
	struct trace_reader *rd = trace_reader_open_mem(bad, sizeof(bad) - 1, "bad", &h, m2, sizeof(m2));
	CHECK(rd == NULL);
	CHECK_CONTAINS(m2, "bad size \"64x64junk\"");
	trace_reader_close(rd);
}
