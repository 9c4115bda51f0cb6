/* cli_main.c — commands, argument parsing, help. */
#include "cli_main.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_config.h"
#include "cli_output.h"
#include "cli_png.h"
#include "cli_report.h"
#include "cli_sim.h"

#define EXIT_RUNTIME 1
#define EXIT_USAGE 2

struct shortcut {
	const char *flag;
	const char *key;
};

static const struct shortcut shortcuts[] = {
	{ "--scene", "scene.name" },     { "--texture", "texture.source" },
	{ "--filter", "sampler.filter" }, { "--width", "scene.width" },
	{ "--height", "scene.height" },  { "--out", "out.dir" },
	{ "--order", "raster.order" },
};
#define NSHORT (sizeof(shortcuts) / sizeof(shortcuts[0]))

static void usage(FILE *f)
{
	fprintf(f,
		"usage: tmusim COMMAND [options]\n"
		"\n"
		"commands:\n"
		"  run        render a scene through the texture unit model; write image.png,\n"
		"             report.txt and report.json into the output folder\n"
		"  keys       list every configuration key (--markdown for docs/config.md)\n"
		"  version    print the version\n"
		"  help       this text\n"
		"\n"
		"options (run):\n"
		"  --config FILE.ini      read keys from an INI file (repeatable; applied first)\n"
		"  --set SECTION.KEY=VAL  set one key (repeatable; applied in order)\n"
		"  --scene NAME           = --set scene.name=NAME (plane, plane45, tunnel, quad)\n"
		"  --texture SPEC         = --set texture.source=SPEC\n"
		"  --filter NAME          = --set sampler.filter=NAME\n"
		"  --width N, --height N  = --set scene.width=N / scene.height=N\n"
		"  --order ORDER          = --set raster.order=ORDER (scanline, tiled, tiled:N)\n"
		"  --out DIR              = --set out.dir=DIR (default out)\n"
		"  --quiet                no summary on stdout\n"
		"\n"
		"keys (section.key = default):\n");
	struct cli_config def;
	cli_config_default(&def);
	for (size_t i = 0; i < cli_config_key_count(); i++) {
		char val[CLI_PATH_MAX + 8];
		cli_config_key_format(&def, i, val, sizeof(val));
		fprintf(f, "  %-18s = %-12s %s\n", cli_config_key_name(i), val, cli_config_key_doc(i));
	}
}

static int cmd_keys(int argc, char **argv, FILE *out, FILE *err)
{
	int markdown = argc > 2 && strcmp(argv[2], "--markdown") == 0;
	if (argc > 2 && !markdown) {
		fprintf(err, "tmusim keys: unknown option '%s' (expected --markdown)\n", argv[2]);
		return EXIT_USAGE;
	}
	struct cli_config def;
	cli_config_default(&def);
	if (markdown)
		fprintf(out, "| key | type | default | meaning |\n|---|---|---|---|\n");
	for (size_t i = 0; i < cli_config_key_count(); i++) {
		char val[CLI_PATH_MAX + 8];
		cli_config_key_format(&def, i, val, sizeof(val));
		if (markdown)
			fprintf(out, "| `%s` | %s | `%s` | %s |\n", cli_config_key_name(i),
				cli_config_key_type(i), val, cli_config_key_doc(i));
		else
			fprintf(out, "%s = %s\n", cli_config_key_name(i), val);
	}
	return 0;
}

/* Flag value: "--flag VALUE" or "--flag=VALUE". Advances *i past it. */
static const char *flag_value(int argc, char **argv, int *i, const char *flag, FILE *err)
{
	size_t n = strlen(flag);
	if (argv[*i][n] == '=')
		return argv[*i] + n + 1;
	if (*i + 1 >= argc) {
		fprintf(err, "tmusim: %s needs a value\n", flag);
		return NULL;
	}
	return argv[++*i];
}

static int flag_is(const char *arg, const char *flag)
{
	size_t n = strlen(flag);
	return strncmp(arg, flag, n) == 0 && (arg[n] == '\0' || arg[n] == '=');
}

