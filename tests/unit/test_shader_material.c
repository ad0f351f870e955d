/* test_shader_material.c - the surface material shaders of
 * shaders_material.c against their documented formulas: at integer
 * points (where all noise is 0) the expectations are worked out by hand
 * here; elsewhere they are recomputed from px_noise3 / px_fbm /
 * px_turbulence and the lattice's permutation, independently of the
 * shader code. Plus: finite results and unit normals for extreme inputs. */
#include <float.h>
#include <stdlib.h>

#include "noise.h"
#include "shader.h"
#include "unit.h"

static const char *names[] = { "wood_panel", "moon", "planet", "cloud", "stars", "warp", "terrain", "planet2",
	                       "cloud2", "terrain2", "terrain3", "cave_ceiling", "cave_floor", "planetclouds",
	                       "contour", "carpet" };
#define NNAMES ((int)(sizeof names / sizeof names[0]))

static px_noise nz;

static void lattice(void)
{
	static int done;
	if (!done)
		px_noise_default(&nz);
	done = 1;
}

/* A block at local (x, y, z), identity transforms, normal +z, out = c. */
static px_shader_param blk(double x, double y, double z, double c0, double c1, double c2)
{
	lattice();
	px_shader_param p;
	memset(&p, 0, sizeof p);
	p.noise = &nz;
	p.in[0] = x; p.in[1] = y; p.in[2] = z;
	for (int k = 0; k < 4; k++)
		p.xform[k][k] = p.ixform[k][k] = 1;
	p.normal[2] = 1;
	p.out[0] = c0; p.out[1] = c1; p.out[2] = c2;
	p.dist = 10;
	p.frame = 1;
	return p;
}

static void run(const char *name, px_shader_param *p)
{
	const px_shader_def *d = px_shader_lookup(name);
	CHECK(d != NULL);
	if (d)
		CHECK(d->fn(p) == 1);
}

/* The smoothstep of the banner, written out again. */
static double ss(double a, double b, double t)
{
	double u = (t - a) / (b - a);
	u = u < 0 ? 0 : u > 1 ? 1 : u;
	return u * u * (3 - 2 * u);
}

static int h3(int i, int j, int k, int o)
{
	return nz.perm[nz.perm[nz.perm[i & 255] + (j & 255)] + ((k + 101 * o) & 255)];
}

#define CHECK_RGB(p, a, b, c, tol)                                              \
	do {                                                                        \
		CHECK_NEAR((p).out[0], (a), (tol));                                     \
		CHECK_NEAR((p).out[1], (b), (tol));                                     \
		CHECK_NEAR((p).out[2], (c), (tol));                                     \
	} while (0)

TEST(material_names_are_registered)
{
	const px_shader_def *all = px_shader_builtins();
	for (int i = 0; i < NNAMES; i++) {
		const px_shader_def *d = px_shader_lookup(names[i]);
		CHECK(d != NULL);
		if (!d)
			continue;
		CHECK_STR(d->name, names[i]);
		CHECK_EQ_INT(d->kind, PX_SHADER_SURFACE);
		CHECK(d->about && strlen(d->about) > 10);
		int found = 0;
		for (const px_shader_def *b = all; b->name; b++)
			found += !strcmp(b->name, names[i]);
		CHECK_EQ_INT(found, 1);
	}
}

TEST(material_wood_panel)
{
	/* a seam: fy = 0.01 */
	px_shader_param p = blk(0.3, 2.01, 0.5, 0.8, 0.6, 0.4);
	run("wood_panel", &p);
	CHECK_RGB(p, 0.2, 0.15, 0.1, 1e-12);
	/* board j = 0, k = 0 at (2, 0.5, 0.5): noise(1, 1, 1) = 0, grain
	 * 0.5 + 0.5 sin(6 pi) = 0.5, factor light + (dark - light) / 4 */
	double b = 0.75 + 0.25 * nz.perm[nz.perm[nz.perm[0]]] / 255.0;
	p = blk(2, 0.5, 0.5, 1, 1, 1);
	run("wood_panel", &p);
	CHECK_RGB(p, b * (1 - 0.4 / 4), b * (0.78 - 0.42 / 4), b * (0.5 - 0.34 / 4), 1e-9);
	/* the next row is shifted by 1.7: (2, 1.5, 0.5) is board j = 1, k = 0 */
	b = 0.75 + 0.25 * nz.perm[nz.perm[nz.perm[1]]] / 255.0;
	p = blk(2, 1.5, 0.5, 1, 1, 1);
	run("wood_panel", &p);
	CHECK_NEAR(p.out[0], b * 0.9, 1e-9);
	/* a board end: u / 4 = (2.3 + 1.7) / 4 = 1 exactly */
	p = blk(2.3, 1.5, 0.5, 1, 1, 1);
	run("wood_panel", &p);
	CHECK_NEAR(p.out[1], 0.25, 1e-12);
}

