/* fuzz_list - libFuzzer target: a .list scene parsed with base directory
 * examples/ (so file references resolve), then emitted to /dev/null. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "list.h"
#include "stream.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static FILE *null;
	px_list s;
	px_error err = { 0 };
	if (!null)
		null = fopen("/dev/null", "wb");
	px_list_init(&s);
	if (px_list_parse(&s, (const char *)data, size, "fuzz.list", "examples", &err) && null) {
		px_writer *w = px_writer_open(null, "null", NULL, "fuzz", &err);
		if (w) {
			px_list_emit(&s, w, 1, 1000, &err);
			px_writer_free(w);
		}
	}
	px_list_free(&s);
	return 0;
}
