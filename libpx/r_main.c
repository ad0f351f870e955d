/*
 * r_main.c - one frame through the renderer: definitions, raster, camera,
 * light, and the dispatch of each object to its primitive's front end.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "render_local.h"

void px_render_opts_init(px_render_opts *o)
{
	memset(o, 0, sizeof *o);
	o->w = 640;
	o->h = 480;
}

int px_render_take_defs(px_defs *defs, px_frame *fr, px_error *err)
{
	for (int pass = 0; pass < 2; pass++) {
		int n = pass ? fr->n : fr->npre;
		px_record *rec = pass ? fr->rec : fr->pre;
		for (int i = 0; i < n; i++) {
			px_error e = { 0 };
			if (px_defs_take(defs, rec[i].type, rec[i].data, rec[i].len, &e) < 0) {
				char tn[5];
				px_seterr(err, e.status ? e.status : PX_EXIT_INPUT, "frame %d: %s record: %s", fr->frame,
				          px_type_name(rec[i].type, tn), e.msg);
				return 0;
			}
		}
	}
	return 1;
}

int px_render_raster(const px_render_opts *o, px_frame *fr, px_raster **out, px_error *err)
{
	px_raster *r = NULL;
	int k = px_raster_take(fr, &r, err);
	if (k < 0)
		return 0;
	if (k == 0) {
		r = px_raster_new(o->w, o->h, "R G B A Z", err);
		if (!r)
			return 0;
		*out = r;
		return 1;
	}
	if (o->size_given && (r->w != o->w || r->h != o->h)) {
		px_seterr(err, PX_EXIT_INPUT, "frame %d: the input raster is %dx%d, but -x %d -y %d was asked for",
		          fr->frame, r->w, r->h, o->w, o->h);
		px_raster_free(r);
		return 0;
	}
	static const char *names[] = { "R", "G", "B", "A", "Z" };
	for (int i = 0; i < 5; i++)
		if (!px_raster_plane(r, names[i]) && !px_raster_add_plane(r, names[i], err)) {
			px_raster_free(r);
			return 0;
		}
	*out = r;
	return 1;
}

static void warn(const px_render_opts *o, px_render_state *st, unsigned bit, const char *msg)
{
	if (bit && st) {
		if (st->warned & bit)
			return;
		st->warned |= bit;
	}
	if (o->warn)
		o->warn(o->warn_ctx, msg);
}

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int obj_prim(const px_record *rec)
{
	if (rec->type != PX_REC_OBJECT || rec->len < 2)
		return 0;
	return rec->data[0] | rec->data[1] << 8;
}

static int decode(const px_frame *fr, int i, px_object *o, px_error *err)
{
	px_error e = { 0 };
	if (!px_object_decode(fr->rec[i].data, fr->rec[i].len, fr->frame, o, &e)) {
		px_seterr(err, PX_EXIT_INPUT, "frame %d: record %d: %s", fr->frame, i + 1, e.msg);
		return 0;
	}
	return 1;
}

/* The shade type actually drawn for o (others stand in as constant). */
static int shade_drawn(const px_render_opts *opt, px_render_state *st, const px_object *o)
{
	switch (o->shade) {
	case PX_SHADE_WFBW: case PX_SHADE_BW: case PX_SHADE_CONSTANT:
	case PX_SHADE_GOURAUD: case PX_SHADE_PHONG:
		return o->shade;
	default: {
		char msg[160];
		snprintf(msg, sizeof msg, "frame %d: shade type %s is not rendered yet; drawn as constant"
		         " (said once)", o->frame, px_shade_name(o->shade));
		warn(opt, st, R_WARN_SHADE, msg);
		return PX_SHADE_CONSTANT;
	}
	}
}

/* Render object o (record i): polygon or geosphere. 0 with err. */
static int draw_object(const px_render_opts *opt, px_render_state *st, r_ctx *rc, const px_defs *defs,
                       const px_frame *fr, int i, const px_object *o, px_error *err)
{
	struct px_render_cache *cache = r_cache_get(st);
	if (!cache) {
		px_seterr(err, PX_EXIT_IO, "out of memory");
		return 0;
	}
	int shade = shade_drawn(opt, st, o);
	const px_material *mat = NULL;
	if (o->material) {
		mat = px_defs_material(defs, o->material);
		if (!mat) {
			px_seterr(err, PX_EXIT_INPUT, "frame %d: record %d: %s names material %lu, which is not defined",
			          fr->frame, i + 1, px_prim_name(o->prim), (unsigned long)o->material);
			return 0;
		}
	} else if (px_shade_needs_material(shade)) {
		char msg[160];
		snprintf(msg, sizeof msg, "frame %d: %s with shade %s has no material; drawn white (said once)",
		         fr->frame, px_prim_name(o->prim), px_shade_name(shade));
		warn(opt, st, R_WARN_NOMAT, msg);
	}
	px_mat4 M = px_object_matrix(o);
	r_geom g;
	int outside = 0;
	if (o->prim == PX_POLYGON) {
		const px_mesh *m = o->mesh ? px_defs_mesh(defs, o->mesh) : NULL;
		if (!m) {
			if (o->mesh)
				px_seterr(err, PX_EXIT_INPUT, "frame %d: record %d: polygon names mesh %lu, which is not defined",
				          fr->frame, i + 1, (unsigned long)o->mesh);
			else
				px_seterr(err, PX_EXIT_INPUT, "frame %d: record %d: polygon has no mesh", fr->frame, i + 1);
			return 0;
		}
		if (!r_mesh_geom(cache, m, &rc->cam, &M, &g, &outside)) {
			px_seterr(err, PX_EXIT_IO, "out of memory for mesh %lu", (unsigned long)o->mesh);
			return 0;
		}
	} else {
		if (!r_sphere_geom(cache, o->axis, &rc->cam, &M, &g, &outside)) {
			px_seterr(err, PX_EXIT_IO, "out of memory tessellating a geosphere");
			return 0;
		}
	}
	if (outside) {
		rc->st->culled++;
		return 1;
	}
	g.mat = mat;
	g.shade = shade;
	rc->st->drawn++;
	return r_draw_geom(rc, &g, err);
}