TEST(material_moon)
{
	/* an integer point: no crater reaches a cell corner, fbm = noise = 0 */
	px_shader_param p = blk(3, -2, 5, 1, 0.5, 0.25);
	run("moon", &p);
	CHECK_RGB(p, 0.82, 0.5 * 0.82 * 0.98, 0.25 * 0.82 * 0.95, 1e-12);
	CHECK_NEAR(p.normal[2], 1, 1e-12);
	/* a crater of octave 0 in cell (i, 0, 0) whose centre lies in crater-free
	 * cells of octaves 1 and 2: bowl factor 0.75 at the centre */
	int tested = 0;
	for (int i = 0; i < 200 && tested < 3; i++) {
		int h = h3(i, 0, 0, 0);
		if (!(h & 1))
			continue;
		double c[3], R = 0.1 + 0.12 * nz.perm[h + 3] / 255.0;
		for (int k = 0; k < 3; k++)
			c[k] = (k == 0 ? i : 0) + 0.5 + 0.4 * (nz.perm[h + k] / 255.0 - 0.5);
		int free1 = !(h3((int)floor(2 * c[0]), (int)floor(2 * c[1]), (int)floor(2 * c[2]), 1) & 1);
		int free2 = !(h3((int)floor(4 * c[0]), (int)floor(4 * c[1]), (int)floor(4 * c[2]), 2) & 1);
		/* the rim point, R along +x: it must also lie in the same small cells */
		int same = floor(2 * c[0]) == floor(2 * (c[0] + R)) && floor(4 * c[0]) == floor(4 * (c[0] + R));
		if (!free1 || !free2 || !same)
			continue;
		double w = ss(0.05, 0.3, px_fbm(&nz, 0.6 * c[0], 0.6 * c[1], 0.6 * c[2], 1, 2, 4));
		double g = 0.82 + 0.1 * px_noise3(&nz, 6 * c[0], 6 * c[1], 6 * c[2]);
		p = blk(c[0], c[1], c[2], 1, 1, 1);
		run("moon", &p);
		CHECK_NEAR(p.out[0], 0.75 * (1 - 0.5 * w) * g, 1e-9);
		/* half way out (s = 0.5): bowl 0.75 + 0.25 (0.5 / 0.8)^2, the normal
		 * tilted towards the centre by 0.5 s = 0.25 */
		p = blk(c[0] + 0.5 * R, c[1], c[2], 1, 1, 1);
		run("moon", &p);
		CHECK_NEAR(p.normal[0], -0.25 / sqrt(1 + 0.25 * 0.25), 1e-9);
		CHECK_NEAR(p.normal[2], 1 / sqrt(1 + 0.25 * 0.25), 1e-9);
		/* the rim: factor 1.25 at s = 1 */
		double x = c[0] + R;
		w = ss(0.05, 0.3, px_fbm(&nz, 0.6 * x, 0.6 * c[1], 0.6 * c[2], 1, 2, 4));
		g = 0.82 + 0.1 * px_noise3(&nz, 6 * x, 6 * c[1], 6 * c[2]);
		p = blk(x, c[1], c[2], 1, 1, 1);
		run("moon", &p);
		CHECK_NEAR(p.out[0], 1.25 * (1 - 0.5 * w) * g, 1e-9);
		tested++;
	}
	CHECK(tested > 0);
	/* moon only scales: twice the colour in, twice the colour out */
	for (int i = 0; i < 50; i++) {
		px_shader_param a = blk(0.13 * i, 0.07 * i - 1, 0.3, 0.4, 0.4, 0.4), b2 = a;
		b2.out[0] = b2.out[1] = b2.out[2] = 0.8;
		run("moon", &a);
		run("moon", &b2);
		CHECK_NEAR(2 * a.out[1], b2.out[1], 1e-12);
		CHECK(a.out[0] <= 0.4 * 1.25 * 1.25 * 1.25 * 0.97);
	}
}

