# tests: px-sbfast
# requires: px-parse px-dump px-compare
# Stability at the extremes for sbfast terrain: octave counts, H,
# lacunarity near 1, cameras under the terrain and looking straight down
# or up, terrain scaled by 1e-3 and 1e3. Every plane stays finite.
load ../bats/helper

# scene SCALE CAMLOC COA UP [ATTR...]: default_alt terrain scaled by SCALE
scene() {
	local s=$1 loc=$2 coa=$3 up=$4
	shift 4
	{
		printf 'list\nframe_count 1\nobject_count 3\n'
		printf 'camera {\n\tlocation %s\n\tcoa %s\n\tup %s\n}\n' "$loc" "$coa" "$up"
		printf 'light {\n\ttype far\n\tdirection -1 -1 -0.5\n}\n'
		printf 'sbfast {\n\tscale %s\n\tback %s\n' "$s" "$(awk -v s="$s" 'BEGIN { print 60 * s }')"
		for a in "$@"; do printf '\t%s\n' "$a"; done
		printf '}\n'
	} >x.list
}

# render W H: x.list through px-sbfast, checked finite; the stream in r.pxs
render() {
	px-parse x.list | px-sbfast -q -x "$1" -y "$2" >r.pxs
	px-dump -d r.pxs | grep PLNE >planes
	cat planes
	[ "$(grep -c 'nan 0 inf 0' planes)" -eq 5 ]
}

lit() {
	px-dump -s r.pxs | grep -q 'PLNE A min 0 max 1 \|PLNE A min 1 max 1 '
}

@test "terrain extremes: octaves 1 and 128 render finite; 0.5 is refused" {
	scene 1 "0 2 5" "0 1.5 0" "0 1 0" "octaves 1"
	render 48 36
	lit
	scene 1 "0 2 5" "0 1.5 0" "0 1 0" "octaves 128"
	render 48 36
	lit
	scene 1 "0 2 5" "0 1.5 0" "0 1 0" "octaves 0.5"
	run --separate-stderr bash -c 'px-parse x.list | px-sbfast -x 8 -y 8'
	fails_with 1 "octaves 0.5 is out of range"
}

@test "terrain extremes: H 0 and 10, lacunarity 1.01 and 1000" {
	for a in "h 0" "h 10" "lacunarity 1.01" "lacunarity 1000"; do
		scene 1 "0 2 5" "0 1.5 0" "0 1 0" "$a" "octaves 20"
		render 32 24
	done
}

@test "terrain extremes: a camera under the terrain sees its underside" {
	scene 1 "0 -0.5 5" "0 -0.5 0" "0 1 0" "displacement x_alt" "octaves 8"
	render 48 36
	lit
}

@test "terrain extremes: looking straight down and straight up" {
	scene 1 "0 5 0" "0 0 0" "0 0 -1" "octaves 8"
	render 32 32
	grep -q 'PLNE A min 1 max 1 ' planes
	scene 1 "0 5 0" "0 10 0" "0 0 -1" "octaves 8"
	render 32 32
	grep -q 'PLNE A min 0 max 0 ' planes
}

@test "terrain extremes: scaled by 1e-3 and 1e3 with the camera, the same picture" {
	scene 1 "0 2 5" "0 1.5 0" "0 1 0" "octaves 8"
	render 64 48
	mv r.pxs one.pxs
	scene 0.001 "0 0.002 0.005" "0 0.0015 0" "0 1 0" "octaves 8"
	render 64 48
	mv r.pxs small.pxs
	scene 1000 "0 2000 5000" "0 1500 0" "0 1 0" "octaves 8"
	render 64 48
	mv r.pxs big.pxs
	run px-compare -t 0.02 one.pxs small.pxs
	echo "$output"
	[ "$status" -eq 0 ]
	run px-compare -t 0.02 one.pxs big.pxs
	echo "$output"
	[ "$status" -eq 0 ]
}
