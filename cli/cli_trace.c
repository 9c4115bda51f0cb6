/* cli_trace.c — tmusim trace gen | info | convert | import, and a replay's
 * base configuration from a trace header. */
#include "cli_trace.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli_output.h"
#include "cli_progress.h"
#include "sim_run.h"
#include "tmu_footprint.h"
#include "trace_csv.h"
#include "trace_file.h"
#include "trace_scene.h"

static void trace_usage(FILE *f)
{
	fprintf(f,
		"usage: tmusim trace SUBCOMMAND\n"
		"  gen [run options] -o FILE     the requests of a scene (all frames, the raster\n"
		"                                order) as a trace; FILE.tmt binary, else text\n"
		"  info FILE                     records, frames, coverage, anisotropy histogram\n"
		"  convert IN OUT                text <-> binary (by OUT's name), lossless\n"
		"  import --csv FILE -o OUT [--screen WxH] [run options]\n"
		"                                a CSV dump with a header naming the columns\n"
		"                                x, y, s, t, dsdx, dtdx, dsdy, dtdy (any order;\n"
		"                                optional frame, texture; others ignored)\n"
		"example: tmusim trace gen --set scene.frames=4 -o plane.tmt\n"
		"docs/trace-format.md describes the formats.\n");
}

/* Takes "-o FILE" (and --csv, --screen for import) out of argv. */
struct trace_flags {
	const char *out, *csv, *screen;
};

static int take_flags(int argc, char **argv, char **args, int *nargs, struct trace_flags *f,
		      FILE *err)
{
	*nargs = 0;
	for (int i = 0; i < argc && *nargs < 255; i++) {
		const char **slot = NULL;
		if (i >= 3 && (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0))
			slot = &f->out;
		else if (i >= 3 && strcmp(argv[i], "--csv") == 0)
			slot = &f->csv;
		else if (i >= 3 && strcmp(argv[i], "--screen") == 0)
			slot = &f->screen;
		if (!slot) {
			/* drop the subcommand: options start at index 2 */
			if (i != 2)
				args[(*nargs)++] = argv[i];
			continue;
		}
		if (i + 1 >= argc) {
			fprintf(err, "tmusim trace: %s needs a value\n", argv[i]);
			return EXIT_USAGE;
		}
		*slot = argv[++i];
	}
	return 0;
}

/* The format key that reproduces a loaded texture: its compression, auto
 * for a DDS file (which carries its own), else the texel format. */
static const char *format_key(const struct sim_texture_config *tc, const struct tmu_texture *tex)
{
	size_t sl = strlen(tc->source);
	if (sl >= 4 && (strcmp(tc->source + sl - 4, ".dds") == 0 ||
			strcmp(tc->source + sl - 4, ".DDS") == 0))
		return "auto";
	if (tex->compression != TMU_COMPRESSION_NONE)
		return tmu_compression_names[tex->compression];
	return tmu_format_name(tex->format);
}

/* The header of a trace made from cfg with its bound textures tex[]:
 * screen, frames, the texture table, the sampler count, and the sampler
 * keys (binding 0's and those of the sampler bindings in use) as `set`
 * lines (format version 2). */
