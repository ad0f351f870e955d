/* y4m.c - YUV4MPEG2 writer (see y4m.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "y4m.h"

int px_y4m_parse_fps(const char *s, long *num, long *den)
{
	char *end;
	errno = 0;
	long n = strtol(s, &end, 10), d = 1;
	if (end == s || errno || n < 1 || n > 1000000)
		return 0;
	if (*end == '/' || *end == ':') {
		const char *t = end + 1;
		d = strtol(t, &end, 10);
		if (end == t || errno || d < 1 || d > 1000000)
			return 0;
	}
	if (*end)
		return 0;
	*num = n;
	*den = d;
	return 1;
}

void px_y4m_ycbcr(double r, double g, double b, double ycc[3])
{
	double y1 = 0.299 * r + 0.587 * g + 0.114 * b;
	ycc[0] = 16 + 219 * y1;
	ycc[1] = 128 + 224 * (b - y1) / 1.772;
	ycc[2] = 128 + 224 * (r - y1) / 1.402;
}

void px_y4m_open(px_y4m *y, FILE *f, const char *name, int chroma, long num, long den)
{
	memset(y, 0, sizeof *y);
	y->f = f;
	y->name = name;
	y->chroma = chroma;
	y->num = num;
	y->den = den;
}

static unsigned char code(double v)
{
	double q = floor(v + 0.5);
	return (unsigned char)(q < 0 ? 0 : q > 255 ? 255 : q);
}

int px_y4m_write(px_y4m *y, const px_image *img, px_error *err)
{
	if (y->frames == 0) {
		y->w = img->w;
		y->h = img->h;
	} else if (img->w != y->w || img->h != y->h) {
		px_seterr(err, PX_EXIT_INPUT,
		          "%s: frame %ld is %dx%d, but the YUV4MPEG2 stream is %dx%d (its first frame fixes the size)",
		          y->name, y->frames + 1, img->w, img->h, y->w, y->h);
		return 0;
	}
	size_t W = (size_t)img->w, H = (size_t)img->h, n = W * H;
	size_t cw = y->chroma == PX_Y4M_420 ? (W + 1) / 2 : W, chh = y->chroma == PX_Y4M_420 ? (H + 1) / 2 : H;
	size_t nc = cw * chh;
	unsigned char *out = malloc(n + 2 * nc);
	double *cb = malloc(n * sizeof *cb), *cr = malloc(n * sizeof *cr);
	if (!out || !cb || !cr) {
		free(out);
		free(cb);
		free(cr);
		px_seterr(err, PX_EXIT_IO, "%s: out of memory for a %dx%d frame", y->name, img->w, img->h);
		return 0;
	}
	int ch = img->channels;
	double inv = 1.0 / img->maxval;
	for (size_t i = 0; i < n; i++) {
		const uint16_t *s = img->px + i * (size_t)ch;
		double ycc[3];
		px_y4m_ycbcr(s[0] * inv, s[ch >= 3 ? 1 : 0] * inv, s[ch >= 3 ? 2 : 0] * inv, ycc);
		out[i] = code(ycc[0]);
		cb[i] = ycc[1];
		cr[i] = ycc[2];
	}
	unsigned char *ucb = out + n, *ucr = out + n + nc;
	if (y->chroma == PX_Y4M_444) {
		for (size_t i = 0; i < n; i++) {
			ucb[i] = code(cb[i]);
			ucr[i] = code(cr[i]);
		}
	} else {
		for (size_t cy = 0; cy < chh; cy++)
			for (size_t cx = 0; cx < cw; cx++) {
				double sb = 0, sr = 0;
				int k = 0;
				for (size_t yy = 2 * cy; yy < 2 * cy + 2 && yy < H; yy++)
					for (size_t xx = 2 * cx; xx < 2 * cx + 2 && xx < W; xx++) {
						sb += cb[yy * W + xx];
						sr += cr[yy * W + xx];
						k++;
					}
				ucb[cy * cw + cx] = code(sb / k);
				ucr[cy * cw + cx] = code(sr / k);
			}
	}
	free(cb);
	free(cr);
	int ok = 1;
	if (y->frames == 0)
		ok = fprintf(y->f, "YUV4MPEG2 W%d H%d F%ld:%ld Ip A1:1 %s XCOLORRANGE=LIMITED\n", y->w, y->h, y->num,
		             y->den, y->chroma == PX_Y4M_420 ? "C420jpeg" : "C444") > 0;
	ok = ok && fputs("FRAME\n", y->f) != EOF && fwrite(out, 1, n + 2 * nc, y->f) == n + 2 * nc;
	free(out);
	if (!ok) {
		px_seterr(err, px_errno_status(errno), "%s: write error: %s", y->name, strerror(errno));
		return 0;
	}
	y->frames++;
	return 1;
}
