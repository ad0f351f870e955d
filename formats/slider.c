/*
 * slider.c - the guide's slider format: one polygon slid through space.
 *
 *   dx dy dz magnitude     slide = unit(dx dy dz) * magnitude
 *   n                      vertex count, 3..65536
 *   x y z                  n times, clockwise seen from the front side
 *
 * Tokens and "//" comments follow px-list(5). The result is a closed
 * prism: the polygon, the polygon moved by the slide, and one quad per
 * edge, all clockwise seen from outside, with vertices 1..n the polygon
 * and n+1..2n the moved copies.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lex.h"
#include "model.h"
#include "scene.h"

/* Newell's normal of the n points at v: its direction is the side from
 * which the points run counter-clockwise, its length twice the area. */
static void newell(const double *v, long n, double nrm[3])
{
	nrm[0] = nrm[1] = nrm[2] = 0;
	for (long i = 0; i < n; i++) {
		const double *a = v + 3 * i, *b = v + 3 * ((i + 1) % n);
		nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
		nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
		nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
	}
}

/* Add the model's n + 1 polygons of the prism of the n points in pts
 * (clockwise seen from the front) slid by s, given the outward order of
 * the first cap (flip: the listed order faces into the solid). */
static int build(px_model *m, const double *pts, long n, const double s[3], int flip, px_error *err)
{
	uint32_t *ord = malloc((size_t)n * sizeof *ord), *poly = malloc((size_t)n * sizeof *poly);
	int ok = ord && poly;
	if (!ok)
		px_seterr(err, PX_EXIT_IO, "out of memory");
	for (long i = 0; ok && i < n; i++)
		if (px_model_add_vertex(m, pts + 3 * i, err) < 0)
			ok = 0;
	for (long i = 0; ok && i < n; i++) {
		double q[3] = { pts[3 * i] + s[0], pts[3 * i + 1] + s[1], pts[3 * i + 2] + s[2] };
		if (px_model_add_vertex(m, q, err) < 0)
			ok = 0;
	}
	for (long i = 0; ok && i < n; i++)
		ord[i] = (uint32_t)(flip ? n - 1 - i : i);
	/* the first cap in outward order; the moved cap reversed */
	if (ok)
		ok = px_model_add_poly(m, (uint32_t)n, ord, NULL, -1, err);
	for (long i = 0; ok && i < n; i++)
		poly[i] = ord[n - 1 - i] + (uint32_t)n;
	if (ok)
		ok = px_model_add_poly(m, (uint32_t)n, poly, NULL, -1, err);
	/* each side runs the shared cap edge a->b backwards: a, a', b', b */
	for (long i = 0; ok && i < n; i++) {
		uint32_t a = ord[i], b = ord[(i + 1) % n];
		uint32_t q[4] = { a, a + (uint32_t)n, b + (uint32_t)n, b };
		ok = px_model_add_poly(m, 4, q, NULL, -1, err);
	}
	free(ord);
	free(poly);
	return ok;
}

/*
 * px_slider_parse - in: n bytes of a slider file named name. Out: m holds
 * the prism (2n vertices, n + 2 polygons, clockwise seen from outside),
 * in the file's units. The slide must be non-zero and leave the
 * polygon's plane; the polygon must have an area. When the slide points
 * to the polygon's front side the caps are turned so every face still
 * faces outwards.
 */
int px_slider_parse(const char *buf, size_t n, const char *name, px_model *m, px_error *err)
{
	px_lex lx;
	px_tok t, at;
	char d[80];
	double dir[4];
	long nv;
	px_lex_init(&lx, buf, n, name);
	if (!px_lex_peek(&lx, &at, err) || !px_lex_numbers(&lx, "the slide", 4, dir, err))
		return 0;
	double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
	if (!(len > 0) || !isfinite(len))
		return px_lex_error(err, &lx, &at, "the slide direction %g %g %g has no length", dir[0], dir[1],
		                    dir[2]);
	if (dir[3] == 0)
		return px_lex_error(err, &lx, &at, "the slide magnitude is 0");
	if (!px_lex_peek(&lx, &at, err) ||
	    !px_lex_int(&lx, "the vertex count", 3, PX_MAX_POLY_VERTS, &nv, err))
		return 0;
	if (!px_lex_fits(&lx, (uint64_t)nv, 3))
		return px_lex_error(err, &lx, &at, "%ld vertices do not fit in a file of %zu bytes", nv, n);
	double *pts = malloc((size_t)nv * 3 * sizeof *pts);
	if (!pts) {
		px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
		return 0;
	}
	for (long i = 0; i < nv; i++)
		if (!px_lex_numbers(&lx, "a vertex", 3, pts + 3 * i, err))
			goto fail;
	if (!px_lex_next(&lx, &t, err))
		goto fail;
	if (t.kind != PX_TOK_EOF) {
		px_lex_error(err, &lx, &t, "unexpected %s after the last vertex", px_tok_desc(&t, d, sizeof d));
		goto fail;
	}
	double s[3], nrm[3];
	for (int k = 0; k < 3; k++)
		s[k] = dir[k] / len * dir[3];
	newell(pts, nv, nrm);
	/* the front faces -nrm (clockwise from the front); along it, the
	 * slide leaves the solid on the front side when dot > 0 */
	double dot = -(nrm[0] * s[0] + nrm[1] * s[1] + nrm[2] * s[2]);
	double nl = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
	double sl = fabs(dir[3]);
	if (!(nl > 0)) {
		px_lex_error(err, &lx, &at, "the slider polygon has no area");
		goto fail;
	}
	if (!(fabs(dot) > 1e-12 * nl * sl)) {
		px_lex_error(err, &lx, &at, "the slide lies in the plane of the polygon");
		goto fail;
	}
	if (!build(m, pts, nv, s, dot > 0, err))
		goto fail;
	free(pts);
	return 1;
fail:
	free(pts);
	return 0;
}