static int make_header(const struct sim_config *cfg, struct tmu_texture *const *tex,
		       struct trace_header *h, FILE *err)
{
	trace_header_init(h);
	h->width = cfg->scene.width;
	h->height = cfg->scene.height;
	h->frames = cfg->scene.frames;
	h->n_textures = sim_config_n_textures(cfg);
	h->n_samplers = 1;
	for (unsigned b = 0; b < h->n_textures; b++) {
		const struct sim_texture_config *tc = sim_config_texture(cfg, b);
		struct trace_texture *t = &h->tex[b];
		snprintf(t->format, sizeof(t->format), "%s", format_key(tc, tex[b]));
		t->width = tex[b]->width;
		t->height = tex[b]->height;
		t->depth = tex[b]->depth;
		t->type = (int)tex[b]->type;
		t->levels = tc->levels;
		snprintf(t->layout, sizeof(t->layout), "%s", tc->layout ? mem_layout_kind_name((enum mem_layout_kind)(tc->layout - 1)) : "default");
		if (strlen(tc->source) >= sizeof(t->source) || strpbrk(tc->source, "\n\r")) {
			fprintf(err, "tmusim trace: texture %u's source: cannot go in a trace header\n", b);
			return EXIT_USAGE;
		}
		strcpy(t->source, tc->source);
		if (tc->sampler + 1 > h->n_samplers)
			h->n_samplers = tc->sampler + 1;
	}
	for (size_t i = 0; i < sim_config_key_count(); i++) {
		const char *k = sim_config_key_name(i);
		bool want = sim_config_key_is_sampler(i) ||
			    (sim_config_key_binding(i) && k[0] == 's' && sim_config_key_in_use(cfg, i));
		if (!want)
			continue;
		char val[SIM_PATH_MAX + 8], line[SIM_PATH_MAX + 160];
		sim_config_key_format(cfg, i, val, sizeof(val));
		snprintf(line, sizeof(line), "%s=%s", k, val);
		if (trace_header_add_set(h, line) < 0) {
			fprintf(err, "tmusim trace: too many header settings\n");
			return EXIT_RUNTIME;
		}
	}
	return 0;
}

/* Opens a trace to read; prints the reason and returns NULL on failure. */
static struct trace_reader *open_in(const char *path, struct trace_header *h, FILE *err)
{
	char msg[1400];
	struct trace_reader *r = trace_reader_open(path, h, msg, sizeof(msg));
	if (!r)
		fprintf(err, "tmusim: %s\n", msg);
	return r;
}

/* Opens OUT (temporary name) and a writer in the form its name asks for. */
static struct trace_writer *open_out(const char *path, struct cli_output *o,
				     const struct trace_header *h, FILE *err)
{
	char msg[1400];
	if (trace_path_is_binary(path) && cli_output_is_stream(path)) {
		/* the binary header's record count is patched at the end */
		fprintf(err, "tmusim trace: %s: a binary trace needs a seekable file (its header's "
			"record count is written last); stream a text trace instead (a name not "
			"ending in .tmt)\n", path);
		return NULL;
	}
	if (cli_output_open(o, path, msg, sizeof(msg)) < 0) {
		fprintf(err, "tmusim trace: %s\n", msg);
		return NULL;
	}
	struct trace_writer *w = trace_writer_open(o->f, trace_path_is_binary(path), h, msg, sizeof(msg));
	if (!w) {
		fprintf(err, "tmusim trace: %s: %s\n", path, msg);
		cli_output_abort(o);
	}
	return w;
}

static int close_out(struct trace_writer *w, struct cli_output *o, bool ok, FILE *err)
{
	char msg[1400];
	int rc = trace_writer_close(w, msg, sizeof(msg));
	if (!ok || rc < 0) {
		if (ok)   /* else the failure is reported already */
			fprintf(err, "tmusim trace: %s: %s\n", o->path, msg);
		cli_output_abort(o);
		return EXIT_RUNTIME;
	}
	if (cli_output_commit(o, msg, sizeof(msg)) < 0) {
		fprintf(err, "tmusim trace: %s\n", msg);
		return EXIT_RUNTIME;
	}
	return 0;
}

/* One record from a source: 1 a record, 0 the end, -1 an error (in msg, or
 * already reported with msg left empty). */
typedef int (*record_source)(void *ctx, struct trace_record *rec, char *msg, size_t cap);

/* Every record of a source into w, polling for an interrupt; *n counts the
 * records written.  false with the reason in msg (empty when the source
 * reported it itself). */
static bool pump(struct trace_writer *w, record_source next, void *ctx, uint64_t *n, char *msg,
		 size_t cap, struct cli_progress *prog)
{
	struct trace_record rec;
	int g;
	msg[0] = 0;
	*n = 0;
	while ((g = next(ctx, &rec, msg, cap)) > 0) {
		if (trace_writer_put(w, &rec, msg, cap) < 0)
			return false;
		if ((++*n & 4095) == 0) {
			if (cli_interrupted()) {
				snprintf(msg, cap, "interrupted");
				return false;
			}
			if (prog && (*n & 65535) == 0)
				cli_progress_cb(&prog->slot[0], *n);
		}
	}
	if (prog)
		cli_progress_end(prog);
	return g == 0;
}