TEST(material_planet)
{
	/* (2, 0, 4): 1.5 in is integer, h = -0.05: ocean 1/8 of the way to deep */
	px_shader_param p = blk(2, 0, 4, 1, 1, 1);
	run("planet", &p);
	CHECK_RGB(p, 0.1 - 0.07 / 8, 0.35 - 0.27 / 8, 0.65 - 0.35 / 8, 1e-12);
	/* the pole: latitude 1, all ice */
	p = blk(0, 2, 0, 0.3, 0.2, 0.1);
	run("planet", &p);
	CHECK_RGB(p, 0.95, 0.95, 1, 1e-12);
	/* elsewhere: the height table at h = fbm(1.5 in) - 0.05, then ice */
	int icy = 0;
	for (int i = 0; i < 80; i++) {
		/* half the points near the equator, half at latitudes 0.7 .. 0.94 */
		double th = i < 40 ? 0.03 * i : asin(0.7 + 0.006 * (i - 40));
		double x = 1.3 * cos(th) * cos(0.1 * i), y = 1.3 * sin(th), z = 1.3 * cos(th) * sin(0.1 * i);
		double h = px_fbm(&nz, 1.5 * x, 1.5 * y, 1.5 * z, 0.8, 2, 6) - 0.05, want;
		if (h < 0)
			want = 0.1 + (0.03 - 0.1) * fmin(1, -h / 0.4);
		else if (h < 0.03)
			want = 0.75;
		else if (h < 0.3)
			want = 0.2 + 0.3 * (h - 0.03) / 0.27;
		else
			want = 0.5 + 0.45 * ss(0.4, 0.55, h);
		double lat = y / sqrt(x * x + y * y + z * z);
		double ice = ss(0.8, 0.9, lat + 0.08 * px_noise3(&nz, 3 * x, 3 * y, 3 * z));
		p = blk(x, y, z, 1, 1, 1);
		run("planet", &p);
		CHECK_NEAR(p.out[0], want + (0.95 - want) * ice, 1e-9);
		icy += ice > 0.1 && ice < 0.9;
	}
	CHECK(icy > 2);
}

/* Shaders that blend towards white: the result lies between out and 1,
 * and an integer point (where the density is 0) leaves out alone. */
static void white_blend(const char *name, double x, double y, double z)
{
	px_shader_param p = blk(x, y, z, 0.2, 0.4, 0.6);
	run(name, &p);
	CHECK_RGB(p, 0.2, 0.4, 0.6, 1e-12);
	for (int i = 0; i < 200; i++) {
		p = blk(0.037 * i, 0.011 * i, -0.023 * i, 0.2, 0.4, 0.6);
		run(name, &p);
		CHECK(p.out[0] >= 0.2 - 1e-12 && p.out[0] <= 1 + 1e-12);
		CHECK(p.out[2] >= 0.6 - 1e-12 && p.out[2] <= 1 + 1e-12);
		CHECK_EQ_INT(p.add[0] == 0 && p.add[1] == 0 && p.add[2] == 0, 1);
	}
}

TEST(material_clouds)
{
	white_blend("cloud", 2, 2, 2);
	white_blend("planetclouds", 1, 1, 1);
	white_blend("cloud2", 2, 2, 1);
	/* cloud at a general point */
	double x = 0.37, y = 0.21, z = -0.52;
	double t = 0.85 * ss(0.05, 0.45, px_fbm(&nz, 1.5 * x, 4.5 * y, 1.5 * z, 0.5, 2, 5));
	px_shader_param p = blk(x, y, z, 0, 0.5, 1);
	run("cloud", &p);
	CHECK_RGB(p, t, 0.5 + 0.5 * t, 1, 1e-12);
	/* planetclouds */
	int seen = 0;
	for (int i = 0; i < 100; i++) {
		x = 0.05 * i; y = 0.3 - 0.01 * i; z = 0.5;
		t = 0.9 * ss(0.05, 0.35, px_fbm(&nz, 2 * x, 5 * y, 2 * z, 0.5, 2, 6));
		p = blk(x, y, z, 0, 0, 0);
		run("planetclouds", &p);
		CHECK_NEAR(p.out[1], t, 1e-12);
		seen += t > 0.3;
	}
	CHECK(seen > 0);
	/* cloud2: turbulence-shaded grey */
	seen = 0;
	for (int i = 0; i < 100; i++) {
		x = 0.05 * i; y = -0.2; z = 0.03 * i;
		double c = px_turbulence(&nz, 2 * x, 2 * y, 2 * z, 5);
		t = 0.95 * ss(0.2, 0.45, c + 0.3 * px_noise3(&nz, 0.5 * x, 0.5 * y, 0.5 * z + 0.5));
		double v = 0.7 + 0.3 * ss(0.2, 0.8, c);
		p = blk(x, y, z, 0, 0, 0);
		run("cloud2", &p);
		CHECK_NEAR(p.out[0], t * v, 1e-12);
		CHECK_NEAR(p.out[2], t * fmin(1, 1.02 * v), 1e-12);
		seen += t > 0.5;
	}
	CHECK(seen > 0);
}

