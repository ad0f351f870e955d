/*
 * px-pattern - write a raster stream of a deterministic test pattern
 * (formulas in px-pattern(1)), for testing pipelines and encoders.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "raster.h"
#include "stream.h"

static const char usage[] =
	"px-pattern -x W -y H [-n FRAMES] [-k ramp|checker|solid] [-c R G B] [-a ALPHA] [-s SIZE]";

enum { K_RAMP, K_CHECKER, K_SOLID };

struct cmdline {
	int w, h, frames, kind, size;
	double col[3], alpha;
};

static double num(const char *opt, const char *s)
{
	double v;
	if (!s)
		px_die(PX_EXIT_INPUT, "%s needs a value\nusage: %s", opt, usage);
	if (!px_parse_double(s, &v))
		px_die(PX_EXIT_INPUT, "%s: bad number '%s'", opt, s);
	return v;
}

static int whole(const char *opt, const char *s, long lo, long hi)
{
	long v;
	if (!s)
		px_die(PX_EXIT_INPUT, "%s needs a value\nusage: %s", opt, usage);
	if (!px_parse_int(s, lo, hi, &v))
		px_die(PX_EXIT_INPUT, "%s: '%s' is not a whole number from %ld to %ld", opt, s, lo, hi);
	return (int)v;
}

static void parse(int argc, char **argv, struct cmdline *c)
{
	memset(c, 0, sizeof *c);
	c->frames = 1;
	c->size = 8;
	c->col[0] = c->col[1] = c->col[2] = 1;
	c->alpha = 1;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (px_cli_common(a, usage))
			continue;
		if (!strcmp(a, "-x"))
			c->w = whole(a, v, 1, PX_MAX_DIM), i++;
		else if (!strcmp(a, "-y"))
			c->h = whole(a, v, 1, PX_MAX_DIM), i++;
		else if (!strcmp(a, "-n"))
			c->frames = whole(a, v, 1, 1000000), i++;
		else if (!strcmp(a, "-s"))
			c->size = whole(a, v, 1, PX_MAX_DIM), i++;
		else if (!strcmp(a, "-a"))
			c->alpha = num(a, v), i++;
		else if (!strcmp(a, "-c")) {
			if (i + 3 >= argc)
				px_die(PX_EXIT_INPUT, "-c needs three values R G B");
			for (int k = 0; k < 3; k++)
				c->col[k] = num(a, argv[i + 1 + k]);
			i += 3;
		} else if (!strcmp(a, "-k")) {
			if (!v)
				px_die(PX_EXIT_INPUT, "-k needs a value\nusage: %s", usage);
			if (!strcmp(v, "ramp"))
				c->kind = K_RAMP;
			else if (!strcmp(v, "checker"))
				c->kind = K_CHECKER;
			else if (!strcmp(v, "solid"))
				c->kind = K_SOLID;
			else
				px_die(PX_EXIT_INPUT, "-k: unknown pattern '%s' (ramp, checker or solid)", v);
			i++;
		} else
			px_die(PX_EXIT_INPUT, "unknown argument '%s'\nusage: %s", a, usage);
	}
	if (!c->w || !c->h)
		px_die(PX_EXIT_INPUT, "-x and -y are required\nusage: %s", usage);
	if ((unsigned long long)c->w * (unsigned long long)c->h > PX_MAX_PIXELS)
		px_die(PX_EXIT_INPUT, "%dx%d is more than %u pixels", c->w, c->h, PX_MAX_PIXELS);
}

/* Fill r with frame f (1-based) of the pattern; see px-pattern(1). */
static void fill(const struct cmdline *c, int f, px_raster *r)
{
	float *R = px_raster_plane(r, "R"), *G = px_raster_plane(r, "G"), *B = px_raster_plane(r, "B");
	float *A = px_raster_plane(r, "A"), *Z = px_raster_plane(r, "Z");
	for (int y = 0; y < c->h; y++)
		for (int x = 0; x < c->w; x++) {
			size_t i = (size_t)y * (size_t)c->w + (size_t)x;
			double v[3];
			if (c->kind == K_RAMP) {
				v[0] = (x + 0.5) / c->w;
				v[1] = (y + 0.5) / c->h;
				v[2] = (double)f / (c->frames + 1);
			} else if (c->kind == K_CHECKER) {
				int on = (x / c->size + y / c->size + f - 1) % 2 == 0;
				v[0] = v[1] = v[2] = on;
			} else
				v[0] = v[1] = v[2] = 1;
			/* colour is premultiplied by coverage (px-stream(5)) */
			R[i] = (float)(c->col[0] * v[0] * c->alpha);
			G[i] = (float)(c->col[1] * v[1] * c->alpha);
			B[i] = (float)(c->col[2] * v[2] * c->alpha);
			A[i] = (float)c->alpha;
			Z[i] = (float)(1 + x);
		}
}

int main(int argc, char **argv)
{
	struct cmdline c;
	px_error err = { 0 };
	px_cli_init(argc, argv, "px-pattern");
	parse(argc, argv, &c);
	px_raster *r = px_raster_new(c.w, c.h, "R G B A Z", &err);
	if (!r)
		px_die_err(&err);
	px_writer *w = px_writer_open(stdout, "stdout", NULL, px_cmdline(), &err);
	if (!w)
		px_die_err(&err);
	for (int f = 1; f <= c.frames; f++) {
		fill(&c, f, r);
		if (!px_write_frame_begin(w, f, &err) || !px_raster_write(w, r, &err) || !px_write_frame_end(w, &err))
			px_die_err(&err);
	}
	if (!px_writer_finish(w, &err))
		px_die_err(&err);
	px_writer_free(w);
	px_raster_free(r);
	px_finish_stdout();
	return 0;
}