static int scene_source(void *ctx, struct trace_record *rec, char *msg, size_t cap)
{
	(void)msg;
	(void)cap;
	return sim_requests_next(ctx, rec) ? 1 : 0;
}

static int reader_source(void *ctx, struct trace_record *rec, char *msg, size_t cap)
{
	return trace_reader_next(ctx, rec, msg, cap);
}

/* run-style options, then the textures they bind (gen and import write
 * them into the header). Returns 0 or an exit code (message printed). */
static int options_and_texture(int nargs, char **args, struct sim_config *cfg, int *quiet,
			       struct tmu_texture **tex, FILE *err)
{
	int rc = cli_parse_options(nargs, args, NULL, cfg, quiet, err);
	if (rc)
		return rc;
	char msg[1400];
	if (sim_textures_load(cfg, tex, msg, sizeof(msg)) < 0) {
		fprintf(err, "tmusim: %s\n", msg);
		return EXIT_USAGE;
	}
	return 0;
}

static int cmd_gen(int argc, char **argv, FILE *out, FILE *err)
{
	char *args[256];
	int nargs, quiet = 0;
	struct trace_flags fl = { 0 };
	int rc = take_flags(argc, argv, args, &nargs, &fl, err);
	if (rc)
		return rc;
	if (!fl.out) {
		fprintf(err, "tmusim trace gen: needs -o FILE\n");
		return EXIT_USAGE;
	}
	struct sim_config cfg;
	struct tmu_texture *tex[SIM_MAX_BINDINGS] = { NULL };
	if ((rc = options_and_texture(nargs, args, &cfg, &quiet, tex, err)) != 0)
		return rc;
	char msg[1400];
	struct trace_header h;
	rc = make_header(&cfg, tex, &h, err);
	struct cli_output o;
	struct trace_writer *w = rc ? NULL : open_out(fl.out, &o, &h, err);
	if (!w) {
		sim_textures_free(tex);
		return rc ? rc : EXIT_USAGE;
	}
	uint64_t gen_total = 0;
	/* a big export is said before it is written: frame 0's covered pixels
	 * (the scene evaluated once) x frames x the bindings sampled, 40 B a 2D
	 * record, 52 B a cube or 3D one in binary, about 2.5 times as text */
	if (!quiet) {
		unsigned nb = cfg.scene.material ? sim_config_n_textures(&cfg) : 1;
		if (cfg.scene.material && cfg.scene.material_bindings && cfg.scene.material_bindings < nb)
			nb = cfg.scene.material_bindings;
		double per_px = 0;
		for (unsigned b = 0; b < nb; b++)
			per_px += tex[b]->type == TMU_TEX_CUBE || tex[b]->type == TMU_TEX_3D ? 52.0 : 40.0;
		if (!trace_path_is_binary(fl.out))
			per_px *= 2.5;
		uint64_t covered = 0;
		struct trace_record r0;
		for (uint32_t y = 0; y < cfg.scene.height; y++)
			for (uint32_t x = 0; x < cfg.scene.width; x++)
				covered += trace_scene_eval(&cfg.scene, tex[0]->width, tex[0]->height, x, y, &r0);
		gen_total = covered * cfg.scene.frames * nb;
		double mb = (double)covered * cfg.scene.frames * per_px / 1e6;
		if (mb > 100.0)
			fprintf(err, "tmusim trace gen: %s: about %.0f MB (%llu pixels x %u frames x %u texture%s); fewer frames or a smaller screen make it smaller\n",
				fl.out, mb, (unsigned long long)covered, cfg.scene.frames, nb, nb == 1 ? "" : "s");
	}
	struct sim_requests rq;
	sim_requests_start(&rq, &cfg, (const struct tmu_texture *const *)tex);
	uint64_t n;
	struct cli_progress prog;
	cli_progress_init(&prog, err, "trace gen", "records", gen_total, false);
	bool ok = pump(w, scene_source, &rq, &n, msg, sizeof(msg), quiet ? NULL : &prog);
	if (!ok)
		fprintf(err, "tmusim trace gen: %s: %s\n", fl.out, msg);
	sim_textures_free(tex);
	rc = close_out(w, &o, ok, err);
	if (!rc && !quiet)
		fprintf(out, "wrote %s: %llu record%s, %u frame%s, screen %ux%u (%s)\n", fl.out,
			(unsigned long long)n, n == 1 ? "" : "s", h.frames, h.frames == 1 ? "" : "s",
			h.width, h.height,
			trace_path_is_binary(fl.out) ? "binary" : "text");
	return rc;
}

