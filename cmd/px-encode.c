/*
 * px-encode - raster stream to image files: IRIS RGB, PNG or PPM series
 * (NAME.NNNNN.ext, serial = frame - 1), or one multi-image PPM stream on
 * standard output for netpbm tools.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "frameimage.h"
#include "image.h"
#include "raster.h"
#include "stream.h"

static const char usage[] =
	"px-encode [-rgb NAME] [-png NAME] [-ppm NAME|-] [-16] [-alpha] [-g GAMMA] [-q] [-v] [STREAM]";

#define MAX_OUT 16

struct output {
	int fmt;            /* PX_IMG_RGB, PX_IMG_PNG, PX_IMG_PPM */
	const char *name;   /* series name, or "-" for the PPM stream on stdout */
};

struct cmdline {
	struct output out[MAX_OUT];
	int nout;
	int wide, alpha, quiet, verbose;
	double gamma;
	const char *input;
};

static void parse(int argc, char **argv, struct cmdline *c)
{
	memset(c, 0, sizeof *c);
	c->gamma = 1;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (px_cli_common(a, usage))
			continue;
		int fmt = !strcmp(a, "-rgb") ? PX_IMG_RGB : !strcmp(a, "-png") ? PX_IMG_PNG
		          : !strcmp(a, "-ppm") ? PX_IMG_PPM : 0;
		if (fmt) {
			if (!v || !*v)
				px_die(PX_EXIT_INPUT, "%s needs a series NAME\nusage: %s", a, usage);
			if (!strcmp(v, "-") && fmt != PX_IMG_PPM)
				px_die(PX_EXIT_INPUT, "%s -: only -ppm can write to standard output", a);
			if (c->nout == MAX_OUT)
				px_die(PX_EXIT_INPUT, "more than %d outputs", MAX_OUT);
			c->out[c->nout].fmt = fmt;
			c->out[c->nout++].name = v;
			i++;
		} else if (!strcmp(a, "-16"))
			c->wide = 1;
		else if (!strcmp(a, "-alpha"))
			c->alpha = 1;
		else if (!strcmp(a, "-q"))
			c->quiet = 1;
		else if (!strcmp(a, "-v"))
			c->verbose = 1;
		else if (!strcmp(a, "-g")) {
			if (!v || !px_parse_double(v, &c->gamma) || !(c->gamma > 0))
				px_die(PX_EXIT_INPUT, "-g: gamma must be a number above 0, not '%s'", v ? v : "");
			i++;
		} else if (a[0] == '-' && a[1])
			px_die(PX_EXIT_INPUT, "unknown option '%s'\nusage: %s", a, usage);
		else if (c->input)
			px_die(PX_EXIT_INPUT, "more than one input ('%s' and '%s')", c->input, a);
		else
			c->input = a;
	}
	if (!c->nout)
		px_die(PX_EXIT_INPUT, "no output: give -rgb NAME, -png NAME or -ppm NAME (or -ppm - for stdout)");
	int tostdout = 0;
	for (int i = 0; i < c->nout; i++)
		tostdout += !strcmp(c->out[i].name, "-");
	if (tostdout > 1)
		px_die(PX_EXIT_INPUT, "-ppm - is given twice");
	if (tostdout && isatty(STDOUT_FILENO))
		px_die(PX_EXIT_INPUT,
		       "refusing to write images to a terminal; redirect -ppm - to a file or pipe it into a netpbm tool");
}

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* Write frame fr's raster r to every output; exits on failure. */
static void encode(const struct cmdline *c, int frame, const px_raster *r)
{
	px_error err = { 0 };
	px_image rgb = { 0 }, full = { 0 };
	px_frameimage_opts o8 = { 255, 0, c->gamma };
	px_frameimage_opts of = { c->wide ? 65535 : 255, c->alpha, c->gamma };
	for (int i = 0; i < c->nout; i++) {
		const struct output *out = &c->out[i];
		int isppm = out->fmt == PX_IMG_PPM;
		px_image *img = isppm ? &rgb : &full;
		if (!img->px && !px_frame_to_image(r, isppm ? &o8 : &of, img, &err)) {
			px_warn("frame %d: %s", frame, err.msg);
			exit(err.status);
		}
		int ok;
		if (!strcmp(out->name, "-")) {
			ok = px_pnm_write(stdout, "stdout", img, 0, &err);
			if (ok && fflush(stdout) != 0) {
				px_seterr(&err, px_errno_status(errno), "stdout: write error: %s", strerror(errno));
				ok = 0;
			}
		} else {
			char path[4096];
			int n = snprintf(path, sizeof path, "%s.%05d.%s", out->name, frame - 1,
			                 px_image_format_ext(out->fmt));
			if (n < 0 || (size_t)n >= sizeof path)
				px_die(PX_EXIT_INPUT, "%s: series name too long", out->name);
			ok = px_image_write(path, out->fmt, img, NULL, &err);
		}
		if (!ok)
			px_die_err(&err);
	}
	px_image_free(&rgb);
	px_image_free(&full);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	px_error err = { 0 };
	px_cli_init(argc, argv, "px-encode");
	parse(argc, argv, &c);
	px_image_cleanup_on_signals();
	px_reader *rd = px_reader_open(c.input, &err);
	if (!rd)
		px_die_err(&err);
	int progress = !c.quiet && isatty(STDERR_FILENO);
	double t0 = now();
	px_frame fr;
	px_frame_init(&fr);
	int k, frames = 0;
	while ((k = px_read_frame(rd, &fr, &err)) == 1) {
		px_raster *r;
		int got = px_raster_take(&fr, &r, &err);
		if (got < 0)
			px_die_err(&err);
		if (got == 0)
			px_die(PX_EXIT_INPUT, "%s: frame %d has no raster: put px-raster before px-encode",
			       px_reader_name(rd), fr.frame);
		encode(&c, fr.frame, r);
		px_raster_free(r);
		frames++;
		if (progress)
			fprintf(stderr, "\rpx-encode: frame %d (%d done, %.1f s)", fr.frame, frames, now() - t0);
	}
	if (k < 0)
		px_die_err(&err);
	if (progress)
		fputc('\n', stderr);
	if (c.verbose)
		px_warn("%d frame%s in %.3f s", frames, frames == 1 ? "" : "s", now() - t0);
	px_frame_free(&fr);
	px_reader_close(rd);
	px_finish_stdout();
	return 0;
}
