/* tests: libpx filter (kernels, convolution, edge mask, reduction) and the filter-file parser */
#include <stdlib.h>
#include <string.h>

#include "filter.h"
#include "unit.h"

/* The default kernel, computed here from its formula. */
static double gauss_ref(int i, int j)
{
	double s = 0;
	for (int a = -3; a <= 3; a++)
		for (int b = -3; b <= 3; b++)
			s += exp(-(a * a + b * b) / 2.0);
	return exp(-(i * i + j * j) / 2.0) / s;
}

/* Independent naive convolution with renormalisation at the borders. */
static double conv_ref(const px_filter *f, const float *in, int w, int h, int x, int y)
{
	int r = f->n / 2;
	double s = 0, ws = 0;
	for (int i = 0; i < f->n; i++)
		for (int j = 0; j < f->n; j++) {
			int sx = x + j - r, sy = y + i - r;
			if (sx < 0 || sy < 0 || sx >= w || sy >= h)
				continue;
			s += f->w[i * f->n + j] * in[sy * w + sx];
			ws += f->w[i * f->n + j];
		}
	return s / ws;
}

static unsigned long long rng = 12345;
static float rnd(void)
{
	rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
	return (float)((rng >> 11) * (1.0 / 9007199254740992.0));
}

static int parse(const char *text, px_filter *f, px_error *err)
{
	return px_filter_parse(text, strlen(text), "t.flt", f, err);
}

TEST(filter_default_is_the_normalised_7x7_gaussian)
{
	px_filter f;
	px_filter_gauss7(&f);
	CHECK_EQ_INT(f.n, 7);
	CHECK(f.sep);
	double s = 0;
	for (int i = 0; i < 7; i++)
		for (int j = 0; j < 7; j++) {
			CHECK_NEAR(f.w[i * 7 + j], gauss_ref(i - 3, j - 3), 1e-15);
			CHECK_NEAR(f.w[i * 7 + j], f.col[i] * f.row[j], 1e-15);
			s += f.w[i * 7 + j];
		}
	CHECK_NEAR(s, 1, 1e-14);
}

TEST(filter_white_pixel_reproduces_the_kernel)
{
	enum { W = 17, H = 15, CX = 8, CY = 7 };
	px_filter f;
	px_filter_gauss7(&f);
	float in[W * H] = { 0 }, o1[W * H], o2[W * H];
	in[CY * W + CX] = 1;
	px_filter_plane(&f, in, o1, W, H, NULL, 0);
	CHECK(px_filter_plane_sep(&f, in, o2, W, H, NULL, 0));
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			int dx = x - CX, dy = y - CY;
			double want = abs(dx) <= 3 && abs(dy) <= 3 ? gauss_ref(dy, dx) : 0;
			CHECK_NEAR(o1[y * W + x], want, 1e-7);
			CHECK_NEAR(o2[y * W + x], want, 1e-7);
		}
}

TEST(filter_constant_image_stays_constant_at_borders)
{
	px_filter g, e, big;
	px_error err;
	px_filter_gauss7(&g);
	CHECK(parse("3\n0.05 0.05 0.05\n0.05 0.60 0.05\n0.05 0.05 0.05\n", &e, &err));
	double w5[25];
	for (int k = 0; k < 25; k++)
		w5[k] = 1 + (k * 7) % 5;   /* positive, not separable */
	CHECK(px_filter_set(&big, 5, w5, &err));
	const px_filter *fs[3] = { &g, &e, &big };
	int sizes[3][2] = { { 9, 7 }, { 3, 2 }, { 1, 1 } };
	for (int s = 0; s < 3; s++) {
		int w = sizes[s][0], h = sizes[s][1];
		float in[63], o[63];
		for (int k = 0; k < w * h; k++)
			in[k] = 0.37f;
		for (int fi = 0; fi < 3; fi++) {
			px_filter_plane(fs[fi], in, o, w, h, NULL, 0);
			for (int k = 0; k < w * h; k++)
				CHECK_NEAR(o[k], 0.37, 1e-6);
			if (fs[fi]->sep) {
				CHECK(px_filter_plane_sep(fs[fi], in, o, w, h, NULL, 0));
				for (int k = 0; k < w * h; k++)
					CHECK_NEAR(o[k], 0.37, 1e-6);
			}
		}
	}
}

