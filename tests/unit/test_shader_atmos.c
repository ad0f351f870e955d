/* test_shader_atmos.c - the atmosphere shaders fog_mus, fog2 and
 * energy_beam: their limits, monotony, the exact fog integral, and
 * finite output over extreme inputs. */
#include "shader.h"
#include "unit.h"

static px_noise nz;

/* An object at the eye-space origin o (unrotated, unit scale), the point
 * pt = dir * dist, out = col. */
static px_shader_param at(const double o[3], const double dir[3], double dist, double col)
{
	px_shader_param p;
	memset(&p, 0, sizeof p);
	px_noise_default(&nz);
	p.noise = &nz;
	p.frame = 1;
	for (int k = 0; k < 4; k++)
		p.xform[k][k] = p.ixform[k][k] = 1;
	for (int k = 0; k < 3; k++) {
		p.xform[k][3] = o[k];
		p.ixform[k][3] = -o[k];
		p.pt[k] = dir[k] * dist;
		p.in[k] = p.pt[k] - o[k];
		p.out[k] = col;
	}
	p.dist = dist;
	p.normal[2] = -1;
	return p;
}

static void apply(const char *name, px_shader_param *p)
{
	const px_shader_def *d = px_shader_lookup(name);
	CHECK(d != NULL && d->kind == PX_SHADER_ATMOSPHERE && d->about);
	if (d)
		CHECK(d->fn(p));
}

TEST(fog_mus_limits_and_monotony)
{
	static const double o[3] = { 0, -2, 10 }, dir[3] = { 0, 0.28, 0.96 };
	px_shader_param p = at(o, dir, 0, 0.2);
	apply("fog_mus", &p);
	for (int k = 0; k < 3; k++)
		CHECK_NEAR(p.out[k], 0.2, 0);          /* dist 0: unchanged */
	double prev = 0.2;
	for (double d = 0.01; d < 1e7; d *= 1.5) {
		p = at(o, dir, d, 0.2);
		apply("fog_mus", &p);
		CHECK(p.out[0] >= prev - 1e-15);       /* fog colour 0.75 > 0.2: grows with dist (to rounding) */
		CHECK(p.out[0] <= 0.75);
		prev = p.out[0];
	}
	/* looking down (the ray ends far below: density grows without bound) */
	static const double down[3] = { 0, -0.6, 0.8 };
	p = at(o, down, 1e6, 0.2);
	apply("fog_mus", &p);
	CHECK_NEAR(p.out[0], 0.75, 1e-12);
	CHECK_NEAR(p.out[1], 0.78, 1e-12);
	CHECK_NEAR(p.out[2], 0.85, 1e-12);
	/* a level ray stays at the eye's height: tau = dist / 200 */
	static const double level[3] = { 0, 0, 1 };
	p = at(o, level, 7, 0.2);
	double f = 1 - exp(-7.0 / 200);
	apply("fog_mus", &p);
	CHECK_NEAR(p.out[1], 0.2 + f * (0.78 - 0.2), 1e-12);
}

TEST(fog_mus_integral_matches_quadrature)
{
	/* a slanting ray, integrated by the midpoint rule with 20000 steps */
	static const double o[3] = { 1, -3, 4 }, dir[3] = { 0.36, 0.48, 0.8 };
	double L = 9, dh = 0.48 * L, tau = 0;
	int n = 20000;
	for (int i = 0; i < n; i++)
		tau += exp(-(i + 0.5) / n * dh) / 200 * L / n;
	px_shader_param p = at(o, dir, L, 0);
	apply("fog_mus", &p);
	CHECK_NEAR(p.out[2], (1 - exp(-tau)) * 0.85, 1e-8);
	/* the object's rotation and scale carry "up": a local y axis of length 3
	 * along eye -y turns the same ray into a descending one */
	px_shader_param q = at(o, dir, L, 0);
	q.xform[1][1] = -3;
	apply("fog_mus", &q);
	double tau2 = 0;
	for (int i = 0; i < n; i++)
		tau2 += exp((i + 0.5) / n * dh) / 200 * L / n;
	CHECK_NEAR(q.out[2], (1 - exp(-tau2)) * 0.85, 1e-8);
	/* the object's position does not matter: one fog layer for the frame */
	static const double o2[3] = { -50, 20, 3 };
	px_shader_param r = at(o2, dir, L, 0);
	apply("fog_mus", &r);
	CHECK_NEAR(r.out[2], p.out[2], 1e-15);
}