static int cmd_convert(int argc, char **argv, FILE *out, FILE *err)
{
	if (argc != 5) {
		fprintf(err, "tmusim trace convert: needs IN and OUT\n");
		return EXIT_USAGE;
	}
	char msg[1400];
	struct trace_header h;
	struct trace_reader *r = open_in(argv[3], &h, err);
	if (!r)
		return EXIT_USAGE;
	h.version = TRACE_FILE_VERSION;   /* a version 1 trace is upgraded: the same records */
	struct cli_output o;
	struct trace_writer *w = open_out(argv[4], &o, &h, err);
	if (!w) {
		trace_reader_close(r);
		return EXIT_USAGE;
	}
	uint64_t n;
	struct cli_progress prog;
	cli_progress_init(&prog, err, "trace convert", "records", h.binary ? h.n_records : 0, false);
	bool ok = pump(w, reader_source, r, &n, msg, sizeof(msg), &prog);
	if (!ok)
		fprintf(err, "tmusim: %s\n", msg);
	trace_reader_close(r);
	int rc = close_out(w, &o, ok, err);
	if (!rc)
		fprintf(out, "wrote %s: %llu record%s (%s)\n", argv[4], (unsigned long long)n,
			n == 1 ? "" : "s",
			trace_path_is_binary(argv[4]) ? "binary" : "text");
	return rc ? rc : 0;
}