TEST(filter_borders_drop_outside_weights_and_renormalise)
{
	px_filter e;
	px_error err;
	CHECK(parse("3  0.05 0.05 0.05  0.05 0.60 0.05  0.05 0.05 0.05", &e, &err));
	CHECK(!e.sep);
	float in[4] = { 1, 2, 3, 4 }, o[4];   /* 2x2: a b / c d */
	px_filter_plane(&e, in, o, 2, 2, NULL, 0);
	/* each corner sees itself (0.6) and three neighbours (0.05 each) */
	CHECK_NEAR(o[0], (0.6 * 1 + 0.05 * (2 + 3 + 4)) / 0.75, 1e-6);
	CHECK_NEAR(o[3], (0.6 * 4 + 0.05 * (1 + 2 + 3)) / 0.75, 1e-6);
}

TEST(filter_separable_path_equals_plain_path)
{
	enum { W = 37, H = 23 };
	px_filter f;
	px_filter_gauss7(&f);
	float in[W * H], o1[W * H], o2[W * H];
	unsigned char mask[W * H];
	for (int k = 0; k < W * H; k++) {
		in[k] = rnd() * 4 - 1;
		mask[k] = rnd() < 0.3 ? 2 : 1;
	}
	px_filter_plane(&f, in, o1, W, H, NULL, 0);
	CHECK(px_filter_plane_sep(&f, in, o2, W, H, NULL, 0));
	for (int k = 0; k < W * H; k++) {
		CHECK_NEAR(o1[k], o2[k], 1e-6);
		CHECK_NEAR(o1[k], conv_ref(&f, in, W, H, k % W, k / W), 1e-6);
	}
	px_filter_plane(&f, in, o1, W, H, mask, 2);
	CHECK(px_filter_plane_sep(&f, in, o2, W, H, mask, 2));
	for (int k = 0; k < W * H; k++) {
		double want = mask[k] & 2 ? conv_ref(&f, in, W, H, k % W, k / W) : in[k];
		CHECK_NEAR(o1[k], want, 1e-6);
		CHECK_NEAR(o2[k], want, 1e-6);
	}
	/* a separable kernel read from a file takes the fast path too */
	double w3[9] = { 1, 2, 1, 2, 4, 2, 1, 2, 1 };
	px_filter s3;
	px_error err;
	CHECK(px_filter_set(&s3, 3, w3, &err));
	CHECK(s3.sep);
	px_filter_plane(&s3, in, o1, W, H, NULL, 0);
	CHECK(px_filter_plane_sep(&s3, in, o2, W, H, NULL, 0));
	for (int k = 0; k < W * H; k++)
		CHECK_NEAR(o1[k], o2[k], 1e-6);
}

/* A frame whose R is a vertical black/white step, B the opposite step
 * and G constant; -ae filters exactly where the test's own Laplacian
 * mask says, and A where any colour channel was. */
TEST(filter_edges_follow_the_laplacian_rule)
{
	enum { W = 10, H = 6 };
	px_error err;
	px_filter f;
	px_filter_gauss7(&f);
	for (int plain = 0; plain < 2; plain++) {
		px_raster *r = px_raster_new(W, H, "R G B A Z", &err);
		float *R = px_raster_plane(r, "R"), *G = px_raster_plane(r, "G"), *B = px_raster_plane(r, "B");
		float *A = px_raster_plane(r, "A"), *Z = px_raster_plane(r, "Z");
		for (int y = 0; y < H; y++)
			for (int x = 0; x < W; x++) {
				int k = y * W + x;
				R[k] = x >= 5;
				B[k] = x < 5;
				G[k] = 0.5f;
				A[k] = x < 3 ? 0.5f : 1;
				Z[k] = (float)(x + 1);
			}
		float in[5][W * H];
		for (int p = 0; p < 5; p++)
			memcpy(in[p], r->plane[p].data, sizeof in[p]);
		size_t count = 0;
		CHECK(px_filter_raster(r, &f, 1, plain, &count, &err));
		int expect_count = 0;
		for (int y = 0; y < H; y++)
			for (int x = 0; x < W; x++) {
				int k = y * W + x, anyc = 0;
				for (int c = 0; c < 3; c++) {
					const float *p = in[c];
					double v = p[k];
					double up = y ? p[k - W] : v, dn = y < H - 1 ? p[k + W] : v;
					double lf = x ? p[k - 1] : v, rt = x < W - 1 ? p[k + 1] : v;
					int m = 4 * v - up - dn - lf - rt > 0;
					anyc |= m;
					double want = m ? conv_ref(&f, p, W, H, x, y) : v;
					CHECK_NEAR(r->plane[c].data[k], want, 1e-6);
				}
				/* the step sits between x = 4 and x = 5 */
				CHECK_EQ_INT(anyc, x == 4 || x == 5);
				expect_count += anyc;
				double wa = anyc ? conv_ref(&f, in[3], W, H, x, y) : in[3][k];
				CHECK_NEAR(r->plane[3].data[k], wa, 1e-6);
				CHECK(r->plane[4].data[k] == in[4][k]);
			}
		CHECK_EQ_INT(count, expect_count);
		CHECK_EQ_INT(count, 2 * H);
		/* the filtered white edge pixel really changed */
		CHECK(r->plane[0].data[5] < 0.99f);
		px_raster_free(r);
	}
}