TEST(material_stars)
{
	/* an integer point: darkened, nothing added */
	px_shader_param p = blk(4, -3, 7, 1, 0.5, 0.2);
	p.add[0] = 0.01;
	run("stars", &p);
	CHECK_RGB(p, 0.15, 0.075, 0.03, 1e-15);
	CHECK_NEAR(p.add[0], 0.01, 0);
	CHECK_NEAR(p.add[1], 0, 0);
	/* the centre of a star of cell (i, 2, 3): add = b (1, 1, 0.9) */
	int tested = 0;
	for (int i = 0; i < 40 && tested < 4; i++) {
		int h = h3(i, 2, 3, 0);
		if (!(h & 1))
			continue;
		double c[3] = { i, 2, 3 };
		for (int k = 0; k < 3; k++)
			c[k] = (c[k] + 0.3 + 0.4 * nz.perm[h + k] / 255.0) / 8;
		double b = 0.5 + 0.7 * nz.perm[h + 3] / 255.0;
		p = blk(c[0], c[1], c[2], 1, 1, 1);
		run("stars", &p);
		CHECK_NEAR(p.add[0], b, 1e-9);
		CHECK_NEAR(p.add[2], 0.9 * b, 1e-9);
		/* half the radius (0.3 / 8) away: b (1 - 1/4) */
		p = blk(c[0] + 0.15 / 8, c[1], c[2], 1, 1, 1);
		run("stars", &p);
		CHECK_NEAR(p.add[1], 0.75 * b, 1e-9);
		/* near the edge, s = 0.95: b (1 - 0.9025); beyond it nothing */
		p = blk(c[0], c[1] - 0.285 / 8, c[2], 1, 1, 1);
		run("stars", &p);
		CHECK_NEAR(p.add[0], b * (1 - 0.9025), 1e-9);
		double dz = nz.perm[h + 2] < 128 ? 0.305 : -0.305;   /* towards the cell's middle */
		p = blk(c[0], c[1], c[2] + dz / 8, 1, 1, 1);
		run("stars", &p);
		CHECK_NEAR(p.add[0], 0, 0);
		tested++;
	}
	CHECK(tested > 0);
	/* stars only adds: add never shrinks, out is always 0.15 of itself */
	int lit = 0;
	for (int i = 0; i < 4000; i++) {
		p = blk(0.0137 * i, 0.51 + 0.0071 * i, -0.0093 * i, 0.6, 0.6, 0.6);
		p.add[0] = p.add[1] = p.add[2] = 0.05;
		run("stars", &p);
		CHECK(p.add[0] >= 0.05 && p.add[2] >= 0.05);
		CHECK_NEAR(p.out[1], 0.09, 1e-15);
		lit += p.add[0] > 0.05;
	}
	CHECK(lit > 10 && lit < 1000);
}

