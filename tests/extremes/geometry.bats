# tests: px-raster (degenerate and extreme geometry)
# requires: px-parse px-raster px-dump px-compare
load ../bats/helper

# Every case: all planes finite (px-dump -s: nan 0 inf 0), and a covered
# pixel count (A mean x pixels) against a formula. The camera sits on +z
# looking at the origin, fov 45 in a 160x120 frame: a length L at depth D
# is L * F / D pixels with F = 60 / tan(22.5 deg) = 144.853.

setup() {
	T="$BATS_TEST_TMPDIR"
	cd "$T" || return 1
	# emissive white: constant shading gives exactly 1 wherever drawn
	printf 'KA 0 0 0\nKD 0 0 0\nKS 0 0 0\nSPECN 1\nLUM 1 1 1\nno_of_sides 0\n' > lum.ilm
}

render() { # NAME DISTANCE OBJECT...: NAME.pxs, the camera DISTANCE from the origin
	local n=$1 d=$2
	shift 2
	{ printf 'list\nframe_count 1\nobject_count %d\ncamera { location 0 0 %s coa 0 0 0 }\n' $(($# + 1)) "$d"
	  printf '%s\n' "$@"; } > "$n.list"
	px-parse "$n.list" | px-raster -q -x 160 -y 120 > "$n.pxs"
	finite "$n.pxs"
}

finite() {
	px-dump -s "$1" > "$1.txt"
	grep -q 'nonfinite 0' "$1.txt"
	! grep -E 'nan [1-9]|inf [1-9]' "$1.txt"
	[ "$(grep -c 'nan 0 inf 0' "$1.txt")" -eq 5 ]
}

covered() { # STREAM: pixels with A > 0, from the A plane's mean
	awk '$1 == "PLNE" && $2 == "A" { for (i = 3; i <= NF; i++) if ($i == "mean") printf "%.0f\n", $(i+1) * 160 * 120 }' "$1.pxs.txt"
}

within() { # GOT LOW HIGH
	awk -v g="$1" -v l="$2" -v h="$3" 'BEGIN { if (g < l || g > h) { print "got " g ", expected " l " .. " h; exit 1 } }'
}

@test "geometry: zero-area and collinear polygons draw nothing filled, their edges as wireframe" {
	printf '6 2 0\n0 0 0\n0 0 0\n0 0 0\n-1 0 0\n0 0 0\n1 0 0\n3 1 2 3\n3 4 5 6\n' > deg.spg
	render f 5 'polygon { file deg.spg shade constant lum.ilm }' 'polygon { file deg.spg shade phong lum.ilm raycast }'
	[ "$(covered f)" -eq 0 ]
	render w 5 'polygon { file deg.spg shade wfbw }'
	# the collinear triangle's edges: the segment from -1 to 1, 2F/5 = 58 pixels
	within "$(covered w)" 56 61
}

@test "geometry: a symmetric bowtie has no area (draws nothing), its 4 edges draw as lines" {
	printf '4 1 0\n-1 -1 0\n1 1 0\n1 -1 0\n-1 1 0\n4 1 2 3 4\n' > bow.spg
	render f 5 'polygon { file bow.spg shade constant lum.ilm }'
	[ "$(covered f)" -eq 0 ]
	render w 5 'polygon { file bow.spg shade wfbw }'
	# four lines each 2F/5 = 57.9 pixels long in their major direction, the
	# ends shared and the diagonals crossing: about 4 * 58 - 5
	within "$(covered w)" 215 235
}

@test "geometry: a self-intersecting quad draws at least its front fan triangle, at most both" {
	# fan triangles (1 2 3): area 2, clockwise (front); (1 3 4): area 1.5, the other way
	printf '4 1 0\n-1 1 0\n1 1 0\n-1 -1 0\n0.5 -1 0\n4 1 2 3 4\n' > bow.spg
	render f 5 'polygon { file bow.spg shade constant lum.ilm }'
	f2=$(awk 'BEGIN { f = 144.853 / 5; print f * f }')
	within "$(covered f)" "$(echo "0.97 * 2 * $f2" | bc -l)" "$(echo "1.03 * 3.5 * $f2" | bc -l)"
}

@test "geometry: a non-planar quad covers its projected outline" {
	# corner 2 lifted 1 towards the camera: at depth 4 it projects 5/4 as far
	printf '4 1 0\n-1 1 0\n1 1 1\n1 -1 0\n-1 -1 0\n4 1 2 3 4\n' > np.spg
	render f 5 'polygon { file np.spg shade phong lum.ilm }'
	# shoelace of (-1 1) (1.25 1.25) (1 -1) (-1 -1): 4.5 units at 28.97 px per unit
	a=$(awk 'BEGIN { f = 144.853 / 5; print 4.5 * f * f }')
	within "$(covered f)" "$(echo "0.98 * $a" | bc -l)" "$(echo "1.02 * $a" | bc -l)"
}

@test "geometry: a sphere of radius 1e-9 seen from 5e-9 is the unit sphere seen from 5" {
	render tiny 5e-9 'geosphere { radius 1e-9 shade phong lum.ilm raycast }'
	render unit 5 'geosphere { radius 1 shade phong lum.ilm raycast }'
	px-compare -m 1e-5 tiny.pxs unit.pxs
	# the silhouette: a circle of radius F tan(asin(1/5)) = 29.57 pixels
	a=$(awk 'BEGIN { r = 144.853 * 0.2 / sqrt(0.96); print 3.14159265 * r * r }')
	within "$(covered tiny)" "$(echo "0.99 * $a" | bc -l)" "$(echo "1.01 * $a" | bc -l)"
	# from 5 units away it is far below a pixel: nothing, or one pixel
	render far 5 'geosphere { radius 1e-9 shade phong lum.ilm }' 'geosphere { radius 1e-9 shade gouraud lum.ilm raycast }'
	within "$(covered far)" 0 1
}

@test "geometry: a cone with both radii 0 draws nothing, scanline or raycast, and harms nothing" {
	render c 5 'geocone { top_radius 0 bottom_radius 0 shade phong lum.ilm }' \
		'geocone { top_radius 0 bottom_radius 0 shade phong lum.ilm raycast shadow 0 1 0 1 }' \
		'geocone { top_radius 0 bottom_radius 0 shade wfbw }'
	[ "$(covered c)" -eq 0 ]
}

@test "geometry: spatch with all knots coincident draws at most a pixel" {
	{ echo 4 4; for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16; do echo 0.5 0.5 0; done; } > one.sp
	render s 5 'spatch { file one.sp shade phong lum.ilm }' 'spatch { file one.sp shade pconstant lum.ilm raycast }'
	within "$(covered s)" 0 1
}

@test "geometry: spatch with two coincident knot columns: the degenerate patch is a sliver" {
	# columns at x = -2 -1 -1 1 2, rows at y = 2 1 -1 -2, all in z = 0.
	# Patch 2 interpolates x -1..1, y 1..-1 monotonically: the square. Patch 1
	# runs from x -1 back to -1 with Catmull-Rom tangents 0.5 and 1:
	# x(t) = -1 + 0.5 (t^3 - 2t^2 + t) + (t^3 - t^2), which swings out to
	# x = -1.1174 (t = 0.738): the two cover x -1.1174..1 over y -1..1
	{ echo 4 5; for y in 2 1 -1 -2; do for x in -2 -1 -1 1 2; do echo "$x $y 0"; done; done; } > two.sp
	render s 5 'spatch { file two.sp shade constant lum.ilm }'
	render p 5 'spatch { file two.sp shade pphong lum.ilm raycast }'
	a=$(awk 'BEGIN { m = 0; for (t = 0; t <= 1; t += 1e-4) { x = -1 + 0.5 * (t^3 - 2 * t^2 + t) + (t^3 - t^2); if (x < m) m = x }
		f = 144.853 / 5; print (1 - m) * 2 * f * f }')
	for n in s p; do
		within "$(covered $n)" "$(echo "0.985 * $a" | bc -l)" "$(echo "1.015 * $a" | bc -l)"
	done
}