TEST(fog2_limits)
{
	static const double o[3] = { 0.3, -1, 6 }, dir[3] = { 0.6, 0, 0.8 };
	px_shader_param p = at(o, dir, 0, 0.4);
	apply("fog2", &p);
	CHECK_NEAR(p.out[0], 0.4, 0);
	/* towards the fog colour as the distance grows, never past it */
	double prevd = 1;
	for (double d = 0.5; d < 1e5; d *= 2) {
		p = at(o, dir, d, 0.4);
		apply("fog2", &p);
		double gap = fabs(p.out[0] - 0.82);
		CHECK(gap <= 0.42 + 1e-12);
		prevd = gap;
	}
	CHECK(prevd < 1e-3);
	/* patchy: the fog amount differs between rays of the same length */
	double mn = 1, mx = 0;
	for (int i = 0; i < 50; i++) {
		double dd[3] = { sin(i * 0.3), 0.1, cos(i * 0.3) };
		p = at(o, dd, 5, 0);
		apply("fog2", &p);
		mn = fmin(mn, p.out[0]);
		mx = fmax(mx, p.out[0]);
	}
	CHECK(mx - mn > 0.05);
}

TEST(energy_beam_only_adds)
{
	static const double o[3] = { 0, 0, 5 };
	int lit = 0;
	for (int i = 0; i < 2000; i++) {
		double dir[3] = { sin(i * 0.01), cos(i * 0.013) * 0.3, 1 };
		px_shader_param p = at(o, dir, 5 + i * 0.001, 0.3);
		apply("energy_beam", &p);
		for (int k = 0; k < 3; k++)
			CHECK(p.out[k] >= 0.3);
		lit += p.out[2] > 0.3 + 0.6;   /* the core of a filament, not its glow */
		CHECK(p.out[0] <= 0.3 + 1.3 * 0.75 + 1e-12 && p.out[2] <= 0.3 + 1.3 * 1.2 + 1e-12);
	}
	/* thin filaments: some of the sweep, not most of it */
	CHECK(lit > 0 && lit < 1000);
	printf("# energy_beam: %d of 2000 sweep points lit\n", lit);
	/* at a lattice point of q = in + (0, 0, frame / 4), frame 4: 1.3 times the colour */
	px_shader_param p = at(o, o, 0, 0.1);
	p.in[0] = 1, p.in[1] = -2, p.in[2] = 2;
	p.frame = 4;
	apply("energy_beam", &p);
	CHECK_NEAR(p.out[0], 0.1 + 1.3 * 0.75, 1e-12);
	CHECK_NEAR(p.out[1], 0.1 + 1.3 * 0.85, 1e-12);
	CHECK_NEAR(p.out[2], 0.1 + 1.3 * 1.2, 1e-12);
	/* frame 1 moves q off the lattice: less than that */
	p = at(o, o, 0, 0.1);
	p.in[0] = 1, p.in[1] = -2, p.in[2] = 2;
	apply("energy_beam", &p);
	CHECK(p.out[2] < 0.1 + 1.3 * 1.2 - 1e-6);
}

TEST(atmosphere_shaders_finite_on_extremes)
{
	static const double v[] = { 0, -1e-300, 2.5, -7, 1e8, -1e150, 1e300, -1.7e308 };
	static const char *names[] = { "fog_mus", "fog2", "energy_beam" };
	int nv = sizeof v / sizeof v[0];
	for (int s = 0; s < 3; s++)
		for (int a = 0; a < nv; a++)
			for (int b = 0; b < nv; b++) {
				px_shader_param p;
				memset(&p, 0, sizeof p);
				p.noise = &nz;
				p.frame = (int)(a * 1000 - b);
				for (int k = 0; k < 3; k++) {
					p.in[k] = v[(a + k) % nv];
					p.pt[k] = v[(b + k) % nv];
					p.out[k] = v[(a + b + k) % nv];
					for (int j = 0; j < 4; j++) {
						p.xform[k][j] = v[(a * 3 + j + k) % nv];
						p.ixform[k][j] = v[(b * 5 + j + k) % nv];
					}
				}
				p.dist = fabs(v[b]);
				apply(names[s], &p);
				for (int k = 0; k < 3; k++)
					CHECK(isfinite(p.out[k]));
			}
}
