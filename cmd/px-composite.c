/* px-composite - combine raster streams frame by frame: depth merge,
 * over, and a background canvas (px-composite(1)). */
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "composite.h"

static const char usage[] =
	"px-composite [-z | -over] [-bg IMAGE [-tile]] [-q] [-v] INPUT...\n"
	"  -z         depth merge: per pixel the nearest input wins\n"
	"  -over      first over second over third ... (premultiplied alpha)\n"
	"  -bg IMAGE  background canvas under the result (PNG, PPM/PAM, SGI RGB)\n"
	"  -tile      repeat the canvas from the top-left instead of scaling it\n"
	"  -q, -v     quiet; timing statistics\n"
	"INPUT is a raster stream file or - for stdin (at most once); with -bg and\n"
	"no INPUT, stdin is read";

struct cmdline {
	int op;             /* PX_COMP_Z, PX_COMP_OVER or none */
	const char *bg;     /* canvas image or NULL */
	int tile, quiet, verbose;
	int n;              /* inputs */
	const char **in;
};

static void parse(int argc, char **argv, struct cmdline *c)
{
	memset(c, 0, sizeof *c);
	c->in = calloc((size_t)argc + 1, sizeof *c->in);
	if (!c->in)
		px_die(PX_EXIT_IO, "out of memory");
	int z = 0, over = 0, stdins = 0;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (px_cli_common(a, usage))
			continue;
		if (!strcmp(a, "-z"))
			z = 1;
		else if (!strcmp(a, "-over"))
			over = 1;
		else if (!strcmp(a, "-tile"))
			c->tile = 1;
		else if (!strcmp(a, "-q"))
			c->quiet = 1;
		else if (!strcmp(a, "-v"))
			c->verbose = 1;
		else if (!strcmp(a, "-bg")) {
			if (++i >= argc)
				px_die(PX_EXIT_INPUT, "-bg needs an image file name");
			c->bg = argv[i];
		} else if (a[0] == '-' && a[1])
			px_die(PX_EXIT_INPUT, "unknown option '%s' (px-composite -h lists them)", a);
		else
			c->in[c->n++] = a;
	}
	if (c->n == 0 && c->bg)
		c->in[c->n++] = "-";
	for (int i = 0; i < c->n; i++)
		stdins += !strcmp(c->in[i], "-");
	if (c->bg && !strcmp(c->bg, "-"))
		stdins++;
	if (stdins > 1)
		px_die(PX_EXIT_INPUT, "standard input (-) can be read only once; name the other inputs as files");
	if (z && over)
		px_die(PX_EXIT_INPUT, "-z and -over exclude each other; give one");
	if (c->tile && !c->bg)
		px_die(PX_EXIT_INPUT, "-tile needs -bg IMAGE");
	if (c->n == 0)
		px_die(PX_EXIT_INPUT, "no inputs: give two or more raster streams, or -bg IMAGE and one");
	if (c->n == 1 && !c->bg)
		px_die(PX_EXIT_INPUT, "only one input: give two or more raster streams to combine, or -bg IMAGE");
	if (c->n >= 2 && !z && !over)
		px_die(PX_EXIT_INPUT, "%d inputs need -z (depth merge) or -over", c->n);
	c->op = c->n < 2 ? PX_COMP_NONE : z ? PX_COMP_Z : PX_COMP_OVER;
}

/* The output header: each input's lines nested under "input N: NAME". */
static void make_header(const px_cinput *in, int n, px_header *h)
{
	px_header_init(h);
	for (int i = 0; i < n; i++) {
		char line[PX_MAX_HEADER_LINE];
		snprintf(line, sizeof line, "input %d: %s", i + 1, in[i].name);
		/* one line stays free for px-composite's own command line */
		if (!px_header_add(h, line) || !px_header_add_nested(h, px_reader_header(in[i].r)) ||
		    h->n >= PX_MAX_HEADER_LINES)
			px_die(PX_EXIT_INPUT, "the inputs' headers add up to more than the %d lines a stream may have",
			       PX_MAX_HEADER_LINES - 1);
	}
}

/* Take the raster of every input's current frame into rs[]; at gets the
 * record index of input 1's raster. Dies on a missing or bad raster. */
static void take_rasters(px_cinput *in, int n, px_raster **rs, int *at)
{
	px_error err;
	*at = 0;
	for (int k = 0; k < in[0].cur.n; k++)
		if (in[0].cur.rec[k].type == PX_REC_RASTER) {
			*at = k;
			break;
		}
	for (int i = 0; i < n; i++) {
		int k = px_raster_take(&in[i].cur, &rs[i], &err);
		if (k < 0)
			px_die(err.status, "input %d (%s): %s", i + 1, in[i].name, err.msg);
		if (k == 0)
			px_die(PX_EXIT_INPUT, "frame %d: input %d (%s) holds no raster", in[i].cur.frame, i + 1,
			       in[i].name);
	}
}

