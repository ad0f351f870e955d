/*
 * r_draw.c - the geometry pipeline for polygon lists: transform to eye
 * space, frustum-reject, cull back faces, shade, clip, project, and hand
 * triangles and lines to the driver.
 */
#include <stdlib.h>
#include <string.h>

#include "render_local.h"

/* The surface used when an object names no material: white and matte. */
static const px_surface default_surface = {
	{ 1, 1, 1 }, { 1, 1, 1 }, { 0, 0, 0 }, 1, { 0, 0, 0 }
};

/* Grow *p (elements of size bytes) to hold at least n. 0 on oom/overflow. */
int r_reserve(void **p, size_t *cap, size_t n, size_t size)
{
	if (n <= *cap)
		return 1;
	size_t c = *cap ? *cap : 64;
	while (c < n) {
		if (c > ((size_t)-1 / 2) / size)
			return 0;
		c *= 2;
	}
	void *q = realloc(*p, c * size);
	if (!q)
		return 0;
	*p = q;
	*cap = c;
	return 1;
}

/* Room for a polygon of n vertices and its clipped versions. */
static int reserve_poly(r_ctx *rc, uint32_t n)
{
	size_t need = (size_t)n + 8;
	if (need <= rc->cvcap)
		return 1;
	size_t cap = rc->cvcap;
	for (int i = 0; i < 3; i++) {
		cap = rc->cvcap;
		if (!r_reserve((void **)&rc->cv[i], &cap, need, sizeof(r_cvert)))
			return 0;
	}
	if (!r_reserve((void **)&rc->dv, &rc->dvcap, need, sizeof(d_vert)))
		return 0;
	rc->cvcap = cap;
	return 1;
}

/* Normal matrix of the 3x3 part of E: cofactors times sign(det), which is
 * det * (E^-1)^T and so maps local normals to eye-space normals (up to
 * length) even for singular or mirroring matrices. */
