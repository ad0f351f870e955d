/*
 * render_local.h - the renderer's private interface between the geometry
 * front end (r_*.c) and the rasterization driver (d_*.c).
 *
 * Front end (eye space: camera at the origin, x right, y up, z forward
 * along the view axis, world units):
 *   r_camera_setup(cam, o, w, h, frame, &warn, err)  camera basis, projection, frustum
 *   r_camera_outcode(cam, p)          bit k set when eye point p is outside frustum plane k
 *   r_camera_project(cam, p, v)       eye point (z >= near) -> screen vertex
 *   r_light_setup(l, o, cam)          light in eye space
 *   r_light_eval(l, s, P, N, out)     colour at eye point P with unit normal N
 *   r_clip_poly(cam, in, n, na, out, tmp)  Sutherland-Hodgman against the 5 planes
 *   r_clip_segment(cam, a, b, t0, t1) parametric clip of a segment
 *   r_draw_geom(rc, g, err)           transform, cull, shade, clip, rasterize polygons
 *   r_mesh_geom(c, m, cam, M, g, &out)     polygon mesh (cached normals) + bound test
 *   r_sphere_geom(c, ax, cam, M, g, &out)  geosphere tessellated for its screen size + bound test
 *   r_cache_get(state)                per-mesh data kept across frames
 *   r_reserve(&p, &cap, n, size)      grow a scratch array
 *
 * Driver (screen space: pixels, (0,0) the top-left corner, pixel centres at
 * half-integers, iz = 1/z):
 *   d_triangle(d, v0, v1, v2)         fill with the current d->mode; top-left rule
 *   d_line(d, a, b)                   1-pixel line in d->line_rgb, depth tested
 */
#ifndef PX_RENDER_LOCAL_H
#define PX_RENDER_LOCAL_H

#include <float.h>
#include <math.h>
#include <stdint.h>

#include "render.h"
#include "vec.h"

#define R_MAXATTR 6
#define R_CREASE_COS 0.5      /* 60 degree crease angle for vertex normals */

/* one-time warning bits in px_render_state.warned */
enum { R_WARN_UP = 1, R_WARN_SHADE = 2, R_WARN_NOMAT = 4 };

typedef struct {
	px_vec3 eye, right, up, fwd;  /* world; right, up, fwd orthonormal */
	double near;                  /* near plane distance, > 0 */
	double S;                     /* pixels per unit of x/z (and y/z) */
	double cx, cy;                /* image centre in pixels */
	double tx, ty;                /* frustum: |x| <= tx z, |y| <= ty z */
	int w, h;
	double plane[5][4];           /* eye space; inside where a x + b y + c z + d >= 0 */
	px_mat4 view;                 /* world -> eye */
} r_camera;

typedef struct {
	int point;                    /* point light (else far) */
	px_vec3 dir;                  /* far: unit vector towards the light, eye space */
	px_vec3 pos;                  /* point: position, eye space */
	double amb[3], dif[3], fatt[3];
	int att;                      /* fatt not all zero */
} r_light;

/* Clip-space vertex: eye position and linear attributes. */
typedef struct {
	double p[3];
	double a[R_MAXATTR];
} r_cvert;

/* Screen vertex for the driver: a[] are the attributes themselves (the
 * driver interpolates a*iz and iz linearly in screen space). */
typedef struct {
	double x, y, iz;
	double a[R_MAXATTR];
} d_vert;

enum { D_FLAT, D_COLOR, D_PHONG };

typedef struct {
	int w, h;
	float *r, *g, *b, *al, *z;
	long pixels;
	int mode;                     /* D_FLAT: flat[]; D_COLOR: a[0..2] rgb; D_PHONG: a[0..2] normal */
	float flat[3];
	float line_rgb[3];
	double line_bias;             /* lines test z * line_bias < zbuf */
	const r_light *light;         /* D_PHONG */
	const px_surface *surf;       /* D_PHONG */
	double S, cx, cy;             /* D_PHONG: screen -> eye */
} d_ctx;

/* Geometry handed to r_draw_geom: local coordinates, mapped by M. */
typedef struct {
	uint32_t nverts, npolys;
	const double *verts;          /* 3 * nverts */
	const uint32_t *count, *start, *idx;
	const float *fnorm;           /* 3 * npolys front normals (unit or zero), local */
	const float *cnorm;           /* 3 * nindices corner normals, or NULL */
	const float *vnorm;           /* 3 * nverts vertex normals when cnorm is NULL */
	const px_material *mat;       /* NULL: the default surface */
	int per_side;                 /* material side = polygon index + 1 (else base) */
	px_mat4 M;                    /* local -> world */
	int shade;                    /* enum px_shade as rendered (wfbw bw constant gouraud phong) */
} r_geom;

