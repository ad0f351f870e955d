/* fuzz_image - every image reader on arbitrary bytes, through fmemopen:
 * each must return an error or an image, never crash, leak or abort. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "frameimage.h"
#include "image.h"

/* libnetpbm leaks a few bytes of its header parser when it reports a bad
 * PAM header by longjmp (its strdup'ed header tokens); that is netpbm's
 * own memory, not ours, so LeakSanitizer is told to ignore that library. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
	return "leak:libnetpbm.so\n";
}

typedef int (*reader_fn)(FILE *, const char *, px_image *, px_error *);

static void one(reader_fn rd, const uint8_t *data, size_t size, int multi)
{
	FILE *f = fmemopen((void *)data, size, "rb");
	if (!f)
		return;
	for (int k = 0; k < (multi ? 4 : 1); k++) {
		px_error err = { 0 };
		px_image img;
		if (!rd(f, "fuzz", &img, &err))
			break;
		/* the decoded image must convert, as px-compare does */
		px_raster *r = px_image_to_raster(&img, &err);
		px_raster_free(r);
		px_image_free(&img);
		if (!multi || !px_pnm_more(f))
			break;
	}
	fclose(f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	one(px_sgi_read, data, size, 0);
	one(px_png_read, data, size, 0);
	one(px_pnm_read, data, size, 1);
	one(px_image_fread, data, size, 1);
	return 0;
}
