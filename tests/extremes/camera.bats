# tests: px-raster (camera at the extremes)
# requires: px-parse px-raster px-dump px-compare
load ../bats/helper

setup() {
	T="$BATS_TEST_TMPDIR"
	cd "$T" || return 1
	cp "$EX/box.spg" "$EX/box.ilm" .
	printf 'KA 0 0 0\nKD 0 0 0\nKS 0 0 0\nSPECN 1\nLUM 1 1 1\nno_of_sides 0\n' > lum.ilm
	printf 'KA 0.2 0.2 0.2\nKD 0.7 0.6 0.5\nKS 0.4 0.4 0.4\nSPECN 20\nLUM 0 0 0\nno_of_sides 0\n' > mat.ilm
}

scene() { # NAME CAMERA OBJECT...: NAME.pxs at 160x120
	local n=$1 c=$2
	shift 2
	{ printf 'list\nframe_count 1\nobject_count %d\n%s\n' $(($# + 2)) "$c"
	  echo 'light { type point location 4 6 5 }'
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

field() { # STREAM PLANE NAME: a statistic of px-dump -s
	awk -v p="$2" -v f="$3" '$1 == "PLNE" && $2 == p { for (i = 3; i <= NF; i++) if ($i == f) print $(i+1) }' "$1.pxs.txt"
}

objects=(
	'geosphere { shade phong box.ilm translate 1 0 0 axis 1 0.5 0.8 }'
	'polygon { file box.spg shade phong box.ilm scale 0.3 translate -1 0.5 0 rotate_y 30 }'
	'geocone { shade gouraud box.ilm top_radius 0 translate 0 1 -1 raycast }'
)

@test "camera: up parallel to the view direction warns and uses the least parallel world axis" {
	# view direction -(1 2 3): its smallest component is x, so x is the axis
	{ printf 'list\nframe_count 1\nobject_count 4\ncamera { location 1 2 3 coa 0 0 0 up 2 4 6 }\n'
	  printf '%s\n' "${objects[@]}"; } > p.list
	px-parse p.list > p.in
	run --separate-stderr px-raster -x 160 -y 120 p.in
	[ "$status" -eq 0 ]
	[[ "$stderr" == *"camera up is parallel to the view direction; using the world axis least parallel to it"* ]]
	scene par 'camera { location 1 2 3 coa 0 0 0 up 2 4 6 }' "${objects[@]}"
	scene x 'camera { location 1 2 3 coa 0 0 0 up 1 0 0 }' "${objects[@]}"
	[ "$(field par A max)" = 1 ]
	px-compare -m 0 par.pxs x.pxs
	# the opposite direction is parallel too
	scene anti 'camera { location 1 2 3 coa 0 0 0 up -1 -2 -3 }' "${objects[@]}"
	px-compare -m 0 anti.pxs x.pxs
}

@test "camera: coa equal to location is the documented error, nothing written" {
	{ printf 'list\nframe_count 1\nobject_count 2\ncamera { location 1 2 3 coa 1 2 3 }\n'
	  printf '%s\n' "${objects[0]}"; } > c.list
	px-parse c.list > c.in
	run --separate-stderr px-raster -x 40 -y 30 c.in
	fails_with 1 "px-raster: frame 1: camera coa equals location"
}

@test "camera: a floor straddling the near plane looks the same as the floor in front of it" {
	# camera 1 above the floor looking level: the bottom row sees the floor
	# 1 / tan(22.5 deg) = 2.41 away, so a floor from z = +10 (behind the
	# camera, through the near plane) and one from z = -1 show the same
	printf '4 1 0\n-50 0 10\n-50 0 -100\n50 0 -100\n50 0 10\n4 1 2 3 4\n' > a.spg
	printf '4 1 0\n-50 0 -1\n-50 0 -100\n50 0 -100\n50 0 -1\n4 1 2 3 4\n' > b.spg
	for n in a b; do
		scene $n 'camera { location 0 1 0 coa 0 1 -10 near 0.01 }' "polygon { file $n.spg shade phong mat.ilm }"
	done
	# the floor fills the lower half up to its far edge, 0.57 degrees (1.5
	# rows) below the horizon
	awk -v m="$(field a A mean)" 'BEGIN { exit !(m > (60 - 2.5) / 120 && m < (60 - 0.5) / 120) }'
	px-compare -m 2e-6 a.pxs b.pxs
	# raycast depth: both exact, equal
	for n in a b; do
		scene r$n 'camera { location 0 1 0 coa 0 1 -10 near 0.01 }' "polygon { file $n.spg shade phong mat.ilm raycast }"
	done
	px-compare -m 2e-6 ra.pxs rb.pxs
}

@test "camera: a sphere cut by the near plane writes no depth nearer than it" {
	# the sphere spans depths 0.2 .. 2.2; the near plane at 0.5 cuts it
	for r in "" raycast; do
		scene s 'camera { location 0 0 0 coa 0 0 -1 near 0.5 }' "geosphere { shade phong box.ilm translate 0 0 -1.2 $r }" \
			"geocylinder { shade alex box.ilm radius 0.3 length 4 translate 0.6 0 -1 rotate_x 90 $r }"
		awk -v z="$(field s Z min)" 'BEGIN { exit !(z >= 0.5 * (1 - 1e-6)) }'
		[ "$(field s A max)" = 1 ]
	done
}

@test "camera: objects wholly behind the camera draw nothing" {
	{ echo 4 4; for y in 2 1 -1 -2; do for x in -2 -1 1 2; do echo "$x $y 0"; done; done; } > two.sp
	scene b 'camera { location 0 0 0 coa 0 0 -1 }' \
		'geosphere { shade phong box.ilm translate 0 0 3 }' \
		'geosphere { shade phong box.ilm translate 0 0 3 raycast }' \
		'polygon { file box.spg shade phong box.ilm translate 0 0 6 }' \
		'geocone { shade gouraud box.ilm top_radius 0 translate 1 0 2 raycast }' \
		'spatch { file two.sp shade constant lum.ilm translate 0 0 4 }' \
		'line { point -1 0 1 1 0 5 shade gouraud 1 0 0 0 1 0 }' \
		'particle { location 0 0 2 shade gouraud 1 1 1 }'
	[ "$(field b A max)" = 0 ]
	grep -q 'PLNE Z min - max - mean - count 0 ' b.pxs.txt
}