/* Combine the rasters of one frame into rs[0], then lay the canvas (its
 * fitted copy cached in *fit for the frame size) under the result. */
static void combine(const struct cmdline *c, const px_cinput *in, px_raster **rs,
                    const px_raster *canvas, px_raster **fit)
{
	px_error err;
	const char **names = malloc((size_t)c->n * sizeof *names);
	if (!names)
		px_die(PX_EXIT_IO, "out of memory");
	for (int i = 0; i < c->n; i++)
		names[i] = in[i].name;
	if (!px_composite_check(rs, names, c->n, c->op, in[0].cur.frame, &err))
		px_die_err(&err);
	free(names);
	for (int i = 1; i < c->n; i++) {
		if (c->op == PX_COMP_Z)
			px_composite_z(rs[0], rs[i]);
		else
			px_composite_over(rs[0], rs[i]);
	}
	if (!canvas)
		return;
	px_raster *r = rs[0], *f = *fit;
	if (!f || f->w != r->w || f->h != r->h || f->samples != r->samples) {
		px_raster_free(f);
		f = *fit = px_canvas_fit(canvas, r->w, r->h, r->samples, c->tile, &err);
		if (!f)
			px_die_err(&err);
	}
	if (!px_composite_canvas(r, f, &err))
		px_die_err(&err);
}

/* The background image, read once, as a premultiplied R G B A canvas. */
static px_raster *load_canvas(const char *path)
{
	px_image img;
	px_error err;
	if (!px_image_read(path, &img, &err))
		px_die_err(&err);
	px_raster *canvas = px_canvas_from_image(&img, &err);
	px_image_free(&img);
	if (!canvas)
		px_die_err(&err);
	return canvas;
}

/* Input 1's records after its last frame, then the end of the stream. */
static void finish(px_writer *w, const px_frame *rest)
{
	px_error err;
	for (int k = 0; k < rest->npre; k++)
		if (!px_write_record(w, rest->pre[k].type, rest->pre[k].data, rest->pre[k].len, &err))
			px_die_err(&err);
	if (!px_writer_finish(w, &err))
		px_die_err(&err);
}

int main(int argc, char **argv)
{
	struct cmdline c;
	px_error err;
	px_cli_init(argc, argv, "px-composite");
	parse(argc, argv, &c);

	px_raster *canvas = c.bg ? load_canvas(c.bg) : NULL, *fit = NULL;
	px_cinput *in = calloc((size_t)c.n, sizeof *in);
	px_raster **rs = calloc((size_t)c.n, sizeof *rs);
	if (!in || !rs)
		px_die(PX_EXIT_IO, "out of memory");
	for (int i = 0; i < c.n; i++) {
		if (!px_cinput_open(&in[i], c.in[i], &err))
			px_die_err(&err);
	}
	px_header hdr;
	make_header(in, c.n, &hdr);
	if (isatty(STDOUT_FILENO) && !px_writer_open(stdout, "stdout", &hdr, px_cmdline(), &err))
		px_die_err(&err);
	if (!px_cinput_agree(in, c.n, &err))
		px_die_err(&err);

	px_writer *w = NULL;
	int frames = 0, progress = !c.quiet && isatty(STDERR_FILENO);
	clock_t t0 = clock();
	/* each frame is written only once every input has shown what follows it */
	while (in[0].next) {
		int at;
		for (int i = 0; i < c.n; i++)
			if (!px_cinput_read(&in[i], &err))
				px_die_err(&err);
		if (!px_cinput_agree(in, c.n, &err))
			px_die_err(&err);
		take_rasters(in, c.n, rs, &at);
		combine(&c, in, rs, canvas, &fit);
		if (!w)
			w = px_cli_stdout(&hdr);
		if (!px_raster_write_frame(w, &in[0].cur, at, rs[0], &err))
			px_die_err(&err);
		for (int i = 0; i < c.n; i++) {
			px_raster_free(rs[i]);
			rs[i] = NULL;
		}
		frames++;
		if (progress)
			fprintf(stderr, "\rpx-composite: frame %d", in[0].last);
	}
	if (progress && frames)
		fputc('\n', stderr);
	if (!w)
		w = px_cli_stdout(&hdr);
	finish(w, &in[0].nxt);
	if (c.verbose)
		px_warn("%d frames from %d inputs in %.2f s CPU", frames, c.n,
		        (double)(clock() - t0) / CLOCKS_PER_SEC);
	px_writer_free(w);
	for (int i = 0; i < c.n; i++)
		px_cinput_close(&in[i]);
	px_raster_free(canvas);
	px_raster_free(fit);
	px_header_free(&hdr);
	free(in), free(rs), free(c.in);
	px_finish_stdout();
	return 0;
}