/* Parses run's options into cfg. Returns 0 or an exit code. */
static int parse_options(int argc, char **argv, struct cli_config *cfg, int *quiet, FILE *err)
{
	char msg[1400];
	cli_config_default(cfg);
	/* Pass 1: --config files, in order. */
	for (int i = 2; i < argc; i++) {
		if (flag_is(argv[i], "--config")) {
			const char *v = flag_value(argc, argv, &i, "--config", err);
			if (!v)
				return EXIT_USAGE;
			if (cli_config_load_ini(cfg, v, msg, sizeof(msg)) < 0) {
				fprintf(err, "tmusim: %s\n", msg);
				return EXIT_USAGE;
			}
		} else if (flag_is(argv[i], "--set")) {
			i += strchr(argv[i], '=') ? 0 : 1;
		} else {
			for (size_t k = 0; k < NSHORT; k++)
				if (flag_is(argv[i], shortcuts[k].flag) && !strchr(argv[i], '='))
					i++;
		}
	}
	/* Pass 2: everything else, in order. */
	for (int i = 2; i < argc; i++) {
		const char *a = argv[i];
		if (flag_is(a, "--config")) {
			if (!flag_value(argc, argv, &i, "--config", err))
				return EXIT_USAGE;
			continue;
		}
		if (strcmp(a, "--quiet") == 0) {
			*quiet = 1;
			continue;
		}
		if (flag_is(a, "--set")) {
			const char *v = flag_value(argc, argv, &i, "--set", err);
			if (!v)
				return EXIT_USAGE;
			if (cli_config_set_assignment(cfg, v, "--set", msg, sizeof(msg)) < 0) {
				fprintf(err, "tmusim: %s\n", msg);
				return EXIT_USAGE;
			}
			continue;
		}
		size_t k;
		for (k = 0; k < NSHORT; k++)
			if (flag_is(a, shortcuts[k].flag))
				break;
		if (k == NSHORT) {
			fprintf(err, "tmusim: unknown option '%s' (tmusim help lists the options)\n", a);
			return EXIT_USAGE;
		}
		const char *v = flag_value(argc, argv, &i, shortcuts[k].flag, err);
		if (!v)
			return EXIT_USAGE;
		if (cli_config_set(cfg, shortcuts[k].key, v, shortcuts[k].flag, msg, sizeof(msg)) < 0) {
			fprintf(err, "tmusim: %s\n", msg);
			return EXIT_USAGE;
		}
	}
	if (cli_config_check(cfg, msg, sizeof(msg)) < 0) {
		fprintf(err, "tmusim: %s\n", msg);
		return EXIT_USAGE;
	}
	return 0;
}

static double now_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int cmd_run(int argc, char **argv, FILE *out, FILE *err)
{
	struct cli_config cfg;
	int quiet = 0;
	int rc = parse_options(argc, argv, &cfg, &quiet, err);
	if (rc)
		return rc;
	char msg[1400], path[CLI_PATH_MAX + 64];
	double t0 = now_seconds();
	struct tmu_texture *tex = cli_texture_load(&cfg.texture, msg, sizeof(msg));
	if (!tex) {
		fprintf(err, "tmusim: %s\n", msg);
		return EXIT_USAGE;
	}
	/* The output folder must be usable before any work starts. */
	if (cli_output_make_dir(cfg.out.dir, msg, sizeof(msg)) < 0) {
		fprintf(err, "tmusim: out.dir: %s\n", msg);
		tmu_texture_destroy(tex);
		return EXIT_USAGE;
	}
	struct cli_sim_result *res = calloc(1, sizeof(*res));
	if (!res) {
		fprintf(err, "tmusim: out of memory\n");
		tmu_texture_destroy(tex);
		return EXIT_RUNTIME;
	}
	rc = EXIT_RUNTIME;
	if (cli_sim_run(&cfg, tex, res, msg, sizeof(msg)) < 0) {
		fprintf(err, "tmusim: %s\n", msg);
		goto out_free;
	}
	static const char *const files[] = { "image.png", "report.txt", "report.json" };
	for (int f = 0; f < 3; f++) {
		if (cli_output_join(path, sizeof(path), cfg.out.dir, files[f]) < 0) {
			fprintf(err, "tmusim: out.dir: path too long\n");
			goto out_free_image;
		}
		int w = f == 0 ? cli_png_write(path, res->image, res->width, res->height, 3, msg, sizeof(msg))
		      : f == 1 ? cli_report_write_txt(path, "run", &cfg, res, msg, sizeof(msg))
			       : cli_report_write_json(path, "run", &cfg, res, msg, sizeof(msg));
		if (w < 0) {
			fprintf(err, "tmusim: %s\n", msg);
			goto out_free_image;
		}
	}
	if (!quiet) {
		cli_report_summary(out, &cfg, res);
		fprintf(out, "  wrote %s/{image.png,report.txt,report.json} in %.2f s\n", cfg.out.dir,
			now_seconds() - t0);
	}
	rc = 0;
out_free_image:
	cli_sim_result_free(res);
out_free:
	free(res);
	tmu_texture_destroy(tex);
	return rc;
}

int cli_main(int argc, char **argv, FILE *out, FILE *err)
{
	if (argc < 2) {
		usage(err);
		return EXIT_USAGE;
	}
	const char *cmd = argv[1];
	if (strcmp(cmd, "run") == 0)
		return cmd_run(argc, argv, out, err);
	if (strcmp(cmd, "keys") == 0)
		return cmd_keys(argc, argv, out, err);
	if (strcmp(cmd, "version") == 0 || strcmp(cmd, "--version") == 0) {
		fprintf(out, "tmusim %s\n", TMUSIM_VERSION);
		return 0;
	}
	if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
		usage(out);
		return 0;
	}
	fprintf(err, "tmusim: unknown command '%s' (expected run, keys, version or help)\n", cmd);
	return EXIT_USAGE;
}