TEST(material_warp)
{
	/* integer points stay put */
	px_shader_param p = blk(3, 4, -5, 0.5, 0.5, 0.5);
	run("warp", &p);
	CHECK_NEAR(p.in[0], 3, 1e-12);
	CHECK_NEAR(p.in[2], -5, 1e-12);
	/* elsewhere in += 0.4 fbm(in + offset); nothing else changes */
	int moved = 0;
	for (int i = 0; i < 50; i++) {
		double x = 0.1 + 0.07 * i, y = 0.33, z = -0.2 * i;
		px_shader_param a = blk(x, y, z, 0.3, 0.6, 0.9);
		a.add[1] = 0.2;
		px_shader_param before = a;
		run("warp", &a);
		CHECK_NEAR(a.in[0], x + 0.4 * px_fbm(&nz, x + 17, y, z, 0.5, 2, 3), 1e-12);
		CHECK_NEAR(a.in[1], y + 0.4 * px_fbm(&nz, x, y + 31, z, 0.5, 2, 3), 1e-12);
		CHECK_NEAR(a.in[2], z + 0.4 * px_fbm(&nz, x, y, z + 47, 0.5, 2, 3), 1e-12);
		moved += fabs(a.in[0] - x) > 0.01;
		CHECK(!memcmp(a.out, before.out, sizeof a.out));
		CHECK(!memcmp(a.normal, before.normal, sizeof a.normal));
		CHECK(!memcmp(a.add, before.add, sizeof a.add));
		CHECK(!memcmp(a.pt, before.pt, sizeof a.pt));
		CHECK(!memcmp(a.xform, before.xform, sizeof a.xform));
	}
	CHECK(moved > 10);
	/* a shader after warp sees the moved point: warp then checker */
	lattice();
	for (int i = 0; i < 50; i++) {
		px_shader_param a = blk(0.5 + 0.09 * i, 0.45, 0.2, 1, 1, 1);
		run("warp", &a);
		double w[3] = { a.in[0], a.in[1], a.in[2] };
		run("checker", &a);
		int odd = ((int)floor(w[0]) + (int)floor(w[1]) + (int)floor(w[2])) & 1;
		CHECK_NEAR(a.out[0], odd ? 0.2 : 1, 1e-12);
	}
}

TEST(material_terrain)
{
	static const struct { double y, r, g, b; } t[] = {
		{ 0.3, 0.25, 0.55, 0.2 },   /* grass */
		{ 0.05, 0.85, 0.8, 0.55 },  /* sand */
		{ 0.8, 0.5, 0.45, 0.4 },    /* rock */
		{ 0.61, 0.5, 0.45, 0.4 },   /* rock, just above its edge */
		{ 0.59, 0.25, 0.55, 0.2 },  /* grass, just below */
		{ 0.1, 0.25, 0.55, 0.2 },   /* grass from 0.1 */
		{ 0.099, 0.85, 0.8, 0.55 }, /* sand below */
		{ 0, 0.1, 0.3, 0.7 },       /* sea level is water (a flat sbfast sea) */
		{ 1e-9, 0.85, 0.8, 0.55 },  /* sand above it */
		{ 0.999, 0.5, 0.45, 0.4 },  /* rock below 1 */
		{ 1, 0.95, 0.95, 1 },       /* snow from 1 */
		{ 2, 0.95, 0.95, 1 },       /* snow */
		{ -0.5, 0.065, 0.2, 0.525 }, /* water half way to deep */
		{ -3, 0.03, 0.1, 0.35 },    /* deep */
	};
	for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
		px_shader_param p = blk(0.37, t[i].y, -0.61, 0.5, 1, 0.8);
		run("terrain", &p);
		CHECK_RGB(p, 0.5 * t[i].r, t[i].g, 0.8 * t[i].b, 1e-12);
	}
	/* terrain2: flat ground keeps the band, a cliff is rock; water stays water */
	px_shader_param p = blk(0.37, 0.3, -0.61, 1, 1, 1);
	p.normal[2] = 0; p.normal[1] = 1;
	run("terrain2", &p);
	CHECK_RGB(p, 0.25, 0.55, 0.2, 1e-12);
	p = blk(0.37, 0.3, -0.61, 1, 1, 1);
	p.normal[2] = 0; p.normal[0] = 1;
	run("terrain2", &p);
	CHECK_RGB(p, 0.5, 0.45, 0.4, 1e-12);
	p = blk(0.37, 2, -0.61, 1, 1, 1);
	p.normal[2] = 0; p.normal[1] = -1;
	run("terrain2", &p);
	CHECK_RGB(p, 0.95, 0.95, 1, 1e-12);
	p = blk(0.37, 2, -0.61, 1, 1, 1);
	p.normal[2] = sqrt(0.75); p.normal[1] = 0.5;   /* 60 degrees: too steep for snow */
	run("terrain2", &p);
	CHECK_RGB(p, 0.5, 0.45, 0.4, 1e-12);
	p = blk(0.37, -0.5, -0.61, 1, 1, 1);
	p.normal[2] = 0; p.normal[0] = 1;
	run("terrain2", &p);
	CHECK_NEAR(p.out[2], 0.525, 1e-12);
	/* the local y axis is found through xform: rotated 90 degrees about
	 * x, local y is eye z, so normal +z is flat ground */
	p = blk(0.37, 0.3, -0.61, 1, 1, 1);
	memset(p.xform, 0, sizeof p.xform);
	p.xform[0][0] = 1; p.xform[2][1] = 1; p.xform[1][2] = -1; p.xform[3][3] = 1;
	run("terrain2", &p);
	CHECK_NEAR(p.out[1], 0.55, 1e-12);
	/* terrain3 at integer points: the band edge unmoved (sea level is
	 * water), speckle 0.9 */
	p = blk(1, 0, 2, 1, 1, 1);
	run("terrain3", &p);
	CHECK_RGB(p, 0.9 * 0.1, 0.9 * 0.3, 0.9 * 0.7, 1e-12);
	p = blk(0, 1, 3, 1, 1, 1);
	run("terrain3", &p);
	CHECK_RGB(p, 0.9 * 0.95, 0.9 * 0.95, 0.9, 1e-12);
	/* elsewhere the edge moves by 0.15 fbm(3 in) */
	int differs = 0;
	for (int i = 0; i < 200; i++) {
		double x = 0.013 * i, y = 0.1 + 0.0005 * i, z = 0.3;
		double a = y + 0.15 * px_fbm(&nz, 3 * x, 3 * y, 3 * z, 0.5, 2, 4);
		double band = a < 0 ? -1 : a < 0.1 ? 0.85 : a < 0.6 ? 0.25 : 0.5;
		double sp = 0.9 + 0.1 * px_noise3(&nz, 20 * x, 20 * y, 20 * z);
		p = blk(x, y, z, 1, 1, 1);
		run("terrain3", &p);
		if (band > 0)
			CHECK_NEAR(p.out[0], band * sp, 1e-12);
		differs += (y < 0.1) != (a < 0.1);
	}
	CHECK(differs > 0);
}

