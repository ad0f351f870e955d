/*
 * d_scan.c - the rasterization driver: triangles and lines into the
 * z-buffered planes.
 *
 * Screen space is in pixels with (0,0) the top-left corner of the raster;
 * pixel (x,y) has its centre at (x+0.5, y+0.5). 1/z and every attribute
 * divided by z are linear in screen space; they are set up per triangle
 * in double and stepped across spans in float. The depth test is strict
 * (z < zbuf): on ties the surface drawn first stays.
 */
#include <math.h>

#include "render_local.h"

/* x where the edge p..q (p->y < q->y) crosses the scanline yc. Both
 * triangles sharing an edge evaluate this with the same endpoint order,
 * so the shared edge lands on the same x in both. */
static inline double edge_x(const d_vert *p, const d_vert *q, double yc)
{
	return p->x + (yc - p->y) * (q->x - p->x) / (q->y - p->y);
}

static inline float clampf(float v, float lo, float hi)
{
	return v < lo ? lo : v > hi ? hi : v;
}

/*
 * d_triangle - fill one triangle by the top-left rule: a pixel is drawn
 * when its centre lies inside, or on a left or top edge. In: screen
 * vertices in any order and winding; d->mode says how colour is made.
 * Degenerate (zero-area) triangles draw nothing. Out: R G B A Z written
 * where the depth test passes, d->pixels counted.
 */
void d_triangle(d_ctx *d, const d_vert *v0, const d_vert *v1, const d_vert *v2)
{
	const d_vert *a = v0, *b = v1, *c = v2, *t;
	if (b->y < a->y) { t = a; a = b; b = t; }
	if (c->y < a->y) { t = a; a = c; c = t; }
	if (c->y < b->y) { t = b; b = c; c = t; }
	double area = (b->x - a->x) * (c->y - a->y) - (c->x - a->x) * (b->y - a->y);
	if (!(fabs(area) > 1e-12))
		return;
	double ys = ceil(a->y - 0.5), ye = ceil(c->y - 0.5);
	if (ys < 0)
		ys = 0;
	if (ye > d->h)
		ye = d->h;
	if (!(ys < ye))
		return;

	/* plane gradients of q[0] = iz and q[1+k] = a[k] * iz */
	int na = d->mode == D_FLAT ? 0 : 3;
	double qa[4], qb[4], qc[4], gx[4], gy[4];
	qa[0] = a->iz; qb[0] = b->iz; qc[0] = c->iz;
	float lo[4], hi[4];
	for (int k = 0; k < na; k++) {
		qa[1 + k] = a->a[k] * a->iz;
		qb[1 + k] = b->a[k] * b->iz;
		qc[1 + k] = c->a[k] * c->iz;
		double mn = fmin(a->a[k], fmin(b->a[k], c->a[k])), mx = fmax(a->a[k], fmax(b->a[k], c->a[k]));
		lo[1 + k] = r_tofloat(mn);
		hi[1 + k] = r_tofloat(mx);
	}
	{
		double mn = fmin(a->iz, fmin(b->iz, c->iz)), mx = fmax(a->iz, fmax(b->iz, c->iz));
		lo[0] = (float)mn < FLT_MIN ? FLT_MIN : (float)mn;
		hi[0] = r_tofloat(mx);
		if (hi[0] < lo[0])
			hi[0] = lo[0];
	}
	double bay = b->y - a->y, cay = c->y - a->y, bax = b->x - a->x, cax = c->x - a->x;
	for (int k = 0; k <= na; k++) {
		double fb = qb[k] - qa[k], fc = qc[k] - qa[k];
		gx[k] = (fb * cay - fc * bay) / area;
		gy[k] = (bax * fc - cax * fb) / area;
	}
	float fgx[4];
	for (int k = 0; k <= na; k++)
		fgx[k] = (float)gx[k];

	const int w = d->w;
	const float *L = d->flat;
	long count = 0;
	for (int y = (int)ys; y < (int)ye; y++) {
		double yc = y + 0.5;
		double xa = edge_x(a, c, yc);
		double xb = yc < b->y ? edge_x(a, b, yc) : edge_x(b, c, yc);
		double xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
		double xs = ceil(xl - 0.5), xe = ceil(xr - 0.5);
		if (xs < 0)
			xs = 0;
		if (xe > w)
			xe = w;
		if (!(xs < xe))
			continue;
		int x0 = (int)xs, x1 = (int)xe;
		float q0[4];
		for (int k = 0; k <= na; k++)
			q0[k] = (float)(qa[k] + gx[k] * (x0 + 0.5 - a->x) + gy[k] * (yc - a->y));
		size_t row = (size_t)y * (size_t)w;
		float *zb = d->z + row, *R = d->r + row, *G = d->g + row, *B = d->b + row, *A = d->al + row;
		switch (d->mode) {
		case D_FLAT:
			for (int x = x0; x < x1; x++) {
				float i = (float)(x - x0);
				float iz = clampf(q0[0] + fgx[0] * i, lo[0], hi[0]);
				float z = 1.0f / iz;
				if (z < zb[x]) {
					zb[x] = z;
					R[x] = L[0];
					G[x] = L[1];
					B[x] = L[2];
					A[x] = 1.0f;
					count++;
				}
			}
			break;
		case D_COLOR:
			for (int x = x0; x < x1; x++) {
				float i = (float)(x - x0);
				float iz = clampf(q0[0] + fgx[0] * i, lo[0], hi[0]);
				float z = 1.0f / iz;
				if (z < zb[x]) {
					zb[x] = z;
					R[x] = clampf((q0[1] + fgx[1] * i) * z, lo[1], hi[1]);
					G[x] = clampf((q0[2] + fgx[2] * i) * z, lo[2], hi[2]);
					B[x] = clampf((q0[3] + fgx[3] * i) * z, lo[3], hi[3]);
					A[x] = 1.0f;
					count++;
				}
			}
			break;
		case D_PHONG: {
			const double invS = 1 / d->S;
			for (int x = x0; x < x1; x++) {
				float i = (float)(x - x0);
				float iz = clampf(q0[0] + fgx[0] * i, lo[0], hi[0]);
				float z = 1.0f / iz;
				if (z < zb[x]) {
					zb[x] = z;
					px_vec3 N = px_v3(clampf((q0[1] + fgx[1] * i) * z, lo[1], hi[1]),
					                  clampf((q0[2] + fgx[2] * i) * z, lo[2], hi[2]),
					                  clampf((q0[3] + fgx[3] * i) * z, lo[3], hi[3]));
					N = px_v3_norm(N);
					px_vec3 P = px_v3((x + 0.5 - d->cx) * invS * z, (d->cy - yc) * invS * z, z);
					double col[3];
					r_light_eval(d->light, d->surf, P, N, col);
					R[x] = r_tofloat(col[0]);
					G[x] = r_tofloat(col[1]);
					B[x] = r_tofloat(col[2]);
					A[x] = 1.0f;
					count++;
				}
			}
			break;
		}
		}
	}
	d->pixels += count;
}

