/* fuzz_anim - libFuzzer target: anitroll's three parsers. The first byte
 * picks the parser (0 .cnt, 1 .atm, 2 .evt, by value mod 3), the rest is
 * the file, read with base directory examples/anim (so its names resolve).
 * Parsed scripts of at most 200 frames are also played without output. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	px_anim a;
	px_error err = { 0 };
	if (size < 1)
		return 0;
	const char *buf = (const char *)data + 1;
	size_t n = size - 1;
	px_anim_init(&a);
	switch (data[0] % 3) {
	case 0:
		if (px_cnt_parse(&a, buf, n, "fuzz.cnt", "examples/anim", &err) && a.k.frame_count <= 200 &&
		    a.k.nnode <= 2000)
			px_anim_run(&a, NULL, 1, a.k.frame_count, &err);
		break;
	case 1:
		a.k.frame_count = 1;
		if (px_kin_add_actor(&a.k, "fuzz", &err) >= 0 &&
		    px_atm_parse(&a, buf, n, "fuzz.atm", "examples/anim", 0, &err) && a.k.nnode <= 2000)
			px_anim_run(&a, NULL, 1, 3, &err);
		break;
	default:
		px_evt_parse(&a, buf, n, "fuzz.evt", "examples/anim", &err);
		break;
	}
	px_anim_free(&a);
	return 0;
}
