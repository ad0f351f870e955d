/*
 * spg.c - polygon files (.spg/.geom, the guide's OFF variant) -> px_mesh.
 *
 *   [OFF] nverts npolys nedges      nedges is read and ignored
 *   x y z                           nverts times, local coordinates
 *   n i1 .. in                      npolys times, 1-based vertex numbers, n >= 3
 *
 * Counts are bounded by the scene.h limits and by what the file can
 * hold before anything is allocated; indices are stored 0-based.
 */
#include <stdlib.h>
#include <string.h>

#include "scenefiles.h"

int px_spg_parse(const char *buf, size_t n, const char *name, const char *dir, px_mesh *m, px_error *err)
{
	px_lex lx;
	px_tok t, at;
	char d[80];
	long nv, np, ne;
	memset(m, 0, sizeof *m);
	px_lex_init(&lx, buf, n, name);
	if (!px_lex_peek(&lx, &t, err))
		return 0;
	if (px_tok_is(&t, "OFF"))
		px_lex_next(&lx, &t, err);
	if (!px_lex_peek(&lx, &at, err) ||
	    !px_lex_int(&lx, "vertex count", 1, PX_MAX_VERTS, &nv, err) ||
	    !px_lex_int(&lx, "polygon count", 1, PX_MAX_POLYS, &np, err) ||
	    !px_lex_int(&lx, "edge count", 0, 0x7fffffff, &ne, err))
		return 0;
	if (!px_lex_fits(&lx, (uint64_t)nv * 3 + (uint64_t)np * 4, 1))
		return px_lex_error(err, &lx, &at, "%ld vertices and %ld polygons do not fit in a file of %zu bytes",
		                    nv, np, n);
	m->nverts = (uint32_t)nv;
	m->npolys = (uint32_t)np;
	m->path = strdup(name);
	m->verts = malloc((size_t)nv * 3 * sizeof *m->verts);
	m->count = malloc((size_t)np * sizeof *m->count);
	m->start = malloc((size_t)np * sizeof *m->start);
	size_t cap = (size_t)np * 4;
	m->idx = malloc(cap * sizeof *m->idx);
	if (!m->path || !m->verts || !m->count || !m->start || !m->idx) {
		px_mesh_free(m);
		px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
		return 0;
	}
	for (long i = 0; i < nv; i++)
		if (!px_lex_numbers(&lx, "a vertex", 3, m->verts + 3 * i, err))
			goto fail;
	uint64_t total = 0;
	for (long i = 0; i < np; i++) {
		long k;
		if (!px_lex_int(&lx, "a polygon", 3, PX_MAX_POLY_VERTS, &k, err))
			goto fail;
		if (total + (uint64_t)k > PX_MAX_INDICES) {
			px_seterr(err, PX_EXIT_INPUT, "%s: more than %u vertex indices", name, PX_MAX_INDICES);
			goto fail;
		}
		if (total + (uint64_t)k > cap) {
			if (!px_lex_fits(&lx, (uint64_t)k, 1)) {
				px_lex_peek(&lx, &t, err);
				px_lex_error(err, &lx, &t, "the file ends inside polygon %ld", i + 1);
				goto fail;
			}
			size_t nc = cap * 2 > total + (uint64_t)k ? cap * 2 : (size_t)(total + (uint64_t)k);
			uint32_t *q = realloc(m->idx, nc * sizeof *q);
			if (!q) {
				px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
				goto fail;
			}
			m->idx = q;
			cap = nc;
		}
		m->count[i] = (uint32_t)k;
		m->start[i] = (uint32_t)total;
		for (long j = 0; j < k; j++) {
			long v;
			if (!px_lex_peek(&lx, &t, err))
				goto fail;
			if (!px_lex_int(&lx, "a polygon", -0x7fffffff, 0x7fffffff, &v, err))
				goto fail;
			if (v < 1 || v > nv) {
				px_lex_error(err, &lx, &t, "vertex index %ld is out of range 1..%ld", v, nv);
				goto fail;
			}
			m->idx[total + (uint64_t)j] = (uint32_t)(v - 1);
		}
		total += (uint64_t)k;
	}
	m->nindices = (uint32_t)total;
	if (!px_lex_next(&lx, &t, err))
		goto fail;
	if (t.kind != PX_TOK_EOF) {
		px_lex_error(err, &lx, &t, "unexpected %s after the last polygon", px_tok_desc(&t, d, sizeof d));
		goto fail;
	}
	(void)dir;
	return 1;
fail:
	px_mesh_free(m);
	return 0;
}
