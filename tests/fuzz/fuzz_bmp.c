/*
 * fuzz_bmp.c - libFuzzer target for the BMP (all depths, RLE, bitfields) reader: bytes in through
 * fmemopen, one image read; when it reads, it is written again (where
 * pixcon has a writer) to a memory stream, to exercise the writer on odd
 * sizes and colours. Must never crash, leak or hang.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "codecs.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	FILE *f = fmemopen((void *)data, size, "rb");
	if (!f)
		return 0;
	px_image img;
	px_error err;
	if (px_bmp_read(f, "fuzz", &img, &err)) {
		/* small images only: the writers are not what is being fuzzed */
		if ((size_t)img.w * (size_t)img.h <= 65536) {
			char *buf = NULL;
			size_t len = 0;
			FILE *o = open_memstream(&buf, &len);
			if (o) {
				(void)(px_bmp_write(o, "fuzz", &img, &err));
				fclose(o);
			}
			free(buf);
		}
		px_image_free(&img);
	}
	fclose(f);
	return 0;
}
