/* main.c - runs every registered unit test; TAP output, then a summary. */
#include <stdlib.h>

#include "unit.h"

int unit_failures;

static struct { const char *name; unit_fn fn; } tests[1024];
static int ntests;

void unit_register(const char *name, unit_fn fn)
{
	if (ntests < 1024) {
		tests[ntests].name = name;
		tests[ntests].fn = fn;
		ntests++;
	}
}

int main(int argc, char **argv)
{
	int pass = 0, fail = 0;
	printf("1..%d\n", ntests);
	for (int i = 0; i < ntests; i++) {
		if (argc > 1 && !strstr(tests[i].name, argv[1]))
			continue;
		int before = unit_failures;
		tests[i].fn();
		if (unit_failures == before) {
			printf("ok %d %s\n", i + 1, tests[i].name);
			pass++;
		} else {
			printf("not ok %d %s\n", i + 1, tests[i].name);
			fail++;
		}
	}
	printf("# unit: %d passed, %d failed\n", pass, fail);
	return fail ? 1 : 0;
}
