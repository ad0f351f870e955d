/*
 * image.c - the image dispatch of image.h: allocation, reading by content
 * (magic bytes), and writing through a temporary file that is renamed
 * into place only when every byte reached the disk.
 */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "codecs.h"
#include "afile.h"
#include "image.h"

int px_image_alloc(px_image *img, int w, int h, int channels, unsigned maxval, px_error *err)
{
	img->px = NULL;
	if (w < 1 || h < 1 || w > PX_IMAGE_MAX_DIM || h > PX_IMAGE_MAX_DIM ||
	    (unsigned long long)w * (unsigned long long)h > PX_IMAGE_MAX_PIXELS) {
		px_seterr(err, PX_EXIT_INPUT, "image size %dx%d is out of range (1..%d each, at most %u pixels)",
		          w, h, PX_IMAGE_MAX_DIM, PX_IMAGE_MAX_PIXELS);
		return 0;
	}
	if (channels < 1 || channels > 4 || (maxval != 255 && maxval != 65535)) {
		px_seterr(err, PX_EXIT_INTERNAL, "image with %d channels and maxval %u is not supported",
		          channels, maxval);
		return 0;
	}
	size_t n = (size_t)w * (size_t)h * (size_t)channels;
	img->px = calloc(n, sizeof *img->px);
	if (!img->px) {
		px_seterr(err, PX_EXIT_IO, "out of memory for a %dx%d image", w, h);
		return 0;
	}
	img->w = w;
	img->h = h;
	img->channels = channels;
	img->maxval = maxval;
	return 1;
}

void px_image_free(px_image *img)
{
	if (!img)
		return;
	free(img->px);
	img->px = NULL;
	img->w = img->h = img->channels = 0;
}

static const struct {
	const char *name, *ext;
	int fmt;
} formats[] = {
	{ "rgb", "rgb", PX_IMG_RGB }, { "sgi", "rgb", PX_IMG_RGB }, { "png", "png", PX_IMG_PNG },
	{ "ppm", "ppm", PX_IMG_PPM }, { "pnm", "ppm", PX_IMG_PPM }, { "pam", "pam", PX_IMG_PAM },
	{ "bmp", "bmp", PX_IMG_BMP }, { "jpeg", "jpg", PX_IMG_JPEG }, { "jpg", "jpg", PX_IMG_JPEG },
	{ "tiff", "tif", PX_IMG_TIFF }, { "tif", "tif", PX_IMG_TIFF }, { "gif", "gif", PX_IMG_GIF },
	{ "ilbm", "iff", PX_IMG_ILBM },
};

int px_image_format_lookup(const char *name)
{
	for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++)
		if (!strcmp(formats[i].name, name))
			return formats[i].fmt;
	return PX_IMG_NONE;
}

const char *px_image_format_ext(int format)
{
	for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++)
		if (formats[i].fmt == format)
			return formats[i].ext;
	return NULL;
}

int px_image_sniff(int c0, int c1)
{
	if (c0 == 0x89 && c1 == 'P')
		return PX_IMG_PNG;
	if (c0 == 0x01 && c1 == 0xda)
		return PX_IMG_RGB;
	if (c0 == 'P' && c1 == '7')
		return PX_IMG_PAM;
	if (c0 == 'P' && c1 >= '1' && c1 <= '6')
		return PX_IMG_PPM;
	if (c0 == 'B' && c1 == 'M')
		return PX_IMG_BMP;
	if (c0 == 0xff && c1 == 0xd8)
		return PX_IMG_JPEG;
	if ((c0 == 'I' && c1 == 'I') || (c0 == 'M' && c1 == 'M'))
		return PX_IMG_TIFF;
	if (c0 == 'G' && c1 == 'I')
		return PX_IMG_GIF;
	if (c0 == 'F' && c1 == 'O')
		return PX_IMG_ILBM;
	return PX_IMG_NONE;
}

