/*
 * sp.c - surface patch files (.sp) -> px_grid.
 *
 *   rows cols                       each >= 4, rows * cols <= PX_MAX_GRID
 *   x y z                           rows * cols control points, row-major,
 *                                   top row first, left to right
 */
#include <stdlib.h>
#include <string.h>

#include "scenefiles.h"

int px_sp_parse(const char *buf, size_t n, const char *name, const char *dir, px_grid *g, px_error *err)
{
	px_lex lx;
	px_tok t, at;
	char d[80];
	long rows, cols;
	memset(g, 0, sizeof *g);
	px_lex_init(&lx, buf, n, name);
	if (!px_lex_peek(&lx, &at, err) ||
	    !px_lex_int(&lx, "row count", 4, PX_MAX_GRID, &rows, err) ||
	    !px_lex_int(&lx, "column count", 4, PX_MAX_GRID, &cols, err))
		return 0;
	uint64_t cells = (uint64_t)rows * (uint64_t)cols;
	if (cells > PX_MAX_GRID)
		return px_lex_error(err, &lx, &at, "a %ld x %ld grid has more than %u points", rows, cols, PX_MAX_GRID);
	if (!px_lex_fits(&lx, cells, 3))
		return px_lex_error(err, &lx, &at, "a %ld x %ld grid does not fit in a file of %zu bytes", rows, cols, n);
	g->rows = (uint32_t)rows;
	g->cols = (uint32_t)cols;
	g->path = strdup(name);
	g->pts = malloc((size_t)cells * 3 * sizeof *g->pts);
	if (!g->path || !g->pts) {
		px_grid_free(g);
		px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
		return 0;
	}
	for (uint64_t i = 0; i < cells; i++)
		if (!px_lex_numbers(&lx, "a control point", 3, g->pts + 3 * i, err))
			goto fail;
	if (!px_lex_next(&lx, &t, err))
		goto fail;
	if (t.kind != PX_TOK_EOF) {
		px_lex_error(err, &lx, &t, "unexpected %s after the last control point", px_tok_desc(&t, d, sizeof d));
		goto fail;
	}
	(void)dir;
	return 1;
fail:
	px_grid_free(g);
	return 0;
}