TEST(filter_whole_frame_leaves_z_and_other_planes)
{
	px_error err;
	px_filter f;
	px_filter_gauss7(&f);
	px_raster *r = px_raster_new(8, 8, "R A Z N", &err);
	for (int k = 0; k < 64; k++) {
		r->plane[0].data[k] = rnd();
		r->plane[1].data[k] = 1;
		r->plane[2].data[k] = (float)k;
		r->plane[3].data[k] = (float)(k % 3);
	}
	float R0[64];
	memcpy(R0, r->plane[0].data, sizeof R0);
	size_t count;
	CHECK(px_filter_raster(r, &f, 0, 0, &count, &err));
	CHECK_EQ_INT(count, 64);
	for (int k = 0; k < 64; k++) {
		CHECK_NEAR(r->plane[0].data[k], conv_ref(&f, R0, 8, 8, k % 8, k / 8), 1e-6);
		CHECK_NEAR(r->plane[1].data[k], 1, 1e-6);
		CHECK(r->plane[2].data[k] == (float)k);
		CHECK(r->plane[3].data[k] == (float)(k % 3));
	}
	px_raster_free(r);
}

TEST(filter_box_reduction_gives_block_means_and_z_minimum)
{
	enum { N = 2, W = 8, H = 6 };
	px_error err;
	px_raster *r = px_raster_new(W, H, "R G A Z ID", &err);
	r->samples = N;
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			int k = y * W + x;
			r->plane[0].data[k] = (x + y) % 2;              /* checker of stored pixels */
			r->plane[1].data[k] = ((x + y) % 2) * (1 + x);  /* a checker with varying height */
			r->plane[2].data[k] = 1;
			r->plane[3].data[k] = (float)((x * 7 + y * 3) % 5 + 1);
			r->plane[4].data[k] = (float)k;
		}
	px_raster *o = px_raster_reduce(r, PX_REDUCE_BOX, &err);
	CHECK(o != NULL);
	CHECK_EQ_INT(o->w, W / N);
	CHECK_EQ_INT(o->h, H / N);
	CHECK_EQ_INT(o->samples, 1);
	CHECK_EQ_INT(o->nplanes, 5);
	CHECK_STR(o->plane[4].name, "ID");
	for (int Y = 0; Y < H / N; Y++)
		for (int X = 0; X < W / N; X++) {
			double g = 0, zmin = 1e30;
			int at = -1;
			for (int a = 0; a < N; a++)
				for (int b = 0; b < N; b++) {
					int k = (Y * N + a) * W + X * N + b;
					g += r->plane[1].data[k];
					if (r->plane[3].data[k] < zmin) {
						zmin = r->plane[3].data[k];
						at = k;
					}
				}
			int K = Y * (W / N) + X;
			CHECK_NEAR(o->plane[0].data[K], 0.5, 1e-7);
			CHECK_NEAR(o->plane[1].data[K], g / (N * N), 1e-6);
			CHECK_NEAR(o->plane[2].data[K], 1, 1e-7);
			CHECK(o->plane[3].data[K] == (float)zmin);
			CHECK(o->plane[4].data[K] == (float)at);
		}
	px_raster_free(o);
	px_raster_free(r);
}