static int cmd_info(int argc, char **argv, FILE *out, FILE *err)
{
	if (argc != 4) {
		fprintf(err, "tmusim trace info: needs FILE\n");
		return EXIT_USAGE;
	}
	char msg[1400];
	struct trace_header h;
	struct trace_reader *r = open_in(argv[3], &h, err);
	if (!r)
		return EXIT_USAGE;
	size_t np = (size_t)h.width * h.height;
	uint8_t *seen = calloc((np + 7) / 8, 1);
	uint64_t *per_frame = calloc(h.frames, sizeof(*per_frame));
	if (!seen || !per_frame) {
		fprintf(err, "tmusim: out of memory\n");
		free(seen);
		free(per_frame);
		trace_reader_close(r);
		return EXIT_RUNTIME;
	}
	/* eccentricity bins: [1,2) [2,4) ... [64,inf) */
	uint64_t bins[8] = { 0 }, covered = 0, kinds[5] = { 0 };
	struct trace_record rec;
	int g;
	while ((g = trace_reader_next(r, &rec, msg, sizeof(msg))) > 0) {
		size_t i = (size_t)rec.y * h.width + rec.x;
		if (!(seen[i / 8] & (1u << (i % 8)))) {
			seen[i / 8] |= (uint8_t)(1u << (i % 8));
			covered++;
		}
		per_frame[rec.frame]++;
		kinds[rec.kind < 5 ? rec.kind : 0]++;
		if (rec.kind > 1) {
			bins[0]++;   /* no footprint: counted as isotropic */
			continue;
		}
		struct tmu_footprint fp;
		const struct trace_texture *t = &h.tex[rec.texture];
		tmu_footprint_from_derivs(rec.dsdx, rec.dtdx, rec.dsdy, rec.dtdy, t->width, t->height, &fp);
		double e = fp.r_minor > 0 ? fp.r_major / fp.r_minor : INFINITY;
		int b = 0;
		while (b < 7 && e >= (double)(2u << b))
			b++;
		bins[b]++;
	}
	uint64_t n = trace_reader_count(r);
	trace_reader_close(r);
	int rc = 0;
	if (g < 0) {
		fprintf(err, "tmusim: %s\n", msg);
		rc = EXIT_USAGE;
	} else {
		fprintf(out, "%s: %s trace, version %u\n", argv[3], h.binary ? "binary" : "text", h.version);
		fprintf(out, "screen %ux%u, %u frame%s, %u texture%s\n", h.width, h.height, h.frames,
			h.frames == 1 ? "" : "s", h.n_textures, h.n_textures == 1 ? "" : "s");
		for (uint32_t i = 0; i < h.n_textures; i++)
			fprintf(out, "  texture %u: %s %s %ux%u%s%.0u %s\n", i,
				trace_tex_type_names[h.tex[i].type], h.tex[i].format, h.tex[i].width,
				h.tex[i].height, h.tex[i].depth > 1 ? "x" : "",
				h.tex[i].depth > 1 ? h.tex[i].depth : 0, h.tex[i].source);
		if (h.version >= 2)
			fprintf(out, "  samplers %u\n", h.n_samplers);
		for (uint32_t i = 0; i < h.n_sets; i++)
			fprintf(out, "  set %s\n", h.sets[i]);
		fprintf(out, "records %llu; pixels covered %llu of %zu (%.2f%%)\n", (unsigned long long)n,
			(unsigned long long)covered, np, np ? 100.0 * covered / np : 0.0);
		uint32_t shown = h.frames < 16 ? h.frames : 16;
		fprintf(out, "request kinds:");
		for (int k = 0; k < 5; k++)
			fprintf(out, " %s %llu", trace_kind_names[k], (unsigned long long)kinds[k]);
		fprintf(out, "\n");
		fprintf(out, "records per frame:");
		for (uint32_t f = 0; f < shown; f++)
			fprintf(out, " %llu", (unsigned long long)per_frame[f]);
		fprintf(out, "%s\n", shown < h.frames ? " ..." : "");
		fprintf(out, "anisotropy (R_major / R_minor of the footprints in level-0 texels; requests without derivatives in 1-2):\n");
		static const char *const labels[8] = { "1-2", "2-4", "4-8", "8-16", "16-32", "32-64",
						       "64-128", ">=128" };
		for (int b = 0; b < 8; b++)
			fprintf(out, "  %-7s %10llu  %6.2f%%\n", labels[b], (unsigned long long)bins[b],
				n ? 100.0 * bins[b] / n : 0.0);
	}
	free(seen);
	free(per_frame);
	return rc;
}

/* --- CSV import ------------------------------------------------------- */

/* a CSV reader as a record source: its reasons carry the file and line */
static int csv_source_next(void *ctx, struct trace_record *rec, char *msg, size_t cap)
{
	return trace_csv_next(ctx, rec, msg, cap);
}