int px_image_fread(FILE *f, const char *name, px_image *img, px_error *err)
{
	long at = ftell(f);
	int c0 = getc(f), c1 = c0 == EOF ? EOF : getc(f);
	if (c0 == EOF || c1 == EOF) {
		if (ferror(f))
			px_seterr(err, PX_EXIT_IO, "%s: read error: %s", name, strerror(errno));
		else
			px_seterr(err, PX_EXIT_INPUT, "%s: empty or truncated image file", name);
		return 0;
	}
	int fmt = px_image_sniff(c0, c1);
	/* the readers want the file from its first byte: seek back, or on a
	 * pipe push back the two bytes (glibc steps back in its buffer) */
	if (at < 0 || fseek(f, at, SEEK_SET) != 0) {
		if (ungetc(c1, f) == EOF || ungetc(c0, f) == EOF) {
			px_seterr(err, PX_EXIT_INTERNAL, "%s: cannot push back the magic bytes", name);
			return 0;
		}
	}
	switch (fmt) {
	case PX_IMG_RGB:
		return px_sgi_read(f, name, img, err);
	case PX_IMG_PNG:
		return px_png_read(f, name, img, err);
	case PX_IMG_PPM:
	case PX_IMG_PAM:
		return px_pnm_read(f, name, img, err);
	case PX_IMG_BMP:
		return px_bmp_read(f, name, img, err);
	case PX_IMG_JPEG:
		return px_jpeg_read(f, name, img, err);
	case PX_IMG_TIFF:
		return px_tiff_read(f, name, img, err);
	case PX_IMG_GIF:
		return px_gif_read(f, name, img, err);
	case PX_IMG_ILBM:
		return px_ilbm_read(f, name, img, err);
	default:
		px_seterr(err, PX_EXIT_INPUT, "%s: not an image in a known format (first bytes %02x %02x)",
		          name, (unsigned)c0, (unsigned)c1);
		return 0;
	}
}

int px_image_read(const char *path, px_image *img, px_error *err)
{
	img->px = NULL;
	if (!path || !strcmp(path, "-"))
		return px_image_fread(stdin, "stdin", img, err);
	FILE *f = fopen(path, "rb");
	if (!f) {
		px_seterr(err, errno == ENOENT || errno == EACCES ? PX_EXIT_INPUT : PX_EXIT_IO, "%s: %s", path,
		          strerror(errno));
		return 0;
	}
	int ok = px_image_fread(f, path, img, err);
	fclose(f);
	return ok;
}

int px_image_fwrite(FILE *f, const char *name, int format, const px_image *img, const px_image_opts *opts,
                    px_error *err)
{
	switch (format) {
	case PX_IMG_RGB:
		return px_sgi_write(f, name, img, err);
	case PX_IMG_PNG:
		return px_png_write(f, name, img, err);
	case PX_IMG_PPM:
		return px_pnm_write(f, name, img, 0, err);
	case PX_IMG_PAM:
		return px_pnm_write(f, name, img, 1, err);
	case PX_IMG_BMP:
		return px_bmp_write(f, name, img, err);
	case PX_IMG_JPEG:
		return px_jpeg_write(f, name, img, opts ? opts->quality : 0, err);
	case PX_IMG_TIFF:
		return px_tiff_write(f, name, img, opts ? opts->compression : 0, err);
	case PX_IMG_GIF:
		return px_gif_write(f, name, img, err);
	default:
		px_seterr(err, PX_EXIT_INPUT, "%s: writing %s images is not supported", name,
		          px_image_format_ext(format) ? px_image_format_ext(format) : "unknown");
		return 0;
	}
}

int px_image_write(const char *path, int format, const px_image *img, const px_image_opts *opts,
                   px_error *err)
{
	px_afile af;
	if (!px_afile_open(&af, path, err))
		return 0;
	errno = 0;
	if (!px_image_fwrite(af.f, path, format, img, opts, err)) {
		int e = errno;
		px_afile_abort(&af);
		/* a failing fwrite inside a codec: report the file, not a pipe */
		if (err->status == PX_EXIT_PIPE)
			px_seterr(err, PX_EXIT_IO, "%s: write error: %s", path, strerror(e ? e : EIO));
		return 0;
	}
	return px_afile_commit(&af, err);
}
