#!/bin/bash
# tests/bench/shaders.sh - the cost of each built-in 3D shader per shaded
# pixel (part of `make bench`, called by tests/bench/run; PX_BIN as there).
#
# The shaders are whatever this px-raster has: `px-raster -L` (one line
# each, NAME<TAB>surface|atmosphere<TAB>ABOUT) when it has -L, otherwise
# the .TP/.B entries of the "Built-in shaders" section of px-shaders(5)
# with the kind from the word that opens their description. Other kinds
# (px-sbfast's height shaders) are skipped.
#
# Scene: one phong sphere of radius 2, raycast, filling the middle of an
# 800x600 frame under a point light, once without a shader (the base) and
# once per shader through a one-line .3dt (ALL 1.0, the shader as its kind).
# Time: the median over RUNS (default 5) of px-raster -j 1 -v's render
# time of the frame (prepare and draw, without reading and writing the
# stream). Covered pixels: the mean of the A plane (px-dump -s) times the
# frame's pixels (alpha is 0 or 1 at -s 1). Printed, slowest first:
#   ns per shaded pixel = (shader time - base time) / covered pixels
# Timings are printed, never asserted.
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
: "${PX_BIN:=$ROOT/bin}"
PATH="$PX_BIN:$PATH"
RUNS=${RUNS:-5}
X=800 Y=600
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
cd "$W"

# shader_list: NAME<TAB>KIND lines, KIND surface or atmosphere
shader_list() {
	if px-raster -L > L.txt 2>/dev/null && [ -s L.txt ]; then
		awk -F'\t' '$2 == "surface" || $2 == "atmosphere" { print $1 "\t" $2 }' L.txt
		return
	fi
	awk '/^\.SS Built-in shaders/ { on = 1; next }
	on && /^\.SS/ { exit }
	on && /^\.TP/ { want = 1; next }
	on && want == 1 && /^\.B / { name = $2; want = 2; next }
	on && want == 2 { want = 0; k = $1; sub(/:.*/, "", k); if (k == "surface" || k == "atmosphere") print name "\t" k }' \
		"$ROOT/man/man5/px-shaders.5"
}

printf 'KA 0.2 0.2 0.2\nKD 0.7 0.6 0.5\nKS 0.4 0.4 0.4\nSPECN 20\nLUM 0 0 0\nno_of_sides 0\n' > mat.ilm
scene() { # LIST [3DT]
	cat > "$1" <<LST
list
frame_count 1
object_count 3
camera { location 0 0 8 coa 0 0 0 fov 40 }
light { type point location 4 5 8 }
geosphere { shade phong mat.ilm radius 2 ${2:+3d_texture $2} raycast }
LST
}

# render_s PXS: the median render time in seconds
render_s() {
	local t=() k
	for ((k = 0; k < RUNS; k++)); do
		t+=("$(px-raster -j 1 -v -x $X -y $Y "$1" 2>&1 >/dev/null | sed -n 's/.*; \([0-9.]*\) s;.*/\1/p; s/.*; \([0-9.]*\) s$/\1/p' | tail -1)")
	done
	printf '%s\n' "${t[@]}" | sort -g | awk '{ v[NR] = $1 } END { print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

mapfile -t shaders < <(shader_list)
src=px-shaders.5
[ -s L.txt ] && src="px-raster -L"
scene base.list
px-parse -q base.list > base.pxs
cov=$(px-raster -q -j 1 -x $X -y $Y base.pxs | px-dump -s - | awk -v n=$((X * Y)) '$1 == "PLNE" && $2 == "A" { for (i = 3; i <= NF; i++) if ($i == "mean") printf "%.0f\n", $(i+1) * n }')
tb=$(render_s base.pxs)
echo "3D shaders: cost per shaded pixel, one raycast phong sphere covering $cov of ${X}x${Y} pixels,"
echo "median px-raster -j 1 render time of $RUNS runs; ${#shaders[@]} shaders from $src; no shader: $(echo "$tb * 1000" | bc -l | xargs printf '%.1f') ms"
: > rows.txt
for row in "${shaders[@]}"; do
	IFS=$'\t' read -r name kind <<< "$row"
	printf 'ALL 1.0\n1\n%s %s\n0\n' "$name" "$(echo "$kind" | tr a-z A-Z)" > "$name.3dt"
	scene "$name.list" "$name.3dt"
	if ! px-parse -q "$name.list" > "$name.pxs" 2> err.txt || ! px-raster -q -x 8 -y 6 "$name.pxs" > /dev/null 2>> err.txt; then
		printf '%s\t%s\t-\t-\t%s\n' "$name" "$kind" "fails: $(head -1 err.txt)" >> rows.txt
		continue
	fi
	ts=$(render_s "$name.pxs")
	awk -v n="$name" -v k="$kind" -v t="$ts" -v b="$tb" -v c="$cov" \
		'BEGIN { printf "%s\t%s\t%.1f\t%.0f\t\n", n, k, t * 1000, (t - b) / c * 1e9 }' >> rows.txt
done
echo "(px-raster -v times to 1 ms, $(awk -v c="$cov" 'BEGIN { printf "%.0f", 1e6 / c }') ns per pixel here: smaller differences, negative ones included, are noise)"
printf '  %-16s %-10s %10s %14s\n' shader kind "time ms" "ns per pixel"
sort -t$'\t' -k4,4gr rows.txt | awk -F'\t' '{ printf "  %-16s %-10s %10s %14s %s\n", $1, $2, $3, $4, $5 }'