static inline void plot(d_ctx *d, int x, int y, double iz)
{
	if (!(iz > 0))
		return;
	float z = r_tofloat(1 / iz);
	size_t i = (size_t)y * (size_t)d->w + (size_t)x;
	if (z * d->line_bias < d->z[i]) {
		d->z[i] = z;
		d->r[i] = d->line_rgb[0];
		d->g[i] = d->line_rgb[1];
		d->b[i] = d->line_rgb[2];
		d->al[i] = 1.0f;
		d->pixels++;
	}
}

/*
 * d_line - a 1-pixel line from a to b (screen vertices). Along the major
 * axis every pixel whose centre lies in [start, end) is drawn, in the
 * row (or column) the line crosses at that centre; 1/z is interpolated
 * linearly. Depth tested with z * d->line_bias < zbuf, in d->line_rgb.
 */
void d_line(d_ctx *d, const d_vert *a, const d_vert *b)
{
	double dx = b->x - a->x, dy = b->y - a->y;
	if (!isfinite(dx) || !isfinite(dy))
		return;
	if (fabs(dx) >= fabs(dy)) {
		if (dx < 0) {
			const d_vert *t = a; a = b; b = t;
			dx = -dx;
			dy = -dy;
		}
		double xs = ceil(a->x - 0.5), xe = ceil(b->x - 0.5);
		if (xs < 0)
			xs = 0;
		if (xe > d->w)
			xe = d->w;
		for (int x = (int)xs; x < (int)xe; x++) {
			double t = (x + 0.5 - a->x) / dx;
			double y = floor(a->y + t * dy);
			if (y < 0 || y >= d->h)
				continue;
			plot(d, x, (int)y, a->iz + t * (b->iz - a->iz));
		}
	} else {
		if (dy < 0) {
			const d_vert *t = a; a = b; b = t;
			dx = -dx;
			dy = -dy;
		}
		double ys = ceil(a->y - 0.5), ye = ceil(b->y - 0.5);
		if (ys < 0)
			ys = 0;
		if (ye > d->h)
			ye = d->h;
		for (int y = (int)ys; y < (int)ye; y++) {
			double t = (y + 0.5 - a->y) / dy;
			double x = floor(a->x + t * dx);
			if (x < 0 || x >= d->w)
				continue;
			plot(d, (int)x, y, a->iz + t * (b->iz - a->iz));
		}
	}
}