/* The per-frame rendering context. */
typedef struct {
	r_camera cam;
	r_light light;
	d_ctx d;
	px_render_stats *st;
	/* scratch, grown as needed, kept for the frame */
	double *eyev;                 /* 3 per vertex */
	unsigned char *outc;          /* per vertex */
	size_t eyecap, outcap;
	r_cvert *cv[3];               /* polygon vertices and clip buffers */
	size_t cvcap;
	d_vert *dv;
	size_t dvcap;
} r_ctx;

int r_camera_setup(r_camera *c, const px_object *o, int w, int h, int frame, int *up_fixed, px_error *err);
unsigned r_camera_outcode(const r_camera *c, const double p[3]);
void r_camera_project(const r_camera *c, const double p[3], d_vert *v);
void r_light_setup(r_light *l, const px_object *o, const r_camera *c);
int r_clip_poly(const r_camera *c, unsigned codes, const r_cvert *in, int n, int na, r_cvert *out, r_cvert *tmp);
int r_clip_segment(const r_camera *c, const double a[3], const double b[3], double *t0, double *t1);
int r_draw_geom(r_ctx *rc, const r_geom *g, px_error *err);
int r_reserve(void **p, size_t *cap, size_t n, size_t size);
struct px_render_cache *r_cache_get(px_render_state *st);
int r_mesh_geom(struct px_render_cache *c, const px_mesh *m, const r_camera *cam, const px_mat4 *M,
                r_geom *g, int *outside);
int r_sphere_geom(struct px_render_cache *c, const double ax[3], const r_camera *cam, const px_mat4 *M,
                  r_geom *g, int *outside);

void d_triangle(d_ctx *d, const d_vert *v0, const d_vert *v1, const d_vert *v2);
void d_line(d_ctx *d, const d_vert *a, const d_vert *b);

/* A double as a finite float (NaN -> 0, beyond the range -> +-FLT_MAX). */
static inline float r_tofloat(double v)
{
	if (!(v == v))
		return 0.0f;
	if (v > FLT_MAX)
		return FLT_MAX;
	if (v < -FLT_MAX)
		return -FLT_MAX;
	return (float)v;
}

/*
 * r_light_eval - the guide's lighting model at one surface point.
 * In: eye-space point P, unit normal N (zero allowed: ambient only), the
 * material surface. Out: out[3] = KA amb + ATT dif (KD max(0,N.L) +
 * KS max(0,R.V)^SPECN) + LUM, specular only where N.L > 0, 0^0 = 1, never
 * clamped, finite when the inputs are finite.
 */
static inline void r_light_eval(const r_light *l, const px_surface *s, px_vec3 P, px_vec3 N, double out[3])
{
	px_vec3 L;
	double att = 1;
	if (l->point) {
		px_vec3 d = px_v3_sub(l->pos, P);
		double dist = px_v3_len(d);
		L = dist > 0 ? px_v3_scale(d, 1 / dist) : px_v3(0, 0, 0);
		if (l->att) {
			double den = l->fatt[0] * dist * dist + l->fatt[1] * dist + l->fatt[2];
			if (den > 0 && isfinite(den) && isfinite(1 / den))
				att = 1 / den;
		}
	} else {
		L = l->dir;
	}
	double nl = px_v3_dot(N, L);
	double kdl = 0, ksl = 0;
	if (nl > 0) {
		kdl = nl;
		if (s->specn == 0) {
			ksl = 1;
		} else {
			px_vec3 R = px_v3_sub(px_v3_scale(N, 2 * nl), L);
			px_vec3 V = px_v3_norm(px_v3_scale(P, -1));
			double rv = px_v3_dot(R, V);
			if (rv > 1)
				rv = 1;
			ksl = rv > 0 ? pow(rv, s->specn) : 0;
		}
	}
	for (int k = 0; k < 3; k++)
		out[k] = s->ka[k] * l->amb[k] + att * l->dif[k] * (s->kd[k] * kdl + s->ks[k] * ksl) + s->lum[k];
}

#endif