TEST(material_planet2)
{
	/* (2, 0, 0): latitude 0, fbm 0: half way between cream and rust; the
	 * storm faces +z, so not here */
	px_shader_param p = blk(2, 0, 0, 1, 1, 1);
	run("planet2", &p);
	CHECK_RGB(p, 0.825, 0.625, 0.425, 1e-12);
	/* the storm's centre: latitude -0.33 on the side facing +z */
	double uy = -0.33, uz = sqrt(1 - uy * uy), x = 0, y = 2 * uy, z = 2 * uz;
	double t = 0.5 + 0.5 * sin(14 * uy + 2 * px_fbm(&nz, 2 * x, 2 * y, 2 * z, 0.5, 2, 4));
	p = blk(x, y, z, 1, 1, 1);
	run("planet2", &p);
	CHECK_NEAR(p.out[0], 0.8 * (0.95 - 0.25 * t), 1e-12);
	CHECK_NEAR(p.out[2], 0.15 * (0.65 - 0.45 * t), 1e-12);
	/* bands: the colour changes with latitude */
	double lo = 1, hi = 0;
	for (int i = -20; i <= 20; i++) {
		p = blk(-1, 0.05 * i, -0.3, 1, 1, 1);
		run("planet2", &p);
		lo = fmin(lo, p.out[1]);
		hi = fmax(hi, p.out[1]);
	}
	CHECK(hi - lo > 0.3);
}

