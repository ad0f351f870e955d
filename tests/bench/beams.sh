#!/bin/bash
# tests/bench/beams.sh - what beam lights and their depth maps cost (part of
# `make bench`, called by tests/bench/run; PX_BIN as there).
#
# Scene: examples/beams.list (three beam lights: a projector with a filter
# image, a spot, a simple_beam_far wash; a floor and wall, a sphere, a
# box) at 640x480. For each setting: the median over RUNS (default 5) of
# px-raster -j 1 -v's frame time (which includes drawing the depth maps),
# and px-compare's RMS and max against -b 4096 (the finest map measured
# here). Rows: no beam lights at all (the beam records removed), beam
# lights without shadows (-n), and -b 128 .. 2048 (1024 is the default).
# Timings are printed, never asserted.
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
: "${PX_BIN:=$ROOT/bin}"
PATH="$PX_BIN:$PATH"
RUNS=${RUNS:-5}
X=640 Y=480
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
px-parse -q "$ROOT/examples/beams.list" > "$W/beams.pxs"
(cd "$ROOT/examples" && grep -v 'type beam_point\|type simple_beam' beams.list |
	sed 's/^object_count 8/object_count 5/' > "$W/nobeams.list" &&
	cp stage.spg stage.ilm box.spg box.ilm "$W/")
(cd "$W" && px-parse -q nobeams.list) > "$W/nobeams.pxs"

render_s() { # STREAM OPTS: the median frame time, seconds
	local t=() k
	for ((k = 0; k < RUNS; k++)); do
		t+=("$(px-raster -j 1 -v -x $X -y $Y $2 "$1" 2>&1 >/dev/null | sed -n 's/.*; \([0-9.]*\) s;.*/\1/p' | tail -1)")
	done
	printf '%s\n' "${t[@]}" | sort -g | awk '{ v[NR] = $1 } END { print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
err() { # OUT: "rms max" against the reference
	px-compare "$W/ref.pxs" "$1" | sed -n 1p |
		awk '{ for (i = 1; i <= NF; i++) { if ($i == "rms" && r == "") r = $(i+1); if ($i == "max" && m == "") m = $(i+1) }
			printf "%s %s", r, m; exit }'
}

px-raster -q -j 1 -x $X -y $Y -b 4096 "$W/beams.pxs" > "$W/ref.pxs"
echo "beam lights, examples/beams.list 640x480 (3 beams), px-raster -j 1 frame time, error against -b 4096:"
printf '  %-26s %10s %10s %8s\n' setting "frame" rms max
row() { # NAME STREAM OPTS
	local t
	t=$(render_s "$2" "$3")
	px-raster -q -j 1 -x $X -y $Y $3 "$2" > "$W/out.pxs"
	read -r r m <<< "$(err "$W/out.pxs")"
	printf '  %-26s %7.1f ms %10s %8s\n' "$1" "$(echo "$t * 1000" | bc -l)" "$r" "$m"
}
row "no beam lights" "$W/nobeams.pxs" ""
row "beams, no shadows (-n)" "$W/beams.pxs" "-n"
for b in 128 256 512 1024 2048; do
	row "beams, -b $b" "$W/beams.pxs" "-b $b"
done
