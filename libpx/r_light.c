/* r_light.c - the frame's light source, moved into eye space. */
#include <string.h>

#include "render_local.h"

/*
 * r_light_setup - the light of the frame in eye space.
 * In: a LIGHT object of a non-beam type (world units), the camera. Out: l.
 * simple_far and simple_point are treated as far and point. A far light
 * shines along its direction from infinitely far away, so it has no
 * distance and no attenuation; a zero direction leaves only ambient light.
 */
void r_light_setup(r_light *l, const px_object *o, const r_camera *c)
{
	memset(l, 0, sizeof *l);
	l->point = o->light_type == PX_LIGHT_POINT || o->light_type == PX_LIGHT_SIMPLE_POINT ||
	           o->light_type == PX_LIGHT_BEAM_POINT || o->light_type == PX_LIGHT_SIMPLE_BEAM_POINT;
	px_vec3 dir = px_v3_norm(px_v3(-o->direction[0], -o->direction[1], -o->direction[2]));
	l->dir = px_m4_dir(&c->view, dir);
	l->pos = px_m4_point(&c->view, px_v3(o->location[0], o->location[1], o->location[2]));
	for (int k = 0; k < 3; k++) {
		l->amb[k] = o->ambient[k];
		l->dif[k] = o->diffuse[k];
		l->fatt[k] = o->fatt[k];
	}
	l->att = l->point && (o->fatt[0] != 0 || o->fatt[1] != 0 || o->fatt[2] != 0);
}
