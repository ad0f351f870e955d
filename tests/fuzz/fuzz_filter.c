/*
 * fuzz_filter.c - libFuzzer target for the filter-file parser
 * (px-filter(5)): bytes in, a kernel or an error out. Must never crash,
 * leak or hang; a kernel it accepts must be odd-sized with finite
 * weights that add up to 1.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "filter.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static px_filter f;
	px_error err;
	if (!px_filter_parse((const char *)data, size, "fuzz", &f, &err))
		return 0;
	if (f.n < 1 || f.n > PX_FILTER_MAX || f.n % 2 == 0)
		abort();
	double s = 0;
	for (int k = 0; k < f.n * f.n; k++) {
		if (!isfinite(f.w[k]))
			abort();
		s += f.w[k];
	}
	if (!(fabs(s - 1) < 1e-6))
		abort();
	return 0;
}
