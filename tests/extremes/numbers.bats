# tests: px-parse (numbers at the extremes in every numeric field)
# requires: px-parse px-raster px-dump
load ../bats/helper

# px-list(5): numbers are whole strtod tokens; NaN and infinities are
# refused with "not a finite number", hexadecimal floats and magnitudes
# above 1e18 with "number out of range",
# subnormal values are kept as written. The data files (.spg, .ilm, .sp)
# read numbers the same way.

camera_with() { # VALUE: a scene whose camera location holds VALUE
	printf 'list\nframe_count 1\nobject_count 1\ncamera { location 0 0 %s }\n' "$1" > n.list
}

@test "numbers: nan, inf, -inf, 1e308 and hex floats in a .list are refused, nothing written" {
	for v in nan NaN inf -inf infinity 1e308 -1e308 1.1e18 0x1p3; do
		camera_with "$v"
		run --separate-stderr px-parse n.list
		fails_with 1 "px-parse: n.list:4:23: $(num_msg "$v"): '$v'"
	done
}

@test "numbers: 1e18 and a denormal are accepted and kept exactly" {
	camera_with 1e18
	px-parse n.list | px-dump | grep -q 'location 0 0 1e+18 '
	printf 'list\nframe_count 1\nobject_count 1\ngeosphere { translate 4.9e-324 0 0 radius 1e-310 }\n' > d.list
	px-parse d.list > d.pxs
	# the smallest subnormal double, printed by px-dump in the shortest form
	# that reads back to it
	px-dump d.pxs | grep -q 'xform 1 0 0 5e-324 0 '
	python3 -c 'import sys; sys.exit(float("5e-324") != 4.9406564584124654e-324)'
	# 1e-310 is the subnormal double 9.99999999999997e-311 (48 bits left)
	px-dump d.pxs | grep -o 'axis [^ ]* [^ ]* [^ ]*' |
		python3 -c 'import sys; v = sys.stdin.read().split()[1:]; sys.exit(not all(float(x) == 1e-310 for x in v))'
	# and it renders: a sphere 1e-310 across draws no pixel, all finite
	px-raster -q -x 40 -y 30 d.pxs | px-dump -s > s.txt
	grep -q 'nonfinite 0' s.txt
	grep -q 'PLNE A min 0 max 0 mean 0 nan 0 inf 0' s.txt
}

@test "numbers: nan and inf in .spg vertices, .ilm colours and .sp knots are refused" {
	printf '3 1 0\n0 0 0\nnan 1 0\n1 0 0\n3 1 2 3\n' > b.spg
	printf 'list\nframe_count 1\nobject_count 1\npolygon { file b.spg shade wfbw }\n' > p.list
	run --separate-stderr px-parse p.list
	fails_with 1 "px-parse: b.spg:3:1: not a finite number: 'nan'"

	printf 'KA 0 0 0\nKD 0 inf 0\nKS 0 0 0\nSPECN 1\nLUM 0 0 0\nno_of_sides 0\n' > b.ilm
	printf 'list\nframe_count 1\nobject_count 1\ngeosphere { shade constant b.ilm }\n' > q.list
	run --separate-stderr px-parse q.list
	fails_with 1 "px-parse: b.ilm:2:6: not a finite number: 'inf'"

	{ echo 4 4; for i in 0 1 2 3; do for j in 0 1 2 3; do
		if [ $i = 2 ] && [ $j = 1 ]; then echo "$j 1e308 $i"; else echo "$j 0 $i"; fi; done; done; } > b.sp
	printf 'list\nframe_count 1\nobject_count 1\nspatch { file b.sp shade wfbw }\n' > s.list
	run --separate-stderr px-parse s.list
	fails_with 1 "px-parse: b.sp:11:3: number out of range: '1e308'"
}

@test "numbers: a denormal SPECN and KD render finite pixels" {
	printf 'KA 0.5 0.5 0.5\nKD 1e-310 0 0\nKS 1 1 1\nSPECN 1e-310\nLUM 0 0 0\nno_of_sides 0\n' > m.ilm
	printf 'list\nframe_count 1\nobject_count 2\ncamera { location 0 0 5 }\ngeosphere { shade phong m.ilm }\n' > m.list
	px-parse m.list | px-raster -q -x 80 -y 60 > m.pxs
	px-dump -s m.pxs > s.txt
	grep -q 'nonfinite 0' s.txt
	! grep -E 'nan [1-9]|inf [1-9]' s.txt
	# SPECN 1e-310 is (R.V)^tiny = 1 where lit: the default far light
	# (0 0 -1, ambient 0.3, diffuse 0.7) gives at most 0.5 * 0.3 + 0.7 * (0 + 1)
	awk '$1 == "PLNE" && $2 == "G" { for (i = 3; i <= NF; i++) if ($i == "max") m = $(i+1)
		exit !(m > 0.8 && m <= 0.85 + 1e-6) }' s.txt
}