static void ctx_free(r_ctx *rc)
{
	free(rc->eyev);
	free(rc->outc);
	for (int i = 0; i < 3; i++)
		free(rc->cv[i]);
	free(rc->dv);
}

/*
 * px_render_frame - see render.h. Records drawn are removed in one pass
 * at the end, keeping the order of the rest.
 */
int px_render_frame(const px_render_opts *opt, px_defs *defs, px_frame *fr, px_raster *r, px_error *err)
{
	double t0 = now();
	px_render_state local = { 0 };
	px_render_state *st = opt->state ? opt->state : &local;
	memset(&st->stats, 0, sizeof st->stats);
	r_ctx rc;
	memset(&rc, 0, sizeof rc);
	rc.st = &st->stats;
	d_ctx *d = &rc.d;
	d->w = r->w;
	d->h = r->h;
	d->r = px_raster_plane(r, "R");
	d->g = px_raster_plane(r, "G");
	d->b = px_raster_plane(r, "B");
	d->al = px_raster_plane(r, "A");
	d->z = px_raster_plane(r, "Z");
	if (!d->r || !d->g || !d->b || !d->al || !d->z) {
		px_seterr(err, PX_EXIT_INTERNAL, "frame %d: raster lacks one of the planes R G B A Z", fr->frame);
		return 0;
	}

	/* the first camera and the first non-beam light */
	px_object cam, light;
	int have_cam = 0, have_light = 0;
	for (int i = 0; i < fr->n && !(have_cam && have_light); i++) {
		int prim = obj_prim(&fr->rec[i]);
		if (prim == PX_CAMERA && !have_cam) {
			if (!decode(fr, i, &cam, err))
				return 0;
			have_cam = 1;
		} else if (prim == PX_LIGHT && !have_light) {
			if (!decode(fr, i, &light, err))
				return 0;
			int t = light.light_type;
			if (t == PX_LIGHT_FAR || t == PX_LIGHT_POINT || t == PX_LIGHT_SIMPLE_FAR || t == PX_LIGHT_SIMPLE_POINT)
				have_light = 1;
		}
	}
	if (!have_cam)
		px_object_init(&cam, PX_CAMERA);
	if (!have_light)
		px_object_init(&light, PX_LIGHT);
	int up_fixed;
	if (!r_camera_setup(&rc.cam, &cam, r->w, r->h, fr->frame, &up_fixed, err))
		return 0;
	if (up_fixed) {
		char msg[160];
		snprintf(msg, sizeof msg, "frame %d: camera up is parallel to the view direction; "
		         "using the world axis least parallel to it (said once)", fr->frame);
		warn(opt, st, R_WARN_UP, msg);
	}
	r_light_setup(&rc.light, &light, &rc.cam);

	unsigned char *used = calloc((size_t)fr->n + 1, 1);
	if (!used) {
		px_seterr(err, PX_EXIT_IO, "out of memory");
		return 0;
	}
	int ok = 1;
	for (int i = 0; i < fr->n && ok; i++) {
		int prim = obj_prim(&fr->rec[i]);
		if (!prim)
			continue;
		switch (prim) {
		case PX_POLYGON:
		case PX_GEOSPHERE: {
			px_object o;
			ok = decode(fr, i, &o, err) && draw_object(opt, st, &rc, defs, fr, i, &o, err);
			used[i] = 1;
			break;
		}
		case PX_CAMERA:
		case PX_LIGHT:
			break;
		default:
			/* geocone, geocylinder, spatch, line, particle, radiant: not yet;
			 * sbfast belongs to px-sbfast */
			st->stats.passed++;
			break;
		}
	}
	int j = 0;
	for (int i = 0; i < fr->n; i++) {
		if (used[i])
			free(fr->rec[i].data);
		else
			fr->rec[j++] = fr->rec[i];
	}
	fr->n = j;
	free(used);
	st->stats.pixels = d->pixels;
	ctx_free(&rc);
	if (st == &local)
		px_render_state_free(&local);
	st->stats.seconds = now() - t0;
	return ok;
}
