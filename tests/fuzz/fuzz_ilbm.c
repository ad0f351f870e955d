/*
 * fuzz_ilbm.c - libFuzzer target for the IFF ILBM reader: bytes in through
 * fmemopen, one image read (there is no ILBM writer). Must never crash, leak or hang.
 */
#include <stdint.h>
#include <stdio.h>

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
	if (px_ilbm_read(f, "fuzz", &img, &err)) {
		px_image_free(&img);
	}
	fclose(f);
	return 0;
}
