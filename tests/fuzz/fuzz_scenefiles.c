/* fuzz_scenefiles - libFuzzer target: the first byte picks a data-file
 * parser (.spg .sp .ilm .tex .tes .tsb .vid .3dt), the rest is the file.
 * Texture files are checked against the guide's box and cboard geometry;
 * names inside them resolve against examples/. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "scenefiles.h"

static const char box[] = "8 6 8 -2 -2 1 -2 2 1 2 2 1 2 -2 1 -2 -2 -1 -2 2 -1 2 2 -1 2 -2 -1 "
                          "4 1 2 3 4 4 8 7 6 5 4 1 5 6 2 4 2 6 7 3 4 3 7 8 4 4 4 8 5 1";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static px_mesh mesh;
	static px_grid grid;
	static int ready;
	px_error err;
	if (!ready) {
		/* a 5 x 5 grid like cboard.sp: 4 patches */
		grid.rows = grid.cols = 5;
		grid.pts = calloc(75, sizeof *grid.pts);
		ready = px_spg_parse(box, strlen(box), "box", ".", &mesh, &err);
		if (!ready || !grid.pts)
			abort();
	}
	if (size < 1)
		return 0;
	const char *p = (const char *)data + 1;
	size_t n = size - 1;
	px_mesh m;
	px_grid g;
	px_material mt;
	px_srcpos *pos;
	px_texfile tf;
	static const int kinds[] = { PX_REF_TEX, PX_REF_TES, PX_REF_TSB, PX_REF_VID, PX_REF_3DT };
	switch (data[0] % 8) {
	case 0:
		if (px_spg_parse(p, n, "f.spg", "examples", &m, &err))
			px_mesh_free(&m);
		break;
	case 1:
		if (px_sp_parse(p, n, "f.sp", "examples", &g, &err))
			px_grid_free(&g);
		break;
	case 2:
		if (px_ilm_parse(p, n, "f.ilm", "examples", &mt, &pos, &err)) {
			px_ilm_check(&mt, pos, "f.ilm", 6, "box has 6 polygons", &err);
			px_material_free(&mt);
			free(pos);
		}
		break;
	default: {
		int k = kinds[data[0] % 8 - 3];
		if (px_texfile_parse(k, p, n, "f", "examples/textures", &tf, &err)) {
			px_texfile_check(&tf, k == PX_REF_TES ? NULL : &mesh, k == PX_REF_TES ? &grid : NULL, &err);
			px_texfile_free(&tf);
		}
	}
	}
	return 0;
}
