# tests: anitroll (deep hierarchies and long animations)
# requires: anitroll px-dump awk
load ../bats/helper

@test "a 1,000-level hierarchy composes to the closed-form position" {
	# node i translates 0.001 along its parent's x, then turns 0.09 degrees
	# about z: the particle at the bottom sits at 0.001 * sum(cos, sin of i * 0.09 deg)
	awk 'BEGIN { n = 1000; for (i = 0; i < n; i++) printf "quark { name q%d origin 0.001 0 0 rotate_z 0.09 children 1\n", i;
	  print "tachyon { name p shade gouraud 1 1 1 }"; for (i = 0; i < n; i++) print "}" }' > deep.atm
	printf 'frame_count 2\nshadow_plane 0 1 0 100\nactors 1\ndeep.atm { }\n' > deep.cnt
	anitroll deep.cnt > deep.pxs
	got=$(px-dump -l -f 2 deep.pxs | awk '$1 == "location" { print $2, $3 }')
	want=$(awk 'BEGIN { pi = atan2(0, -1); for (i = 0; i < 1000; i++) { t = i * 0.09 * pi / 180; x += 0.001 * cos(t); y += 0.001 * sin(t) } printf "%.17g %.17g\n", x, y }')
	awk -v g="$got" -v w="$want" 'BEGIN { split(g, a); split(w, b);
	  if ((a[1] - b[1])^2 + (a[2] - b[2])^2 > 1e-20 || a[1] == "") { print g " vs " w; exit 1 } }'
}

@test "thousands of frames: every frame is written, the last one included" {
	printf 'tachyon { name p shade gouraud 1 0 0 }\n' > p.atm
	printf 'frame_count 5000\nshadow_plane 0 1 0 100\nactors 1\np.atm { }\n' > long.cnt
	anitroll long.cnt > long.pxs
	px-dump -s long.pxs | tail -1 | grep -qx 'end: 5000 frames'
	px-dump -l -f 5000 long.pxs | grep -q 'frame 5000'
}
