/*
 * y4m.h - YUV4MPEG2 streams (the format of `ffmpeg -i -` and mjpegtools):
 * 8-bit Y'CbCr, BT.601 coefficients, limited ("studio") range.
 *
 *   px_y4m_parse_fps(s, &num, &den)     "N" or "N/D" (or "N:D") frames per second
 *   px_y4m_ycbcr(r, g, b, ycc)          R'G'B' 0..1 -> Y' Cb Cr code values (unrounded)
 *   px_y4m_open(y, f, name, chroma, num, den)   a writer on an open file (nothing written yet)
 *   px_y4m_write(y, img, err)           one FRAME; the first also writes the stream header
 *
 * Y' = 16 + 219 (0.299 R' + 0.587 G' + 0.114 B'),
 * Cb = 128 + 224 (B' - Y1) / 1.772, Cr = 128 + 224 (R' - Y1) / 1.402,
 * with Y1 = 0.299 R' + 0.587 G' + 0.114 B' and R' G' B' = sample / maxval
 * (already gamma-encoded by the caller). Each value is rounded half up
 * and clamped to 0..255. Chroma 444 keeps one Cb, Cr per pixel
 * ("C444"); 420 ("C420jpeg", chroma sited between the pixels) takes the
 * mean of the unrounded Cb, Cr of each 2x2 block (of the pixels that
 * exist at an odd right or bottom edge), planes of ceil(W/2) x ceil(H/2).
 * The header carries XCOLORRANGE=LIMITED. The first frame fixes the
 * size; a later frame of another size is an error (PX_EXIT_INPUT).
 */
#ifndef PX_Y4M_H
#define PX_Y4M_H

#include <stdio.h>

#include "error.h"
#include "image.h"

enum { PX_Y4M_420 = 420, PX_Y4M_444 = 444 };

typedef struct {
	FILE *f;
	const char *name;      /* for messages */
	int chroma;            /* PX_Y4M_420 or PX_Y4M_444 */
	long num, den;         /* frame rate num/den */
	int w, h;              /* fixed by the first frame */
	long frames;           /* written so far */
} px_y4m;

/* 1 when s is a rate num/den with 1 <= num, den <= 1000000 (den 1 if absent). */
int px_y4m_parse_fps(const char *s, long *num, long *den);
void px_y4m_ycbcr(double r, double g, double b, double ycc[3]);
void px_y4m_open(px_y4m *y, FILE *f, const char *name, int chroma, long num, long den);
/* img: 1..4 channels (grey is R = G = B; alpha is ignored), maxval 255 or 65535. */
int px_y4m_write(px_y4m *y, const px_image *img, px_error *err);

#endif
