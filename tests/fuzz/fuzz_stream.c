/*
 * fuzz_stream.c - libFuzzer target for the stream reader and every
 * record decoder: bytes in, a whole stream read frame by frame, each
 * object, definition and raster decoded. Must never crash, leak or hang.
 */
#include <stdint.h>
#include <stdio.h>

#include "raster.h"
#include "scene.h"
#include "stream.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	FILE *f = fmemopen((void *)data, size, "rb");
	if (!f)
		return 0;
	px_error err;
	px_reader *r = px_reader_fopen(f, "fuzz", &err);
	if (r) {
		px_frame fr;
		px_defs defs;
		px_frame_init(&fr);
		px_defs_init(&defs);
		int k;
		while ((k = px_read_frame(r, &fr, &err)) >= 0) {
			for (int pass = 0; pass < 2; pass++) {
				px_record *v = pass ? fr.rec : fr.pre;
				int n = pass ? fr.n : fr.npre;
				for (int i = 0; i < n; i++) {
					if (px_defs_take(&defs, v[i].type, v[i].data, v[i].len, &err) != 0)
						continue;
					if (v[i].type == PX_REC_OBJECT) {
						px_object o;
						px_object_decode(v[i].data, v[i].len, fr.frame, &o, &err);
					}
				}
			}
			px_raster *ras;
			if (px_raster_take(&fr, &ras, &err) == 1)
				px_raster_free(ras);
			if (k == 0)
				break;
		}
		px_defs_free(&defs);
		px_frame_free(&fr);
		px_reader_close(r);
	}
	fclose(f);
	return 0;
}
