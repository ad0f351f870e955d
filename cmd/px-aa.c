/*
 * px-aa - antialias a raster stream: reduce supersampled rasters, then
 * filter the whole frame (-a) or only its edges (-ae). See px-aa(1).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "filter.h"
#include "raster.h"
#include "stream.h"

static const char usage[] = "px-aa [-a [FILTER] | -ae [FILTER]] [-r box|gauss] [-q] [-v] [FILE]";

enum { AA_NONE, AA_ALL, AA_EDGES };

struct cmdline {
	int mode;             /* AA_* */
	const char *filter;   /* filter file, NULL: the default gaussian */
	int reduce;           /* PX_REDUCE_* */
	int quiet, verbose;
	const char *input;    /* NULL: stdin */
};

static void parse_cmdline(int argc, char **argv, struct cmdline *c)
{
	memset(c, 0, sizeof *c);
	c->reduce = PX_REDUCE_BOX;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (px_cli_common(a, usage))
			continue;
		if (!strcmp(a, "-a") || !strcmp(a, "-ae")) {
			if (c->mode != AA_NONE)
				px_die(PX_EXIT_INPUT, "give one of -a and -ae, once\nusage: %s", usage);
			c->mode = strcmp(a, "-a") ? AA_EDGES : AA_ALL;
			/* the filter is optional: taken only when it cannot be an option */
			if (i + 1 < argc && argv[i + 1][0] != '-')
				c->filter = argv[++i];
		} else if (!strcmp(a, "-r")) {
			const char *v = i + 1 < argc ? argv[++i] : NULL;
			if (v && !strcmp(v, "box"))
				c->reduce = PX_REDUCE_BOX;
			else if (v && !strcmp(v, "gauss"))
				c->reduce = PX_REDUCE_GAUSS;
			else
				px_die(PX_EXIT_INPUT, "-r needs box or gauss, not '%s'\nusage: %s", v ? v : "", usage);
		} else if (!strcmp(a, "-q")) {
			c->quiet = 1;
		} else if (!strcmp(a, "-v")) {
			c->verbose = 1;
		} else if (a[0] == '-' && a[1]) {
			px_die(PX_EXIT_INPUT, "unknown option '%s'\nusage: %s", a, usage);
		} else if (c->input) {
			px_die(PX_EXIT_INPUT, "one input at most ('%s' and '%s')\nusage: %s", c->input, a, usage);
		} else {
			c->input = a;
		}
	}
	if (c->quiet)
		c->verbose = 0;
}

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* One frame's raster: reduce a supersampled one, then filter. Output is
 * the new raster (the old one freed) or NULL with err. */
static px_raster *process(const struct cmdline *c, const px_filter *f, px_raster *ras, int frame,
                          px_error *err)
{
	double t0 = now_ms();
	int samples = ras->samples;
	if (samples > 1) {
		px_raster *red = px_raster_reduce(ras, c->reduce, err);
		px_raster_free(ras);
		if (!(ras = red))
			return NULL;
	}
	size_t count = 0;
	if (c->mode != AA_NONE && !px_filter_raster(ras, f, c->mode == AA_EDGES, 0, &count, err)) {
		px_raster_free(ras);
		return NULL;
	}
	if (c->verbose) {
		char what[96] = "";
		if (c->mode == AA_EDGES)
			snprintf(what, sizeof what, ", %zu of %zu pixels filtered", count, (size_t)ras->w * ras->h);
		else if (c->mode == AA_ALL)
			snprintf(what, sizeof what, ", %dx%d filter", f->n, f->n);
		fprintf(stderr, "%s: frame %d: %dx%d%s%s, %.2f ms\n", px_prog, frame, ras->w, ras->h,
		        samples > 1 ? (c->reduce == PX_REDUCE_BOX ? ", box-reduced" : ", gauss-reduced") : "",
		        what, now_ms() - t0);
	}
	return ras;
}

static void write_records(px_writer *w, const px_record *rec, int n, px_error *err)
{
	for (int i = 0; i < n; i++)
		if (!px_write_record(w, rec[i].type, rec[i].data, rec[i].len, err))
			px_die_err(err);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	px_error err = { 0 };
	px_filter *f = calloc(1, sizeof *f);
	px_cli_init(argc, argv, "px-aa");
	parse_cmdline(argc, argv, &c);
	if (!f)
		px_die(PX_EXIT_IO, "out of memory");
	px_filter_gauss7(f);
	if (c.filter && !px_filter_load(c.filter, f, &err))
		px_die_err(&err);
	px_reader *r = px_reader_open(c.input, &err);
	if (!r)
		px_die_err(&err);
	px_writer *w = NULL;
	px_frame fr;
	px_frame_init(&fr);
	int k, progress = !c.quiet && !c.verbose && isatty(2);
	/* the writer opens after the first frame succeeds: no output on early errors */
	while ((k = px_read_frame(r, &fr, &err)) != 0) {
		px_raster *ras;
		if (k < 0)
			px_die_err(&err);
		int t = px_raster_take(&fr, &ras, &err);
		if (t < 0)
			px_die_err(&err);
		if (t == 0)
			px_die(PX_EXIT_INPUT, "%s: frame %d has no raster: put px-raster before px-aa",
			       px_reader_name(r), fr.frame);
		if (!(ras = process(&c, f, ras, fr.frame, &err)))
			px_die_err(&err);
		if (!w)
			w = px_cli_stdout(px_reader_header(r));
		if (!px_raster_write_frame(w, &fr, fr.n, ras, &err))
			px_die_err(&err);
		px_raster_free(ras);
		if (progress)
			fprintf(stderr, "\r%s: frame %d", px_prog, fr.frame);
	}
	if (progress && w)
		fputc('\n', stderr);
	if (!w)
		w = px_cli_stdout(px_reader_header(r));
	write_records(w, fr.pre, fr.npre, &err);
	if (!px_writer_finish(w, &err))
		px_die_err(&err);
	px_writer_free(w);
	px_frame_free(&fr);
	px_reader_close(r);
	free(f);
	px_finish_stdout();
	return 0;
}