TEST(filter_gauss_reduction_matches_its_formula)
{
	enum { N = 2, W = 12, H = 8 };
	px_error err;
	px_raster *r = px_raster_new(W, H, "R A", &err);
	r->samples = N;
	for (int k = 0; k < W * H; k++) {
		r->plane[0].data[k] = rnd();
		r->plane[1].data[k] = 0.25f;
	}
	px_raster *o = px_raster_reduce(r, PX_REDUCE_GAUSS, &err);
	CHECK(o != NULL);
	for (int Y = 0; Y < H / N; Y++)
		for (int X = 0; X < W / N; X++) {
			/* output centre in stored pixels; sigma = N/2 stored pixels */
			double cx = (X + 0.5) * N, cy = (Y + 0.5) * N, s = 0, ws = 0;
			for (int y = 0; y < H; y++)
				for (int x = 0; x < W; x++) {
					double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
					if (fabs(dx) >= N || fabs(dy) >= N)
						continue;
					double wt = exp(-(dx * dx + dy * dy) / (2 * (N / 2.0) * (N / 2.0)));
					s += wt * r->plane[0].data[y * W + x];
					ws += wt;
				}
			CHECK_NEAR(o->plane[0].data[Y * (W / N) + X], s / ws, 1e-6);
			CHECK_NEAR(o->plane[1].data[Y * (W / N) + X], 0.25, 1e-7);
		}
	px_raster_free(o);
	px_raster_free(r);
}

TEST(filter_file_guide_example_parses)
{
	px_filter f;
	px_error err;
	CHECK(parse("3\n\n0.05 0.05 0.05\n0.05 0.60 0.05\n0.05 0.05 0.05\n", &f, &err));
	CHECK_EQ_INT(f.n, 3);
	CHECK_NEAR(f.w[4], 0.6, 1e-12);
	CHECK_NEAR(f.w[0], 0.05, 1e-12);
	/* weights are normalised to sum 1, comments are allowed */
	CHECK(parse("// box\n3 1 1 1 1 1 1 1 1 1\n", &f, &err));
	CHECK_NEAR(f.w[8], 1.0 / 9, 1e-12);
	CHECK(f.sep);
	CHECK(parse("1 5", &f, &err));
	CHECK_NEAR(f.w[0], 1, 0);
}

static void bad(const char *text, const char *msg)
{
	px_filter f;
	px_error err = { 0 };
	int ok = parse(text, &f, &err);
	CHECK(!ok);
	CHECK_EQ_INT(err.status, PX_EXIT_INPUT);
	if (!strstr(err.msg, msg)) {
		fprintf(stderr, "# message \"%s\" lacks \"%s\"\n", err.msg, msg);
		unit_failures++;
	}
}

TEST(filter_file_errors_name_line_and_column)
{
	bad("", "t.flt:1:1: empty filter file");
	bad("4\n1 1 1 1\n1 1 1 1\n1 1 1 1\n1 1 1 1\n", "t.flt:1:1: filter size 4 is even");
	bad("  65", "t.flt:1:3: filter size 65 is out of range");
	bad("0", "t.flt:1:1: filter size 0 is out of range");
	bad("3.0 1", "t.flt:1:1: filter size '3.0' is not a whole number");
	bad("three", "t.flt:1:1: filter size 'three'");
	bad("3\n1 1 1\n1 1\n", "t.flt:4:1: a 3x3 filter needs 9 weights, found only 5");
	bad("3\n1 1 1\n1 1 1\n1 1 1 0.5\n", "t.flt:4:7: a 3x3 filter has 9 weights, but '0.5' follows them");
	bad("3\n1 1 1\n1 x 1\n1 1 1\n", "t.flt:3:3: weight 5 of 9, 'x', is not a number");
	bad("3\n1 1 1\n1 nan 1\n1 1 1\n", "t.flt:3:3: weight 5 of 9, 'nan', is not a finite number");
	bad("1 inf", "t.flt:1:3: weight 1 of 1, 'inf', is not a finite number");
	bad("1 1e999", "t.flt:1:3: weight 1 of 1, '1e999', is not a finite number");
	bad("3\n1 -1 0\n0 0 0\n0 1 -1\n", "t.flt:1:1: filter weights add up to 0");
	bad("1 0", "t.flt:1:1: filter weights add up to 0");
	bad("#?PIXCON-STREAM 1\n", "t.flt:1:1: this is a pixcon stream, not a filter file");
	bad("3 1 1 1 1 { 1 1 1 1", "t.flt:1:11: weight 5 of 9, '{', is not a number");
}

TEST(filter_load_reports_a_missing_file)
{
	px_filter f;
	px_error err = { 0 };
	CHECK(!px_filter_load("/nonexistent/x.flt", &f, &err));
	CHECK_EQ_INT(err.status, PX_EXIT_INPUT);
	CHECK(strstr(err.msg, "/nonexistent/x.flt: No such file") != NULL);
}
