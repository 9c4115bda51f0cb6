/* cli_colours.c — a replay's colour check against a capture (cli_colours.h). */
#include "cli_colours.h"

#include <math.h>
#include <string.h>

static void group_add(struct cli_colour_group *g, double se, double mx)
{
	g->n++;
	g->se += se;
	if (mx > g->max_abs)
		g->max_abs = mx;
	if (mx > 0.5 / 255.0)
		g->over_step++;
}

void cli_colours_add(void *ctx, uint64_t index, const struct trace_record *rec, const float rgba[4])
{
	struct cli_colour_check *c = ctx;
	double se = 0, mx = 0;
	for (int i = 0; i < 4; i++) {
		double d = (double)rgba[i] - (double)rec->rgba[i];
		se += d * d;
		if (fabs(d) > mx)
			mx = fabs(d);
	}
	group_add(&c->all, se, mx);
	if (rec->texture < SIM_MAX_BINDINGS)
		group_add(&c->tex[rec->texture], se, mx);
	if (rec->sampler < SIM_MAX_BINDINGS)
		group_add(&c->smp[rec->sampler], se, mx);
	if (rec->kind < TRACE_KIND_COUNT)
		group_add(&c->kind[rec->kind], se, mx);
	/* the worst samples, largest first; of equals the lower record number */
	unsigned pos = c->n_worst;
	while (pos > 0 && (c->worst[pos - 1].diff < mx ||
			   (c->worst[pos - 1].diff == mx && c->worst[pos - 1].index > index)))
		pos--;
	if (pos < CLI_COLOURS_WORST && mx > 0) {
		unsigned last = c->n_worst < CLI_COLOURS_WORST ? c->n_worst : CLI_COLOURS_WORST - 1;
		memmove(&c->worst[pos + 1], &c->worst[pos], sizeof(c->worst[0]) * (last - pos));
		struct cli_colour_sample *w = &c->worst[pos];
		w->index = index;
		w->rec = *rec;
		memcpy(w->got, rgba, sizeof(w->got));
		w->diff = mx;
		if (c->n_worst < CLI_COLOURS_WORST)
			c->n_worst++;
	}
	c->count++;
}

double cli_colours_psnr(const struct cli_colour_group *g)
{
	if (!g->n)
		return NAN;
	double mse = g->se / (4.0 * (double)g->n);
	return mse > 0 ? 10.0 * log10(1.0 / mse) : INFINITY;
}

static void group_line(FILE *f, const char *name, const struct cli_colour_group *g)
{
	double p = cli_colours_psnr(g);
	char ps[32];
	if (isinf(p))
		snprintf(ps, sizeof(ps), "exact");
	else
		snprintf(ps, sizeof(ps), "%.2f dB", p);
	fprintf(f, "  %-36s %10llu samples  PSNR %-10s  max |diff| %.3g  off by > 0.5/255: %llu (%.3f%%)\n",
		name, (unsigned long long)g->n, ps, g->max_abs, (unsigned long long)g->over_step,
		100.0 * (double)g->over_step / (double)g->n);
}

void cli_colours_report(FILE *f, const struct cli_colour_check *c, const char *const *labels)
{
	fprintf(f, "colour check: tmusim's colour of each request against the one the capture recorded (RGBA in 0..1)\n");
	if (!c->count) {
		fprintf(f, "  no samples\n");
		return;
	}
	group_line(f, "all", &c->all);
	char name[96];
	for (unsigned k = 0; k < TRACE_KIND_COUNT; k++)
		if (c->kind[k].n) {
			snprintf(name, sizeof(name), "kind %s", trace_kind_names[k]);
			group_line(f, name, &c->kind[k]);
		}
	for (unsigned t = 0; t < SIM_MAX_BINDINGS; t++)
		if (c->tex[t].n) {
			snprintf(name, sizeof(name), "texture %u", t);
			group_line(f, name, &c->tex[t]);
		}
	for (unsigned k = 0; k < SIM_MAX_BINDINGS; k++)
		if (c->smp[k].n) {
			snprintf(name, sizeof(name), "sampler %u (%.24s)", k, labels && labels[k] ? labels[k] : "?");
			group_line(f, name, &c->smp[k]);
		}
	if (c->n_worst)
		fprintf(f, "  worst samples (record: pixel frame texture sampler kind; s t [r] derivatives or lod; captured -> tmusim):\n");
	for (unsigned i = 0; i < c->n_worst; i++) {
		const struct cli_colour_sample *w = &c->worst[i];
		const struct trace_record *r = &w->rec;
		fprintf(f, "  %llu: (%u, %u) f%u t%u s%u %s; ", (unsigned long long)w->index, r->x, r->y,
			r->frame, r->texture, r->sampler, trace_kind_names[r->kind < TRACE_KIND_COUNT ? r->kind : 0]);
		if (r->kind == 3)
			fprintf(f, "texel (%d, %d) level %d layer %d", r->ix, r->iy, r->level, r->layer);
		else
			fprintf(f, "%.7g %.7g %.7g layer %d; d/dx %.5g %.5g d/dy %.5g %.5g lod %.4g",
				(double)r->s, (double)r->t, (double)r->r, r->layer, (double)r->dsdx,
				(double)r->dtdx, (double)r->dsdy, (double)r->dtdy, (double)r->lod);
		fprintf(f, "; %.4f %.4f %.4f %.4f -> %.4f %.4f %.4f %.4f (|diff| %.3g)\n",
			(double)r->rgba[0], (double)r->rgba[1], (double)r->rgba[2], (double)r->rgba[3],
			(double)w->got[0], (double)w->got[1], (double)w->got[2], (double)w->got[3], w->diff);
	}
}
