# tests: px-raster (numerical stability at the extremes of scale and depth)
# requires: px-parse px-raster px-compare px-dump px-encode
load ../bats/helper

# scene S: the same objects, camera and light at S times the size. Every
# length in the scene scales together, so the picture must not change:
# the renderer may have no absolute epsilon anywhere.
scene() {
	local s=$1
	cp "$EX/box.spg" "$EX/box.ilm" .
	awk -v s="$s" 'BEGIN {
	  print "list\nframe_count 1\nobject_count 7"
	  printf "camera { location 0 %.17g %.17g coa 0 0 0 up 0 1 0 }\n", 3 * s, 10 * s
	  printf "light { type point location %.17g %.17g %.17g }\n", 5 * s, 8 * s, 6 * s
	  printf "geosphere { shade phong box.ilm scale %.17g shadow 0 1 0 %.17g }\n", s, 3 * s
	  printf "geocone { shade gouraud box.ilm scale %.17g translate 2 0 0 top_radius 0 shadow 0 1 0 %.17g raycast }\n", s, 3 * s
	  printf "geocylinder { shade alex box.ilm scale %.17g translate -2 0 0 }\n", s
	  printf "polygon { file box.spg shade phong box.ilm scale %.17g translate 0 -3 0 rotate_x 90 raycast }\n", s
	  printf "line { point %.17g 0 0 %.17g 0 0 shade gouraud 1 0 0 0 1 0 }\n", -5 * s, 5 * s
	}' > "s$s.list"
	px-parse "s$s.list" | px-raster -q -x 160 -y 120 > "s$s.pxs"
}

finite() { # stream: every plane free of NaN and Inf
	px-dump -s "$1" > dump.txt
	grep -q 'nan 0 inf 0' dump.txt
	! grep -E 'nan [1-9]|inf [1-9]|nonfinite [1-9]' dump.txt
}

@test "scale: 1e-6, 1 and 1e6 units give the same picture" {
	for s in 1e-6 1 1e6; do scene $s; finite s$s.pxs; done
	# the unit scene draws something of every kind (not an empty frame)
	px-dump -s s1.pxs | grep -q 'PLNE A min 0 max 1'
	# measured: rms 4e-8, max 3.6e-6 (float rounding of the shading);
	# a scale-dependent epsilon shows up as whole pixels off by 1
	px-compare -m 1e-4 s1.pxs s1e-6.pxs
	px-compare -m 1e-4 s1.pxs s1e6.pxs
}

@test "depth: near plane 1e-4 and surfaces 1e5 away 1e-4 apart stay ordered" {
	cat > red.ilm <<'EOF2'
KA 0 0 0
KD 0 0 0
KS 0 0 0
SPECN 1
LUM 1 0 0
no_of_sides 0
EOF2
	sed 's/LUM 1 0 0/LUM 0 0 1/' red.ilm > blue.ilm
	# the blue sphere's front lies 11 units (1e-4 relative) behind the red
	# one's and is slightly smaller on screen: not one blue pixel may show
	cat > d.list <<'EOF2'
list
frame_count 1
object_count 4
camera { location 0 0 0 coa 0 0 -1 near 1e-4 }
geosphere { shade constant red.ilm radius 10000 translate 0 0 -100000 }
geosphere { shade constant blue.ilm radius 9999 translate 0 0 -100010 }
geosphere { shade constant red.ilm radius 0.0001 translate 0.0003 0 -0.001 }
EOF2
	px-parse d.list | px-raster -q -x 200 -y 150 > d.pxs
	finite d.pxs
	px-encode -ppm - < d.pxs | pnmtoplainpnm | tail -n +4 | tr -s ' \n' '\n\n' | sed '/^$/d' |
		awk 'NR % 3 == 1 { r = $1 } NR % 3 == 0 { if ($1 > 0) blue++; if (r > 0) red++ }
		     END { print red + 0, blue + 0 }' > counts
	read red blue < counts
	[ "$blue" -eq 0 ]
	# each red sphere spans 0.1 rad, a radius of 75 / tan(22.5 deg) * 0.1 = 18.1
	# pixels: about pi * 18.1^2 = 1030 pixels each, far apart on screen
	[ "$red" -gt 1800 ] && [ "$red" -lt 2300 ]
}
