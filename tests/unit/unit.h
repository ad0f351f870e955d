/*
 * unit.h - the smallest test harness that does the job.
 *
 *   TEST(name) { ... }          define a test (registered at start-up)
 *   CHECK(cond)                 record a failure with file:line, go on
 *   CHECK_EQ_INT(a, b)          integers, both values printed on failure
 *   CHECK_NEAR(a, b, tol)       doubles within tol
 *   CHECK_STR(a, b)             strings equal
 *
 * main.c runs every test and prints TAP lines, then "N passed, N failed".
 */
#ifndef UNIT_H
#define UNIT_H

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef void (*unit_fn)(void);
void unit_register(const char *name, unit_fn fn);
extern int unit_failures;

#define TEST(name)                                                              \
	static void test_##name(void);                                              \
	__attribute__((constructor)) static void reg_##name(void)                   \
	{                                                                           \
		unit_register(#name, test_##name);                                      \
	}                                                                           \
	static void test_##name(void)

#define CHECK(c)                                                                \
	do {                                                                        \
		if (!(c)) {                                                             \
			fprintf(stderr, "# %s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #c); \
			unit_failures++;                                                    \
		}                                                                       \
	} while (0)

#define CHECK_EQ_INT(a, b)                                                      \
	do {                                                                        \
		long long a_ = (long long)(a), b_ = (long long)(b);                     \
		if (a_ != b_) {                                                         \
			fprintf(stderr, "# %s:%d: %s == %lld, expected %s == %lld\n",       \
			        __FILE__, __LINE__, #a, a_, #b, b_);                        \
			unit_failures++;                                                    \
		}                                                                       \
	} while (0)

#define CHECK_NEAR(a, b, tol)                                                   \
	do {                                                                        \
		double a_ = (a), b_ = (b);                                              \
		if (!(fabs(a_ - b_) <= (tol))) {                                        \
			fprintf(stderr, "# %s:%d: %s == %.17g, expected %.17g (tol %g)\n",  \
			        __FILE__, __LINE__, #a, a_, b_, (double)(tol));             \
			unit_failures++;                                                    \
		}                                                                       \
	} while (0)

#define CHECK_STR(a, b)                                                         \
	do {                                                                        \
		const char *a_ = (a), *b_ = (b);                                        \
		if (!a_ || !b_ || strcmp(a_, b_)) {                                     \
			fprintf(stderr, "# %s:%d: %s == \"%s\", expected \"%s\"\n",         \
			        __FILE__, __LINE__, #a, a_ ? a_ : "(null)", b_ ? b_ : "(null)"); \
			unit_failures++;                                                    \
		}                                                                       \
	} while (0)

#endif
