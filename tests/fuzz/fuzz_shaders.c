/* fuzz_shaders - libFuzzer target for the numbers of the procedural code.
 * The first byte picks:
 *   0: a perlin.4 lattice file (px_noise_load) from the rest
 *   1: every built-in 3D shader, through px_shader_apply as the renderer
 *      runs them, at a point, normal, colour and distance taken from the
 *      rest as doubles (finite ones only; the colour clamped to 0..1e6,
 *      the normal made unit): no undefined behaviour, out, add and normal
 *      finite, the normal unit
 *   2: every height shader at a plane point and distance from the rest,
 *      with H, lacunarity and octaves from the rest (px_height_prepare
 *      decides what is in range): the height must be finite
 * Anything else aborts, which libFuzzer reports as a crash. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "height.h"
#include "noise.h"
#include "shader.h"

/* The next finite double of the input (NaN and infinities become 0). */
static double take(const uint8_t **p, size_t *n)
{
	double v = 0;
	if (*n >= sizeof v) {
		memcpy(&v, *p, sizeof v);
		*p += sizeof v;
		*n -= sizeof v;
	}
	return isfinite(v) ? v : 0;
}

static void must(int ok)
{
	if (!ok)
		abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static px_noise lattice;
	static int ready;
	if (!ready) {
		px_noise_default(&lattice);
		ready = 1;
	}
	if (size < 1)
		return 0;
	const uint8_t *p = data + 1;
	size_t n = size - 1;
	switch (data[0] % 3) {
	case 0: {
		px_noise nz;
		px_error err;
		if (px_noise_load(&nz, (const char *)p, n, "perlin.4", &err))
			must(isfinite(px_noise3(&nz, 0.5, 0.25, 0.125)));
		break;
	}
	case 1: {
		px_shader_param base;
		memset(&base, 0, sizeof base);
		for (int k = 0; k < 3; k++)
			base.in[k] = take(&p, &n);
		for (int k = 0; k < 3; k++)
			base.pt[k] = take(&p, &n);
		double len = 0;
		for (int k = 0; k < 3; k++) {
			base.normal[k] = take(&p, &n);
			len += base.normal[k] * base.normal[k];
		}
		if (!(len > 1e-200) || !isfinite(len)) {
			base.normal[0] = base.normal[1] = 0;
			base.normal[2] = -1;
		} else {
			for (int k = 0; k < 3; k++)
				base.normal[k] /= sqrt(len);
		}
		for (int k = 0; k < 3; k++)
			base.out[k] = fmin(fabs(take(&p, &n)), 1e6);
		base.dist = fabs(take(&p, &n));
		for (int i = 0; i < 4; i++)
			base.xform[i][i] = base.ixform[i][i] = 1;
		double fr = fabs(take(&p, &n));
		base.frame = 1 + (fr < 1e6 ? (int)fr : 0);
		base.noise = &lattice;
		for (const px_shader_def *b = px_shader_builtins(); b->name; b++) {
			const px_shader_def *d = px_shader_lookup(b->name); /* runs init once */
			px_shader_param q = base;
			if (!d || !px_shader_apply(d, &q))
				continue;
			double nl = 0;
			for (int k = 0; k < 3; k++) {
				must(isfinite(q.out[k]) && isfinite(q.add[k]) && isfinite(q.normal[k]) && isfinite(q.in[k]));
				nl += q.normal[k] * q.normal[k];
			}
			must(fabs(nl - 1) < 1e-6);
		}
		break;
	}
	case 2: {
		px_height_param hp;
		memset(&hp, 0, sizeof hp);
		double x = take(&p, &n), y = take(&p, &n), dist = fabs(take(&p, &n));
		double H = take(&p, &n), lac = take(&p, &n), oct = take(&p, &n);
		if (!px_height_prepare(&hp, H, lac, oct))
			break;
		hp.x = x;
		hp.y = y;
		hp.dist = dist;
		hp.pixel_angle = n ? p[0] / 255.0 * 0.01 : 0;
		hp.frame = 1;
		hp.noise = &lattice;
		for (const px_height_def *d = px_height_builtins(); d->name; d++)
			must(isfinite(d->fn(&hp)));
		break;
	}
	}
	return 0;
}