static int cmd_import(int argc, char **argv, FILE *out, FILE *err)
{
	char *args[256];
	int nargs, quiet = 0;
	struct trace_flags fl = { 0 };
	int rc = take_flags(argc, argv, args, &nargs, &fl, err);
	if (rc)
		return rc;
	if (!fl.csv || !fl.out) {
		fprintf(err, "tmusim trace import: needs --csv FILE and -o OUT\n");
		return EXIT_USAGE;
	}
	uint32_t sw = 0, sh = 0;
	if (fl.screen) {
		char tail;
		if (sscanf(fl.screen, "%ux%u%c", &sw, &sh, &tail) != 2 || sw < 1 || sh < 1 ||
		    sw > TRACE_MAX_SCREEN || sh > TRACE_MAX_SCREEN) {
			fprintf(err, "tmusim trace import: --screen: bad size (got \"%.40s\", expected WxH, 1..%u)\n",
				fl.screen, TRACE_MAX_SCREEN);
			return EXIT_USAGE;
		}
	}
	/* the screen and frames come from the rows (or --screen): a run option
	 * that sets them would be overwritten silently */
	for (int i = 0; i < nargs; i++) {
		const char *a = args[i], *v = i + 1 < nargs ? args[i + 1] : "";
		bool sets = !strncmp(a, "--width", 7) || !strncmp(a, "--height", 8) ||
			    !strncmp(a, "--frames", 8);
		if (!strcmp(a, "--set") || !strncmp(a, "--set=", 6)) {
			const char *kv = a[5] == '=' ? a + 6 : v;
			sets = !strncmp(kv, "scene.width", 11) || !strncmp(kv, "scene.height", 12) ||
			       !strncmp(kv, "scene.frames", 12);
		}
		if (sets) {
			fprintf(err, "tmusim trace import: %s: the screen and frames come from the CSV's "
				"rows (give --screen WxH for the screen)\n", !strncmp(a, "--set", 5) ?
				(a[5] == '=' ? a + 6 : v) : a);
			return EXIT_USAGE;
		}
	}
	struct sim_config cfg;
	struct tmu_texture *tex[SIM_MAX_BINDINGS] = { NULL };
	if ((rc = options_and_texture(nargs, args, &cfg, &quiet, tex, err)) != 0)
		return rc;
	char msg[1400];
	FILE *cf = fopen(fl.csv, "rb");
	if (!cf) {
		fprintf(err, "tmusim: %s: cannot open (%s)\n", fl.csv, strerror(errno));
		sim_textures_free(tex);
		return EXIT_USAGE;
	}
	/* pass 1: check every row; the screen and frame count */
	struct trace_record rec;
	uint32_t mx = 0, my = 0, mf = 0;
	uint64_t rows = 0;
	struct trace_csv *c = trace_csv_open(cf, fl.csv, msg, sizeof(msg));
	int g = c ? 0 : -1;
	while (c && (g = trace_csv_next(c, &rec, msg, sizeof(msg))) > 0) {
		mx = rec.x > mx ? rec.x : mx;
		my = rec.y > my ? rec.y : my;
		mf = rec.frame > mf ? rec.frame : mf;
		if (rec.texture >= sim_config_n_textures(&cfg)) {
			snprintf(msg, sizeof(msg), "%s:%llu: texture %u, but the options bind %u (texture1.source, ...)",
				 fl.csv, (unsigned long long)trace_csv_line(c), rec.texture,
				 sim_config_n_textures(&cfg));
			g = -1;
			break;
		}
		rows++;
	}
	trace_csv_close(c);
	if (g < 0) {
		fprintf(err, "tmusim: %s\n", msg);
		fclose(cf);
		sim_textures_free(tex);
		return EXIT_USAGE;
	}
	if (!fl.screen) {
		sw = mx + 1;
		sh = my + 1;
		if (sw > TRACE_MAX_SCREEN || sh > TRACE_MAX_SCREEN || !rows) {
			fprintf(err, "tmusim: %s: %s (give --screen WxH)\n", fl.csv,
				rows ? "pixels beyond a 16384x16384 screen" : "no rows");
			fclose(cf);
			sim_textures_free(tex);
			return EXIT_USAGE;
		}
	}
	cfg.scene.width = sw;
	cfg.scene.height = sh;
	cfg.scene.frames = mf + 1;
	struct trace_header h;
	rc = make_header(&cfg, tex, &h, err);
	/* a CSV row may name any sampler binding */
	h.n_samplers = TRACE_MAX_SAMPLERS;
	sim_textures_free(tex);
	struct cli_output o;
	struct trace_writer *w = rc ? NULL : open_out(fl.out, &o, &h, err);
	if (!w) {
		fclose(cf);
		return rc ? rc : EXIT_USAGE;
	}
	/* pass 2: write */
	rewind(cf);
	c = trace_csv_open(cf, fl.csv, msg, sizeof(msg));
	bool ok = c != NULL;
	if (ok) {
		uint64_t n;
		struct cli_progress prog;
		cli_progress_init(&prog, err, "trace import", "records", rows, false);
		ok = pump(w, csv_source_next, c, &n, msg, sizeof(msg), quiet ? NULL : &prog);
	}
	if (!ok && msg[0]) {
		/* the reader's reasons name the file; the writer's need its line */
		if (strncmp(msg, fl.csv, strlen(fl.csv)) == 0)
			fprintf(err, "tmusim: %s\n", msg);
		else
			fprintf(err, "tmusim: %s:%llu: %s\n", fl.csv,
				(unsigned long long)(c ? trace_csv_line(c) : 0), msg);
	}
	trace_csv_close(c);
	fclose(cf);
	rc = close_out(w, &o, ok, err);
	if (!rc && !quiet)
		fprintf(out, "wrote %s: %llu record%s, %u frame%s, screen %ux%u\n", fl.out,
			(unsigned long long)rows, rows == 1 ? "" : "s", h.frames, h.frames == 1 ? "" : "s",
			sw, sh);
	return rc;
}

