/*
 * jpeg.c - JPEG through libjpeg-turbo.
 *
 * Reader: baseline and progressive, grey (1 channel) or colour (3
 * channels, RGB); CMYK and YCCK files are converted to RGB (Adobe files
 * store inverted CMYK). Every libjpeg error, and every warning except the
 * harmless ones (unknown JFIF revision, Adobe transform, bad ICC data),
 * fails the read: a truncated or corrupt JPEG is an error, never a grey
 * fill. Writer: 8-bit grey (1 or 2 channels) or YCbCr (3 or 4
 * channels); alpha is dropped (JPEG has none), 16-bit samples are rounded
 * to 8 bits; quality 1..100, 0 meaning 90.
 */
#include <errno.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jpeglib.h>
#include <jerror.h>

#include "codecs.h"

typedef struct {
	struct jpeg_error_mgr pub;
	jmp_buf jb;
	char msg[JMSG_LENGTH_MAX];
	int io_errno;
} jpeg_err;

static void on_error_exit(j_common_ptr c)
{
	jpeg_err *e = (jpeg_err *)c->err;
	(*c->err->format_message)(c, e->msg);
	longjmp(e->jb, 1);
}

/* Warnings (level -1) are corruption unless known to be harmless; trace
 * messages (level >= 0) are ignored. */
static void on_emit(j_common_ptr c, int level)
{
	jpeg_err *e = (jpeg_err *)c->err;
	if (level >= 0)
		return;
	int code = c->err->msg_code;
	if (code == JWRN_JFIF_MAJOR || code == JWRN_ADOBE_XFORM || code == JWRN_BOGUS_ICC)
		return;
	c->err->num_warnings++;
	(*c->err->format_message)(c, e->msg);
	longjmp(e->jb, 1);
}

static void err_init(jpeg_err *e)
{
	jpeg_std_error(&e->pub);
	e->pub.error_exit = on_error_exit;
	e->pub.emit_message = on_emit;
	e->msg[0] = 0;
	e->io_errno = 0;
}

int px_jpeg_read(FILE *f, const char *name, px_image *img, px_error *err)
{
	struct jpeg_decompress_struct cinfo;
	jpeg_err je;
	JSAMPLE *volatile row = NULL;
	img->px = NULL;
	memset(&cinfo, 0, sizeof cinfo);
	err_init(&je);
	cinfo.err = &je.pub;
	if (setjmp(je.jb)) {
		if (ferror(f))
			px_seterr(err, PX_EXIT_IO, "%s: read error: %s", name, strerror(errno));
		else
			px_seterr(err, PX_EXIT_INPUT, "%s: corrupt JPEG: %s", name, je.msg);
		jpeg_destroy_decompress(&cinfo);
		free(row);
		px_image_free(img);
		return 0;
	}
	jpeg_create_decompress(&cinfo);
	/* bound libjpeg's own allocations (coefficient buffers of progressive
	 * files) to what an image of the largest size needs */
	cinfo.mem->max_memory_to_use = 1536L << 20;
	jpeg_stdio_src(&cinfo, f);
	jpeg_read_header(&cinfo, TRUE);
	unsigned long w = cinfo.image_width, h = cinfo.image_height;
	if (w < 1 || h < 1 || w > PX_IMAGE_MAX_DIM || h > PX_IMAGE_MAX_DIM ||
	    (unsigned long long)w * h > PX_IMAGE_MAX_PIXELS) {
		px_seterr(err, PX_EXIT_INPUT, "%s: JPEG size %lux%lu is out of range (1..%d each, at most %u pixels)",
		          name, w, h, PX_IMAGE_MAX_DIM, PX_IMAGE_MAX_PIXELS);
		jpeg_destroy_decompress(&cinfo);
		return 0;
	}
	int cmyk = 0, ch;
	switch (cinfo.jpeg_color_space) {
	case JCS_GRAYSCALE:
		cinfo.out_color_space = JCS_GRAYSCALE;
		ch = 1;
		break;
	case JCS_CMYK:
	case JCS_YCCK:
		cinfo.out_color_space = JCS_CMYK;
		cmyk = 1;
		ch = 3;
		break;
	default:
		cinfo.out_color_space = JCS_RGB;
		ch = 3;
		break;
	}
	jpeg_start_decompress(&cinfo);
	int oc = cinfo.output_components;
	if ((cmyk && oc != 4) || (!cmyk && oc != ch)) {
		px_seterr(err, PX_EXIT_INPUT, "%s: JPEG decodes to %d components, expected %d", name, oc,
		          cmyk ? 4 : ch);
		jpeg_destroy_decompress(&cinfo);
		return 0;
	}
	if (!px_image_alloc(img, (int)w, (int)h, ch, 255, err)) {
		jpeg_destroy_decompress(&cinfo);
		return 0;
	}
	row = malloc((size_t)w * (size_t)oc);
	if (!row) {
		px_seterr(err, PX_EXIT_IO, "%s: out of memory", name);
		jpeg_destroy_decompress(&cinfo);
		px_image_free(img);
		return 0;
	}
	int inverted = cinfo.saw_Adobe_marker;
	while (cinfo.output_scanline < cinfo.output_height) {
		size_t y = cinfo.output_scanline;
		JSAMPROW rp = row;
		if (jpeg_read_scanlines(&cinfo, &rp, 1) != 1)
			longjmp(je.jb, 1); /* suspension cannot happen on stdio; treat as truncation */
		uint16_t *d = img->px + y * (size_t)w * (size_t)ch;
		if (!cmyk) {
			for (size_t i = 0; i < (size_t)w * (size_t)ch; i++)
				d[i] = row[i];
			continue;
		}
		for (size_t x = 0; x < w; x++, d += 3) {
			const JSAMPLE *s = row + 4 * x;
			unsigned k = inverted ? s[3] : 255u - s[3];
			for (int c = 0; c < 3; c++) {
				unsigned v = inverted ? s[c] : 255u - s[c];
				d[c] = (uint16_t)((v * k + 127) / 255);
			}
		}
	}
	jpeg_finish_decompress(&cinfo);
	jpeg_destroy_decompress(&cinfo);
	free(row);
	return 1;
}