static void normal_matrix(const px_mat4 *E, double n[3][3])
{
	const double (*m)[4] = E->m;
	n[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
	n[0][1] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
	n[0][2] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
	n[1][0] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
	n[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
	n[1][2] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
	n[2][0] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
	n[2][1] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
	n[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
	double det = m[0][0] * n[0][0] + m[0][1] * n[0][1] + m[0][2] * n[0][2];
	double s = det < 0 ? -1 : 1;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			n[i][j] *= s;
}

static inline px_vec3 xform_normal(double n[3][3], const float *v)
{
	px_vec3 r = px_v3(n[0][0] * v[0] + n[0][1] * v[1] + n[0][2] * v[2],
	                  n[1][0] * v[0] + n[1][1] * v[1] + n[1][2] * v[2],
	                  n[2][0] * v[0] + n[2][1] * v[1] + n[2][2] * v[2]);
	return px_v3_norm(r);
}

/* Draw the edge a..b (eye space, outcodes ca cb) as a line. */
static void draw_edge(r_ctx *rc, const double *a, const double *b, unsigned ca, unsigned cb)
{
	if (ca & cb)
		return;
	double p[3], q[3];
	memcpy(p, a, sizeof p);
	memcpy(q, b, sizeof q);
	if (ca | cb) {
		double t0, t1;
		if (!r_clip_segment(&rc->cam, a, b, &t0, &t1))
			return;
		for (int j = 0; j < 3; j++) {
			p[j] = a[j] + t0 * (b[j] - a[j]);
			q[j] = a[j] + t1 * (b[j] - a[j]);
		}
		if (p[2] < rc->cam.near)
			p[2] = rc->cam.near;
		if (q[2] < rc->cam.near)
			q[2] = rc->cam.near;
	}
	d_vert va, vb;
	r_camera_project(&rc->cam, p, &va);
	r_camera_project(&rc->cam, q, &vb);
	d_line(&rc->d, &va, &vb);
}

static void draw_poly_edges(r_ctx *rc, const r_geom *g, uint32_t s, uint32_t n)
{
	for (uint32_t k = 0; k < n; k++) {
		uint32_t i = g->idx[s + k], j = g->idx[s + (k + 1) % n];
		draw_edge(rc, rc->eyev + 3 * (size_t)i, rc->eyev + 3 * (size_t)j, rc->outc[i], rc->outc[j]);
	}
}

/*
 * r_draw_geom - render one object's polygons.
 * In: g in local coordinates, rc's camera and light for the frame.
 * Out: pixels in rc->d's planes; rc->st->polygons counts polygons that
 * reached the rasterizer. Filled shade types cull back faces (front
 * normal pointing away from the eye); wfbw draws every edge. 0 with err
 * only when memory runs out.
 */
int r_draw_geom(r_ctx *rc, const r_geom *g, px_error *err)
{
	const r_camera *cam = &rc->cam;
	px_mat4 E = px_m4_mul(cam->view, g->M);
	double nm[3][3];
	normal_matrix(&E, nm);
	if (!r_reserve((void **)&rc->eyev, &rc->eyecap, 3 * (size_t)g->nverts, sizeof(double)) ||
	    !r_reserve((void **)&rc->outc, &rc->outcap, g->nverts, 1)) {
		px_seterr(err, PX_EXIT_IO, "out of memory for %lu vertices", (unsigned long)g->nverts);
		return 0;
	}
	unsigned char *oc = rc->outc;
	for (uint32_t i = 0; i < g->nverts; i++) {
		px_vec3 p = px_m4_point(&E, px_v3(g->verts[3 * i], g->verts[3 * i + 1], g->verts[3 * i + 2]));
		double *e = rc->eyev + 3 * (size_t)i;
		e[0] = p.x;
		e[1] = p.y;
		e[2] = p.z;
		oc[i] = (unsigned char)r_camera_outcode(cam, e);
	}

	int shade = g->shade;
	d_ctx *d = &rc->d;
	d->light = &rc->light;
	d->S = cam->S;
	d->cx = cam->cx;
	d->cy = cam->cy;
	d->line_rgb[0] = d->line_rgb[1] = d->line_rgb[2] = 1.0f;
	d->line_bias = shade == PX_SHADE_BW ? 1 - 1e-4 : 1;
	int na = shade == PX_SHADE_GOURAUD || shade == PX_SHADE_PHONG ? 3 : 0;
	d->mode = shade == PX_SHADE_GOURAUD ? D_COLOR : shade == PX_SHADE_PHONG ? D_PHONG : D_FLAT;

	for (uint32_t p = 0; p < g->npolys; p++) {
		uint32_t n = g->count[p], s = g->start[p];
		unsigned all = 0x1f, any = 0;
		for (uint32_t k = 0; k < n; k++) {
			unsigned c = oc[g->idx[s + k]];
			all &= c;
			any |= c;
		}
		if (all)
			continue;
		if (shade == PX_SHADE_WFBW) {
			draw_poly_edges(rc, g, s, n);
			rc->st->polygons++;
			continue;
		}
		px_vec3 fn = xform_normal(nm, g->fnorm + 3 * (size_t)p);
		px_vec3 cen = px_v3(0, 0, 0);
		for (uint32_t k = 0; k < n; k++) {
			const double *e = rc->eyev + 3 * (size_t)g->idx[s + k];
			cen = px_v3_add(cen, px_v3(e[0], e[1], e[2]));
		}
		cen = px_v3_scale(cen, 1.0 / n);
		if (!(px_v3_dot(fn, cen) < 0))
			continue; /* back face, edge-on or degenerate */
		if (!reserve_poly(rc, n)) {
			px_seterr(err, PX_EXIT_IO, "out of memory for a polygon of %lu vertices", (unsigned long)n);
			return 0;
		}
		const px_surface *surf = g->mat ? (g->per_side ? px_material_side(g->mat, p + 1) : &g->mat->base)
		                                : &default_surface;
		d->surf = surf;
		r_cvert *cv = rc->cv[0];
		for (uint32_t k = 0; k < n; k++) {
			const double *e = rc->eyev + 3 * (size_t)g->idx[s + k];
			memcpy(cv[k].p, e, sizeof cv[k].p);
			if (na) {
				const float *vn = g->cnorm ? g->cnorm + 3 * (size_t)(s + k) : g->vnorm + 3 * (size_t)g->idx[s + k];
				px_vec3 N = xform_normal(nm, vn);
				if (shade == PX_SHADE_PHONG) {
					cv[k].a[0] = N.x;
					cv[k].a[1] = N.y;
					cv[k].a[2] = N.z;
				} else {
					r_light_eval(&rc->light, surf, px_v3(e[0], e[1], e[2]), N, cv[k].a);
				}
			}
		}
		if (shade == PX_SHADE_BW) {
			d->flat[0] = d->flat[1] = d->flat[2] = 0.0f;
		} else if (d->mode == D_FLAT) {
			double col[3];
			r_light_eval(&rc->light, surf, cen, fn, col);
			for (int k = 0; k < 3; k++)
				d->flat[k] = r_tofloat(col[k]);
		}
		int m = (int)n;
		if (any) {
			m = r_clip_poly(cam, any, cv, (int)n, na, rc->cv[1], rc->cv[2]);
			cv = rc->cv[1];
		}
		if (m < 3)
			continue;
		d_vert *dv = rc->dv;
		for (int k = 0; k < m; k++) {
			r_camera_project(cam, cv[k].p, &dv[k]);
			for (int j = 0; j < na; j++)
				dv[k].a[j] = cv[k].a[j];
		}
		for (int k = 1; k + 1 < m; k++)
			d_triangle(d, &dv[0], &dv[k], &dv[k + 1]);
		rc->st->polygons++;
	}
	if (shade == PX_SHADE_BW) {
		/* edges after every fill, so no later fill covers them */
		for (uint32_t p = 0; p < g->npolys; p++) {
			uint32_t n = g->count[p], s = g->start[p];
			unsigned all = 0x1f;
			for (uint32_t k = 0; k < n; k++)
				all &= oc[g->idx[s + k]];
			if (all)
				continue;
			px_vec3 fn = xform_normal(nm, g->fnorm + 3 * (size_t)p);
			const double *e = rc->eyev + 3 * (size_t)g->idx[s];
			if (!(px_v3_dot(fn, px_v3(e[0], e[1], e[2])) < 0))
				continue;
			draw_poly_edges(rc, g, s, n);
		}
	}
	return 1;
}