int cli_trace_main(int argc, char **argv, FILE *out, FILE *err)
{
	const char *sub = argc > 2 ? argv[2] : "";
	if (strcmp(sub, "gen") == 0)
		return cmd_gen(argc, argv, out, err);
	if (strcmp(sub, "info") == 0)
		return cmd_info(argc, argv, out, err);
	if (strcmp(sub, "convert") == 0)
		return cmd_convert(argc, argv, out, err);
	if (strcmp(sub, "import") == 0)
		return cmd_import(argc, argv, out, err);
	if (strcmp(sub, "help") == 0 || strcmp(sub, "--help") == 0 || strcmp(sub, "-h") == 0) {
		trace_usage(out);
		return 0;
	}
	trace_usage(err);
	return EXIT_USAGE;
}

int cli_trace_base_config(const char *path, struct sim_config *cfg, FILE *err)
{
	char msg[1400];
	struct trace_header h;
	struct trace_reader *r = open_in(path, &h, err);
	if (!r)
		return EXIT_USAGE;
	trace_reader_close(r);
	if (h.n_textures > SIM_MAX_BINDINGS) {
		fprintf(err, "tmusim: %s: %u textures (a run binds at most %d)\n", path, h.n_textures,
			SIM_MAX_BINDINGS);
		return EXIT_USAGE;
	}
	sim_config_default(cfg);
	cfg->scene.width = h.width;
	cfg->scene.height = h.height;
	cfg->scene.frames = h.frames;
	char where[1100];
	for (uint32_t b = 0; b < h.n_textures; b++) {
		const struct trace_texture *t = &h.tex[b];
		char key[64], num[40];
		snprintf(where, sizeof(where), "%s: header texture %u", path, b);
		snprintf(num, sizeof(num), "%u", t->levels);
		const char *sets[][2] = { { "source", t->source }, { "format", t->format },
					  { "type", trace_tex_type_names[t->type] },
					  { "levels", num }, { "layout", t->layout } };
		for (size_t k = 0; k < sizeof(sets) / sizeof(sets[0]); k++) {
			if (b)
				snprintf(key, sizeof(key), "texture%u.%s", b, sets[k][0]);
			else
				snprintf(key, sizeof(key), "texture.%s", sets[k][0]);
			if (sim_config_set(cfg, key, sets[k][1], where, msg, sizeof(msg)) < 0) {
				fprintf(err, "tmusim: %s\n", msg);
				return EXIT_USAGE;
			}
		}
		struct sim_texture_config *tc = b ? &cfg->textures[b - 1] : &cfg->texture;
		if (t->width == t->height && t->width <= TMU_MAX_DIM)
			tc->size = t->width;
		/* an array's layers or a 3D depth the run cannot bind is named
		 * here (not later as a mismatch with the run's default of 1) */
		if (t->type == TRACE_TEX_ARRAY || t->type == TRACE_TEX_3D) {
			if (b)
				snprintf(key, sizeof(key), "texture%u.layers", b);
			else
				snprintf(key, sizeof(key), "texture.layers");
			snprintf(num, sizeof(num), "%u", t->depth);
			if (sim_config_set(cfg, key, num, where, msg, sizeof(msg)) < 0) {
				fprintf(err, "tmusim: %s\n", msg);
				return EXIT_USAGE;
			}
		}
	}
	for (uint32_t i = 0; i < h.n_sets; i++) {
		snprintf(where, sizeof(where), "%s: header set", path);
		if (sim_config_set_assignment(cfg, h.sets[i], where, msg, sizeof(msg)) < 0) {
			fprintf(err, "tmusim: %s\n", msg);
			return EXIT_USAGE;
		}
	}
	return 0;
}
