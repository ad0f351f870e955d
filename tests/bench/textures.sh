#!/bin/bash
# tests/bench/textures.sh - texture sampling with and without mipmaps (part
# of `make bench`, called by tests/bench/run; PX_BIN as there).
#
# Scene: the floor of the tradeoff report's textured scene
# (tests/bench/scenes/gen textured, its sphere and cylinder left out): a
# 400 x 400 polygon under a 64 x 64 checker of 1-unit squares, receding
# to the horizon 1.5 units below the eye, phong, 640x480.
# Reference: the same at px-raster -s 8 reduced by px-aa -r box, with
# mipmaps (as in tests/bench/tradeoff, whose header says why).
# For each setting: the median over RUNS (default 5) of px-raster -j 1
# -v's render time (prepare and draw), the whole pipeline's median wall
# time, and px-compare's RMS, max and share of pixels off by more than
# 1/255 against the reference. Timings are printed, never asserted.
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
: "${PX_BIN:=$ROOT/bin}"
PATH="$PX_BIN:$PATH"
RUNS=${RUNS:-5}
X=640 Y=480
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
cd "$W"
. "$ROOT/tests/bench/scenes/gen"
gen_textured .
variant textured.tmpl phong "" point far | sed '/^geosphere\|^geocylinder/d; s/^object_count 5/object_count 3/' > floor.list
px-parse -q floor.list > floor.pxs

# render_s OPTS: median px-raster render time (s); wall_ms OPTS: median
# wall time of px-raster (| px-aa when -s is given), ms
render_s() {
	local t=() k
	for ((k = 0; k < RUNS; k++)); do
		t+=("$(px-raster -j 1 -v -x $X -y $Y $1 floor.pxs 2>&1 >/dev/null | sed -n 's/.*; \([0-9.]*\) s;.*/\1/p; s/.*; \([0-9.]*\) s$/\1/p' | tail -1)")
	done
	printf '%s\n' "${t[@]}" | sort -g | awk '{ v[NR] = $1 } END { print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
pipeline() { # OPTS > stream
	case " $1 " in
	*" -s "*) px-raster -q -j 1 -x $X -y $Y $1 floor.pxs | px-aa -q ;;
	*) px-raster -q -j 1 -x $X -y $Y $1 floor.pxs ;;
	esac
}
wall_ms() {
	local t=() k s e
	for ((k = 0; k < RUNS; k++)); do
		s=$EPOCHREALTIME
		pipeline "$1" > out.pxs
		e=$EPOCHREALTIME
		t+=("$(echo "($e - $s) * 1000" | bc -l)")
	done
	printf '%s\n' "${t[@]}" | sort -g | awk '{ v[NR] = $1 } END { printf "%.1f\n", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

px-raster -q -x $X -y $Y -s 8 floor.pxs | px-aa -q -r box > ref.pxs
echo "texture sampling, the checkered floor to the horizon at ${X}x${Y}, error against -s 8 (box, mipmaps);"
echo "time: median of $RUNS runs, render = px-raster -j 1 -v, pipeline = px-raster (| px-aa) wall time"
printf '  %-16s %10s %12s %10s %8s %8s\n' setting render pipeline rms max ">1/255"
for opts in "" "-ni" "-s 2" "-ni -s 2" "-s 4" "-ni -s 4"; do
	r=$(render_s "$opts")
	w=$(wall_ms "$opts")
	pipeline "$opts" > out.pxs
	px-compare ref.pxs out.pxs | sed -n 1p |
		awk -v n="${opts:-mipmaps}" -v r="$r" -v w="$w" '{ for (i = 1; i <= NF; i++) { if ($i == "rms" && a == "") a = $(i+1); if ($i == "max" && m == "") m = $(i+1); if ($i == "over") { split($(i+1), o, "/") } }
			if (n == "-ni") n = "-ni (no mipmaps)"
			printf "  %-16s %7.1f ms %9s ms %10.5f %8.4f %7.2f%%\n", n, r * 1000, w, a, m, 100 * o[1] / o[2]; exit }'
done
