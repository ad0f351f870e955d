/* tests: libpx vec (matrices) */
#include "unit.h"
#include "vec.h"

TEST(rotations_are_right_handed_and_exact_at_right_angles)
{
	px_mat4 r = px_m4_rotate_z(90);
	px_vec3 p = px_m4_point(&r, px_v3(1, 0, 0));
	CHECK(p.x == 0 && p.y == 1 && p.z == 0);
	r = px_m4_rotate_x(90);
	p = px_m4_point(&r, px_v3(0, 1, 0));
	CHECK(p.x == 0 && p.y == 0 && p.z == 1);
	r = px_m4_rotate_y(90);
	p = px_m4_point(&r, px_v3(0, 0, 1));
	CHECK(p.x == 1 && p.y == 0 && p.z == 0);
}

TEST(inverse_undoes_a_composed_transform)
{
	px_mat4 m = px_m4_mul(px_m4_translate(1, 2, 3), px_m4_mul(px_m4_rotate_y(33), px_m4_scale(2, 2, 2)));
	px_mat4 inv;
	CHECK(px_m4_invert(&m, &inv));
	px_mat4 id = px_m4_mul(m, inv);
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			CHECK_NEAR(id.m[i][j], i == j, 1e-12);
	px_mat4 z = px_m4_scale(0, 1, 1);
	CHECK(!px_m4_invert(&z, &inv));
}