int px_jpeg_write(FILE *f, const char *name, const px_image *img, int quality, px_error *err)
{
	struct jpeg_compress_struct cinfo;
	jpeg_err je;
	JSAMPLE *volatile row = NULL;
	if (quality == 0)
		quality = 90;
	if (quality < 1 || quality > 100) {
		px_seterr(err, PX_EXIT_INPUT, "%s: JPEG quality %d is out of range (1..100)", name, quality);
		return 0;
	}
	if (img->w > 65500 || img->h > 65500) {
		px_seterr(err, PX_EXIT_INPUT, "%s: %dx%d is too large for a JPEG", name, img->w, img->h);
		return 0;
	}
	memset(&cinfo, 0, sizeof cinfo);
	err_init(&je);
	cinfo.err = &je.pub;
	if (setjmp(je.jb)) {
		if (ferror(f))
			px_seterr(err, px_errno_status(errno), "%s: write error: %s", name, strerror(errno));
		else
			px_seterr(err, PX_EXIT_INTERNAL, "%s: JPEG writer: %s", name, je.msg);
		jpeg_destroy_compress(&cinfo);
		free(row);
		return 0;
	}
	jpeg_create_compress(&cinfo);
	jpeg_stdio_dest(&cinfo, f);
	int ch = img->channels, oc = ch >= 3 ? 3 : 1;
	cinfo.image_width = (JDIMENSION)img->w;
	cinfo.image_height = (JDIMENSION)img->h;
	cinfo.input_components = oc;
	cinfo.in_color_space = oc == 3 ? JCS_RGB : JCS_GRAYSCALE;
	jpeg_set_defaults(&cinfo);
	jpeg_set_quality(&cinfo, quality, TRUE);
	row = malloc((size_t)img->w * (size_t)oc);
	if (!row) {
		px_seterr(err, PX_EXIT_IO, "%s: out of memory", name);
		jpeg_destroy_compress(&cinfo);
		return 0;
	}
	jpeg_start_compress(&cinfo, TRUE);
	while (cinfo.next_scanline < cinfo.image_height) {
		const uint16_t *s = img->px + (size_t)cinfo.next_scanline * (size_t)img->w * (size_t)ch;
		for (size_t x = 0; x < (size_t)img->w; x++, s += ch)
			for (int c = 0; c < oc; c++)
				row[x * (size_t)oc + (size_t)c] =
				        (JSAMPLE)(img->maxval == 255 ? s[c] : ((unsigned)s[c] * 255u + 32767u) / 65535u);
		JSAMPROW rp = row;
		jpeg_write_scanlines(&cinfo, &rp, 1);
	}
	jpeg_finish_compress(&cinfo);
	jpeg_destroy_compress(&cinfo);
	free(row);
	if (ferror(f)) {
		px_seterr(err, px_errno_status(errno), "%s: write error: %s", name, strerror(errno));
		return 0;
	}
	return 1;
}
