/*
 * ilm.c - surface material files (.ilm) -> px_material.
 *
 * Read by position, since the guide lets every label be any one word:
 *
 *   LABEL ka_r ka_g ka_b            ambient
 *   LABEL kd_r kd_g kd_b            diffuse
 *   LABEL ks_r ks_g ks_b            specular
 *   LABEL n                         specular exponent
 *   LABEL lum_r lum_g lum_b         luminosity
 *   LABEL m                         number of sides that differ
 *   m times: LABEL index, then the five lines above for that side
 *
 * Every value is >= 0; side indices are >= 1 and unique, and are sorted.
 * A label is any word that is not a number.
 */
#include <stdlib.h>
#include <string.h>

#include "scenefiles.h"

/* The next token must be a label word (not a number, not a brace). */
static int label(px_lex *lx, const char *before, px_error *err)
{
	px_tok t;
	double v;
	char d[80];
	if (!px_lex_next(lx, &t, err))
		return 0;
	if ((t.kind != PX_TOK_WORD && t.kind != PX_TOK_QUOTED) || px_tok_number(&t, &v))
		return px_lex_error(err, lx, &t, "expected a label before the %s, found %s", before, px_tok_desc(&t, d, sizeof d));
	return 1;
}

static int values(px_lex *lx, const char *what, int n, double *v, px_error *err)
{
	px_tok t;
	for (int i = 0; i < n; i++) {
		if (!px_lex_peek(lx, &t, err) || !px_lex_numbers(lx, what, 1, v + i, err))
			return 0;
		if (v[i] < 0)
			return px_lex_error(err, lx, &t, "%s must be >= 0, found %s", what, t.text);
	}
	return 1;
}

static int surface(px_lex *lx, px_surface *s, px_error *err)
{
	return label(lx, "KA values", err) && values(lx, "KA", 3, s->ka, err) &&
	       label(lx, "KD values", err) && values(lx, "KD", 3, s->kd, err) &&
	       label(lx, "KS values", err) && values(lx, "KS", 3, s->ks, err) &&
	       label(lx, "SPECN value", err) && values(lx, "SPECN", 1, &s->specn, err) &&
	       label(lx, "LUM values", err) && values(lx, "LUM", 3, s->lum, err);
}

typedef struct {
	px_side side;
	px_srcpos pos;
} side_at;

static int by_index(const void *a, const void *b)
{
	uint32_t x = ((const side_at *)a)->side.index, y = ((const side_at *)b)->side.index;
	return x < y ? -1 : x > y;
}

int px_ilm_parse(const char *buf, size_t n, const char *name, const char *dir, px_material *m,
                 px_srcpos **pos, px_error *err)
{
	px_lex lx;
	px_tok t;
	char d[80];
	long ns;
	side_at *tmp = NULL;
	memset(m, 0, sizeof *m);
	*pos = NULL;
	px_lex_init(&lx, buf, n, name);
	if (!surface(&lx, &m->base, err) || !label(&lx, "side count", err) ||
	    !px_lex_peek(&lx, &t, err) || !px_lex_int(&lx, "the side count", 0, PX_MAX_SIDES, &ns, err))
		return 0;
	if (!px_lex_fits(&lx, (uint64_t)ns, 20))
		return px_lex_error(err, &lx, &t, "%ld sides do not fit in a file of %zu bytes", ns, n);
	tmp = malloc(((size_t)ns + 1) * sizeof *tmp);
	m->path = strdup(name);
	if (!tmp || !m->path) {
		px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
		goto fail;
	}
	for (long i = 0; i < ns; i++) {
		long idx;
		if (!label(&lx, "side number", err) || !px_lex_peek(&lx, &t, err) ||
		    !px_lex_int(&lx, "a side number", 1, 0x7fffffff, &idx, err))
			goto fail;
		tmp[i].side.index = (uint32_t)idx;
		tmp[i].pos.line = t.line;
		tmp[i].pos.col = t.col;
		if (!surface(&lx, &tmp[i].side.s, err))
			goto fail;
	}
	if (!px_lex_next(&lx, &t, err))
		goto fail;
	if (t.kind != PX_TOK_EOF) {
		px_lex_error(err, &lx, &t, "unexpected %s after the last side", px_tok_desc(&t, d, sizeof d));
		goto fail;
	}
	qsort(tmp, (size_t)ns, sizeof *tmp, by_index);
	for (long i = 1; i < ns; i++)
		if (tmp[i].side.index == tmp[i - 1].side.index) {
			const side_at *later = tmp[i].pos.line > tmp[i - 1].pos.line ||
			                       (tmp[i].pos.line == tmp[i - 1].pos.line && tmp[i].pos.col > tmp[i - 1].pos.col)
			                       ? &tmp[i] : &tmp[i - 1];
			px_lex_errat(err, name, later->pos.line, later->pos.col, "SIDE %u appears twice", later->side.index);
			goto fail;
		}
	m->nsides = (uint32_t)ns;
	m->sides = malloc(((size_t)ns + 1) * sizeof *m->sides);
	*pos = malloc(((size_t)ns + 1) * sizeof **pos);
	if (!m->sides || !*pos) {
		px_seterr(err, PX_EXIT_IO, "out of memory for %s", name);
		goto fail;
	}
	for (long i = 0; i < ns; i++) {
		m->sides[i] = tmp[i].side;
		(*pos)[i] = tmp[i].pos;
	}
	free(tmp);
	(void)dir;
	return 1;
fail:
	free(tmp);
	free(*pos);
	*pos = NULL;
	px_material_free(m);
	return 0;
}

int px_ilm_check(const px_material *m, const px_srcpos *pos, const char *name, uint32_t nsurf,
                 const char *what, px_error *err)
{
	/* sides are sorted: report the first one beyond the end */
	for (uint32_t i = 0; i < m->nsides; i++)
		if (m->sides[i].index > nsurf)
			return px_lex_errat(err, name, pos[i].line, pos[i].col, "SIDE %u is out of range: %s",
			                    m->sides[i].index, what);
	return 1;
}
