/*
 * byu.c - Movie.BYU geometry files.
 *
 *   nparts nverts npolys nedges     counts; nedges = entries in the connectivity
 *   first last                      nparts times: each part's polygon range, 1-based
 *   x y z                           nverts times (free layout, usually two per line)
 *   i1 i2 ... -ik                   1-based vertex numbers; a negative one closes a polygon
 *
 * Tokens follow px-list(5). Polygons are kept in the file's order; BYU
 * lists them counter-clockwise seen from the front, so px-convert reverses
 * them. Polygons of one or two vertices are kept here and dropped as
 * degenerate by px_model_tidy.
 */
#include <stdlib.h>
#include <string.h>

#include "lex.h"
#include "model.h"
#include "scene.h"

/*
 * px_byu_parse - in: n bytes of a BYU file named name. Out: m holds its
 * vertices (file units) and polygons (no materials). Every count is
 * bounded by the scene.h limits and by what the file can hold before
 * anything is allocated; the connectivity must hold exactly nedges
 * entries forming exactly npolys polygons.
 */
int px_byu_parse(const char *buf, size_t n, const char *name, px_model *m, px_error *err)
{
	px_lex lx;
	px_tok t, at;
	char d[80];
	long nparts, nv, np, ne;
	px_lex_init(&lx, buf, n, name);
	if (!px_lex_peek(&lx, &at, err) ||
	    !px_lex_int(&lx, "the part count", 1, PX_MAX_POLYS, &nparts, err) ||
	    !px_lex_int(&lx, "the vertex count", 1, PX_MAX_VERTS, &nv, err) ||
	    !px_lex_int(&lx, "the polygon count", 1, PX_MAX_POLYS, &np, err) ||
	    !px_lex_int(&lx, "the edge count", 1, PX_MAX_INDICES, &ne, err))
		return 0;
	if (nparts > np)
		return px_lex_error(err, &lx, &at, "%ld parts but only %ld polygons", nparts, np);
	if (ne < np)
		return px_lex_error(err, &lx, &at, "%ld edges cannot make %ld polygons", ne, np);
	if (!px_lex_fits(&lx, (uint64_t)nparts * 2 + (uint64_t)nv * 3 + (uint64_t)ne, 1))
		return px_lex_error(err, &lx, &at, "%ld parts, %ld vertices and %ld edges do not fit in a file of %zu bytes",
		                    nparts, nv, ne, n);
	for (long i = 0; i < nparts; i++) {
		long a, b;
		if (!px_lex_peek(&lx, &at, err) ||
		    !px_lex_int(&lx, "a part", 1, np, &a, err) || !px_lex_int(&lx, "a part", 1, np, &b, err))
			return 0;
		if (b < a)
			return px_lex_error(err, &lx, &at, "part %ld ends (%ld) before it starts (%ld)", i + 1, b, a);
	}
	for (long i = 0; i < nv; i++) {
		double v[3];
		if (!px_lex_numbers(&lx, "a vertex", 3, v, err) || px_model_add_vertex(m, v, err) < 0)
			return 0;
	}
	uint32_t *poly = malloc(sizeof *poly * 256);
	size_t cap = 256, k = 0;
	long npolys = 0;
	if (!poly) {
		px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
		return 0;
	}
	for (long i = 0; i < ne; i++) {
		long v;
		if (!px_lex_peek(&lx, &t, err) ||
		    !px_lex_int(&lx, "the connectivity", -0x7fffffffL, 0x7fffffffL, &v, err))
			goto fail;
		if (v == 0 || v > nv || v < -nv) {
			px_lex_error(err, &lx, &t, "vertex index %ld is out of range 1..%ld", v, nv);
			goto fail;
		}
		if (npolys == np) {
			px_lex_error(err, &lx, &t, "more than the %ld polygons the header declares", np);
			goto fail;
		}
		if (k == PX_MAX_POLY_VERTS) {
			px_lex_error(err, &lx, &t, "polygon %ld has more than %u vertices", npolys + 1, PX_MAX_POLY_VERTS);
			goto fail;
		}
		if (k == cap) {
			uint32_t *q = realloc(poly, cap * 2 * sizeof *q);
			if (!q) {
				px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
				goto fail;
			}
			poly = q;
			cap *= 2;
		}
		poly[k++] = (uint32_t)(labs(v) - 1);
		if (v < 0) {
			if (!px_model_add_poly(m, (uint32_t)k, poly, NULL, -1, err))
				goto fail;
			npolys++;
			k = 0;
		}
	}
	if (!px_lex_next(&lx, &t, err))
		goto fail;
	if (k > 0) {
		px_lex_error(err, &lx, &t, "the connectivity ends inside polygon %ld (its last index must be negative)",
		             npolys + 1);
		goto fail;
	}
	if (npolys < np) {
		px_lex_error(err, &lx, &t, "the connectivity holds %ld polygons, the header declares %ld", npolys, np);
		goto fail;
	}
	if (t.kind != PX_TOK_EOF) {
		px_lex_error(err, &lx, &t, "unexpected %s after the last polygon", px_tok_desc(&t, d, sizeof d));
		goto fail;
	}
	free(poly);
	return 1;
fail:
	free(poly);
	return 0;
}