TEST(material_caves)
{
	/* integer points: rock colour times 0.8 (r = 0, no streak, dry) */
	px_shader_param p = blk(1, 2, -1, 1, 1, 1);
	run("cave_ceiling", &p);
	CHECK_RGB(p, 0.42 * 0.8, 0.38 * 0.8, 0.34 * 0.8, 1e-12);
	p = blk(5, 5, 10, 1, 1, 1);
	run("cave_floor", &p);
	CHECK_RGB(p, 0.5 * 0.8, 0.42 * 0.8, 0.32 * 0.8, 1e-9);
	CHECK_NEAR(p.add[0], 0, 1e-12);
	/* general points of the ceiling: the formula, and a bumped unit normal */
	int bent = 0, streak = 0;
	for (int i = 0; i < 200; i++) {
		double x = 0.021 * i, y = 0.4, z = 0.013 * i - 1;
		double r = px_fbm(&nz, 2 * x, 2 * y, 2 * z, 0.6, 2, 5);
		double st = ss(0.25, 0.45, px_turbulence(&nz, 3 * x, 0, 3 * z, 3));
		p = blk(x, y, z, 1, 1, 1);
		run("cave_ceiling", &p);
		CHECK_NEAR(p.out[0], 0.42 * (0.8 + 0.5 * r) * (1 - 0.75 * st), 1e-12);
		double l = sqrt(p.normal[0] * p.normal[0] + p.normal[1] * p.normal[1] + p.normal[2] * p.normal[2]);
		CHECK_NEAR(l, 1, 1e-12);
		bent += p.normal[2] < 0.999;
		streak += st > 0.5;
	}
	CHECK(bent > 100);
	CHECK(streak > 0);
	/* the floor: a puddle (fbm(1.2 in) < -0.15) is dark, glossy and flat */
	int puddles = 0;
	for (int i = 0; i < 2000 && puddles < 5; i++) {
		double x = 0.017 * i, y = 0.2, z = 0.011 * i;
		double f = px_fbm(&nz, 1.2 * x, 1.2 * y, 1.2 * z, 0.5, 2, 3);
		if (!(f < -0.16))
			continue;
		double r = px_fbm(&nz, 2 * x, 2 * y, 2 * z, 0.6, 2, 5);
		p = blk(x, y, z, 1, 1, 1);
		run("cave_floor", &p);
		CHECK_NEAR(p.out[1], 0.42 * (0.8 + 0.5 * r) * 0.3, 1e-12);
		CHECK_NEAR(p.add[2], 0.09, 1e-12);
		CHECK_NEAR(p.normal[2], 1, 0);
		puddles++;
	}
	CHECK(puddles > 0);
}

TEST(material_contour)
{
	/* the line colour exactly at whole y, untouched half way */
	px_shader_param p = blk(0.3, 1, 0.7, 0.9, 0.9, 0.9);
	run("contour", &p);
	CHECK_RGB(p, 0.25, 0.12, 0.05, 1e-15);
	p = blk(0.3, -7, 0.7, 0.9, 0.9, 0.9);
	run("contour", &p);
	CHECK_RGB(p, 0.25, 0.12, 0.05, 1e-15);
	p = blk(0.3, 0.5, 0.7, 0.9, 0.8, 0.7);
	run("contour", &p);
	CHECK_RGB(p, 0.9, 0.8, 0.7, 0);
	p = blk(0.3, 3.5, 0.7, 0.9, 0.8, 0.7);
	run("contour", &p);
	CHECK_RGB(p, 0.9, 0.8, 0.7, 0);
	/* 0.04 from a line: outside an ordinary line (w 0.03), inside an index
	 * line (w 0.06, y = 5): blend 1 - S(0.03, 0.06, 0.04) */
	p = blk(0, 1.04, 0, 0.9, 0.8, 0.7);
	run("contour", &p);
	CHECK_RGB(p, 0.9, 0.8, 0.7, 0);
	p = blk(0, 5.04, 0, 0.9, 0.8, 0.7);
	run("contour", &p);
	double u = (0.04 - 0.03) / 0.03, t = 1 - u * u * (3 - 2 * u);
	CHECK_NEAR(p.out[0], 0.9 + (0.25 - 0.9) * t, 1e-9);
	/* an ordinary line 0.02 away: blend 1 - S(0.015, 0.03, 0.02) */
	p = blk(0, 2.98, 0, 0.9, 0.8, 0.7);
	run("contour", &p);
	u = (0.02 - 0.015) / 0.015;
	t = 1 - u * u * (3 - 2 * u);
	CHECK_NEAR(p.out[2], 0.7 + (0.05 - 0.7) * t, 1e-9);
	/* within half a width the line is solid */
	p = blk(0, -2.014, 0, 0.9, 0.8, 0.7);
	run("contour", &p);
	CHECK_NEAR(p.out[1], 0.12, 1e-15);
}

TEST(material_carpet)
{
	/* the origin: motif corner = border blue; warp thread edge, shade 0.6 */
	px_shader_param p = blk(0, 0, 0, 1, 1, 1);
	run("carpet", &p);
	CHECK_RGB(p, 0.06, 0.09, 0.24, 1e-12);
	/* (1, 1): the motif centre, gold */
	p = blk(1, 1, 0, 1, 1, 1);
	run("carpet", &p);
	CHECK_RGB(p, 0.6 * 0.85, 0.6 * 0.65, 0.6 * 0.2, 1e-12);
	/* half a thread along x: warp on top (6 + 6 even), shade 1, fuzz from noise */
	double x = 1 + 1.0 / 12, f = 1 + 0.08 * px_noise3(&nz, 40 * x, 40, 0);
	p = blk(x, 1, 0, 1, 1, 1);
	run("carpet", &p);
	CHECK_NEAR(p.out[0], 0.85 * f, 1e-12);
	/* one thread on (7 + 6 odd): the weft is on top, at its edge: 0.6 */
	x = 1 + 1.0 / 6 + 1.0 / 12;
	f = 1 + 0.08 * px_noise3(&nz, 40 * x, 40, 0);
	p = blk(x, 1, 0, 1, 1, 1);
	run("carpet", &p);
	double X = x / 2 - floor(x / 2) - 0.5, D = fabs(X);
	CHECK(D < 0.15);
	CHECK_NEAR(p.out[0], 0.6 * 0.85 * f, 1e-12);
	/* the border: max(|X|, |Y|) > 0.44, here X = 0.45 (x = 1.9), Y = 0
	 * (y = 1), on a warp thread edge (a = 11.4, b = 6: odd, weft, 0.6) */
	p = blk(1.9, 1, 0, 1, 1, 1);
	f = 1 + 0.08 * px_noise3(&nz, 40 * 1.9, 40, 0);
	run("carpet", &p);
	CHECK_NEAR(p.out[2], 0.4 * 0.6 * f, 1e-12);
	p = blk(1.86, 1, 0, 1, 1, 1);   /* X = 0.43: red */
	run("carpet", &p);
	CHECK(p.out[0] > 5 * p.out[2]);
	/* the pattern repeats every 2 units */
	px_shader_param a = blk(0.3, 0.7, 0, 1, 1, 1), b = blk(2.3, -1.3, 0, 1, 1, 1);
	run("carpet", &a);
	run("carpet", &b);
	double fa = 1 + 0.08 * px_noise3(&nz, 12, 28, 0), fb = 1 + 0.08 * px_noise3(&nz, 92, -52, 0);
	CHECK_NEAR(a.out[0] / fa, b.out[0] / fb, 1e-9);
}

TEST(material_all_finite_unit_normals)
{
	static const double v[] = { 0, -0.0, 1e300, -1e300, 4.9e-324, -2.2e-308, DBL_MIN, 1e15, -3e9, 0.5, -1.75,
		                    123.456, DBL_MAX, -DBL_MAX };
	const int nv = (int)(sizeof v / sizeof v[0]);
	lattice();
	for (int s = 0; s < NNAMES; s++) {
		const px_shader_def *d = px_shader_lookup(names[s]);
		CHECK(d != NULL);
		if (!d)
			continue;
		int bad = 0;
		for (int i = 0; i < nv; i++)
			for (int j = 0; j < nv; j++)
				for (int k = 0; k < nv; k += 3) {
					px_shader_param p = blk(v[i], v[j], v[(k + i) % nv], 0.7, 0.6, 0.5);
					/* a tilted normal and a rotating xform */
					p.normal[0] = 0.6; p.normal[1] = 0; p.normal[2] = 0.8;
					p.xform[0][0] = 0.8; p.xform[0][2] = -0.6; p.xform[2][0] = 0.6; p.xform[2][2] = 0.8;
					d->fn(&p);
					double l = 0;
					for (int c = 0; c < 3; c++) {
						bad += !isfinite(p.out[c]) || !isfinite(p.add[c]) || !isfinite(p.normal[c]) || !isfinite(p.in[c]);
						l += p.normal[c] * p.normal[c];
					}
					bad += !(fabs(l - 1) < 1e-9);
				}
		if (bad)
			fprintf(stderr, "# %s: %d non-finite or non-unit results\n", names[s], bad);
		CHECK_EQ_INT(bad, 0);
	}
	/* and the same shader twice on the same block gives the same answer */
	for (int s = 0; s < NNAMES; s++) {
		const px_shader_def *d = px_shader_lookup(names[s]);
		if (!d)
			continue;
		px_shader_param a = blk(0.321, -0.654, 0.987, 0.5, 0.5, 0.5), b = a;
		d->fn(&a);
		d->fn(&b);
		CHECK(!memcmp(&a, &b, sizeof a));
	}
}
