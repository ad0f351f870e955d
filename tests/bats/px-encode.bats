# tests: px-encode
# requires: px-pattern sgitopnm pngtopam pamtopnm pnmtoplainpnm pamfile pnmtopng python3
load helper

# ramp_expect W H N FRAME MAXVAL [GAMMA] [cR cG cB]: the samples px-encode
# must write for frame FRAME of `px-pattern -x W -y H -n N` (px-pattern(1)),
# clamped, gamma-corrected and rounded half up (px-encode(1)), one a line.
ramp_expect() {
	awk -v W="$1" -v H="$2" -v N="$3" -v f="$4" -v M="$5" -v g="${6:-1}" \
	    -v cr="${7:-1}" -v cg="${8:-1}" -v cb="${9:-1}" '
	function q(v) { if (v < 0) v = 0; if (v > 1) v = 1; if (g != 1 && v > 0) v = exp(log(v) / g); return int(v * M + 0.5) }
	BEGIN { for (y = 0; y < H; y++) for (x = 0; x < W; x++)
		print q(cr * (x + 0.5) / W) "\n" q(cg * (y + 0.5) / H) "\n" q(cb * f / (N + 1)) }'
}

# samples: a netpbm image on stdin -> "W H MAXVAL" then its samples, one a line
samples() {
	pnmtoplainpnm | tr -s ' \n\t' '\n\n\n' | sed -e '/^$/d' -e '1d'
}

@test "px-encode -rgb: IRIS RGB series read back by sgitopnm matches the formula" {
	px-pattern -x 8 -y 6 -n 3 | px-encode -rgb out
	[ "$(ls)" = "$(printf 'out.00000.rgb\nout.00001.rgb\nout.00002.rgb')" ]
	for f in 1 2 3; do
		sgitopnm "out.0000$((f - 1)).rgb" 2>/dev/null | samples > got
		diff got <({ echo 8; echo 6; echo 255; ramp_expect 8 6 3 $f 255; })
	done
}

@test "px-encode -png: PNG series read back by pngtopam matches the formula" {
	px-pattern -x 8 -y 6 -n 3 | px-encode -png p
	for f in 1 2 3; do
		pngtopam "p.0000$((f - 1)).png" | samples > got
		diff got <({ echo 8; echo 6; echo 255; ramp_expect 8 6 3 $f 255; })
	done
}

@test "px-encode -16: 16-bit PNG and RGB" {
	px-pattern -x 8 -y 6 -n 1 | px-encode -png p -rgb r -16
	pngtopam p.00000.png | samples > got
	diff got <({ echo 8; echo 6; echo 65535; ramp_expect 8 6 1 1 65535; })
	sgitopnm r.00000.rgb 2>/dev/null | samples > got
	diff got <({ echo 8; echo 6; echo 65535; ramp_expect 8 6 1 1 65535; })
}

@test "px-encode -ppm NAME: P6 series" {
	px-pattern -x 8 -y 6 -n 2 | px-encode -ppm s
	pamfile s.00001.ppm | grep -q 'PPM raw, 8 by 6  maxval 255'
	samples < s.00001.ppm > got
	diff got <({ echo 8; echo 6; echo 255; ramp_expect 8 6 2 2 255; })
}

@test "px-encode -ppm -: one multi-image PPM stream on stdout" {
	px-pattern -x 8 -y 6 -n 3 | px-encode -ppm - > all.ppm
	[ "$(pamfile -count all.ppm | awk '{print $NF}')" = 3 ] || [ "$(pamfile -allimages all.ppm | wc -l)" = 3 ]
	# pnmtopng takes the first image
	pnmtopng < all.ppm > first.png
	pngtopam first.png | samples > got
	diff got <({ echo 8; echo 6; echo 255; ramp_expect 8 6 3 1 255; })
	# the third image, split out independently of pixcon by byte count
	python3 -c 'import sys; d = open("all.ppm","rb").read(); n = len(d) // 3; sys.stdout.buffer.write(d[2*n:])' > third.ppm
	samples < third.ppm > got
	diff got <({ echo 8; echo 6; echo 255; ramp_expect 8 6 3 3 255; })
}

@test "px-encode: values outside [0,1] are clamped, half rounds up" {
	px-pattern -x 2 -y 1 -k solid -c 2 0.5 -1 | px-encode -ppm - | samples > got
	diff got <(printf '2\n1\n255\n255\n128\n0\n255\n128\n0\n')
}

@test "px-encode -g: gamma correction v^(1/g)" {
	px-pattern -x 8 -y 6 -n 1 | px-encode -g 2.2 -png g
	pngtopam g.00000.png | samples > got
	diff got <({ echo 8; echo 6; echo 255; ramp_expect 8 6 1 1 255 2.2; })
}

@test "px-encode -alpha: coverage as a fourth channel in PNG and RGB" {
	px-pattern -x 4 -y 2 -a 0.25 | px-encode -alpha -png a -rgb a
	file a.00000.png | grep -q 'RGBA'
	pngtopam -alpha a.00000.png | samples > got
	diff got <(printf '4\n2\n255\n'; for i in 1 2 3 4 5 6 7 8; do echo 64; done)
	sgitopnm -channel=3 a.00000.rgb 2>/dev/null | samples > got
	diff got <(printf '4\n2\n255\n'; for i in 1 2 3 4 5 6 7 8; do echo 64; done)
	# the stream's colour is premultiplied by coverage; image files hold
	# unassociated colour, so the ramp comes back undivided: R = (x+0.5)/4,
	# G = (y+0.5)/2, B = 1/2 (frame 1 of 1)
	pngtopam a.00000.png | samples > got
	diff got <(printf '4\n2\n255\n'; for g in 64 191; do for r in 32 96 159 223; do printf '%s\n' $r $g 128; done; done)
	# without -alpha there is none
	px-pattern -x 4 -y 2 | px-encode -png n
	file n.00000.png | grep -q 'RGB,'
}

@test "px-encode: a larger image with long runs survives RLE" {
	px-pattern -x 300 -y 40 -k checker -s 130 -n 2 | px-encode -rgb c
	sgitopnm c.00001.rgb 2>/dev/null | samples > got
	awk 'BEGIN { print 300; print 40; print 255;
		for (y = 0; y < 40; y++) for (x = 0; x < 300; x++) { on = (int(x / 130) + int(y / 130) + 1) % 2 == 0; for (c = 0; c < 3; c++) print on * 255 } }' > want
	diff got want
}

@test "px-encode: reads the stream from a named file" {
	px-pattern -x 3 -y 2 > s.pxs
	px-encode -png f s.pxs
	[ -f f.00000.png ]
}

# make_noraster OUT: a two-frame stream whose frame 2 has no raster
make_noraster() {
	px-pattern -x 2 -y 2 -n 1 > one.pxs
	python3 - one.pxs "$1" <<'PY'
import struct, sys, zlib
d = open(sys.argv[1], 'rb').read()
def rec(t, p): h = t + struct.pack('<I', len(p)); return h + p + struct.pack('<I', zlib.crc32(h + p))
d = d[:-16]  # drop END 1
d += rec(b'FRAM', struct.pack('<I', 2)) + rec(b'FEND', struct.pack('<I', 2)) + rec(b'END ', struct.pack('<I', 2))
open(sys.argv[2], 'wb').write(d)
PY
}

@test "px-encode: a frame without a raster is an error" {
	make_noraster nr.pxs
	run --separate-stderr px-encode -png x nr.pxs
	fails_with 1 "frame 2 has no raster: put px-raster before px-encode"
	[ -f x.00000.png ]
	[ ! -e x.00001.png ]
}

@test "px-encode: a truncated stream is an error and leaves no file for that frame" {
	px-pattern -x 16 -y 16 -n 2 > s.pxs
	head -c $(( $(stat -c %s s.pxs) - 100 )) s.pxs > cut.pxs
	run --separate-stderr px-encode -rgb t cut.pxs
	fails_with 1 "truncated"
	[ -f t.00000.rgb ]
	[ "$(ls -A | grep -c '^t\.')" = 1 ]
	[ -z "$(ls -A | grep '^\.px-')" ]
}

@test "px-encode: an output file that cannot be created is exit 2, nothing left" {
	px-pattern -x 4 -y 4 > s.pxs
	touch plain
	run --separate-stderr px-encode -png plain/x s.pxs
	fails_with 2 "plain/x.00000.png: cannot create a temporary file"
	mkdir ro
	if [ "$(id -u)" != 0 ]; then
		chmod 555 ro
		run --separate-stderr px-encode -rgb ro/x s.pxs
		fails_with 2 "Permission denied"
	fi
	[ -z "$(ls -A ro)" ]
}

@test "px-encode -ppm -: a full disk is exit 2" {
	[ -w /dev/full ] || skip "no /dev/full"
	run bash -c 'px-pattern -x 64 -y 64 -n 2 | px-encode -ppm - > /dev/full'
	[ "$status" -eq 2 ]
	[[ "$output" == *"write error"* ]]
}

@test "px-encode -ppm -: a closed pipe ends quietly" {
	run bash -c 'set -o pipefail; px-pattern -x 256 -y 256 -n 20 | px-encode -ppm - | head -c 10 > /dev/null'
	[ "$status" -eq 0 ]
}

@test "px-encode: an interrupted run leaves only complete files" {
	px-pattern -x 2000 -y 2000 -n 3 > big.pxs
	px-encode -png big -16 -alpha big.pxs & pid=$!
	# wait until a temporary file is being written, then interrupt
	for i in $(seq 200); do
		[ -n "$(ls -A | grep '^\.px-')" ] && break
		sleep 0.05
	done
	[ -n "$(ls -A | grep '^\.px-')" ]
	kill -TERM $pid
	st=0
	wait $pid || st=$?
	[ "$st" -eq 143 ]
	[ -z "$(ls -A | grep '^\.px-')" ]
	for f in big.*.png; do
		[ -e "$f" ] || continue
		pngtopam "$f" > /dev/null
	done
}

@test "px-encode: usage errors" {
	px-pattern -x 2 -y 2 > s.pxs
	run --separate-stderr px-encode s.pxs
	fails_with 1 "no output"
	run --separate-stderr px-encode -png - s.pxs
	fails_with 1 "only -ppm can write to standard output"
	run --separate-stderr px-encode -png x -g 0 s.pxs
	fails_with 1 "gamma must be a number above 0"
	run --separate-stderr px-encode -png x -zap s.pxs
	fails_with 1 "unknown option '-zap'"
	run --separate-stderr px-encode -png
	fails_with 1 "-png needs a series NAME"
	run --separate-stderr px-encode -png x missing.pxs
	fails_with 1 "missing.pxs: No such file"
	run --separate-stderr px-encode -png x s.pxs s.pxs
	fails_with 1 "more than one input"
	[ -z "$(ls -A | grep -E '^(x\.|\.px-)')" ]
}

@test "px-encode: not a stream" {
	echo hello > h.txt
	run --separate-stderr px-encode -png x h.txt
	fails_with 1 "not a pixcon stream"
}

@test "px-encode -ppm -: refuses a terminal" {
	command -v script >/dev/null || skip "script(1) not installed"
	px-pattern -x 2 -y 2 > s.pxs
	run script -qec "$PX_BIN/px-encode -ppm - $T/s.pxs" /dev/null
	[ "$status" -eq 1 ]
	[[ "$output" == *"refusing to write images to a terminal"* ]]
}

@test "px-encode: -v reports timing, -h and --version" {
	px-pattern -x 2 -y 2 -n 2 > s.pxs
	run --separate-stderr px-encode -v -png x s.pxs
	[ "$status" -eq 0 ]
	[[ "$stderr" == *"2 frames in"* ]]
	run px-encode -h
	[[ "$output" == usage:* ]]
	run px-encode --version
	[[ "$output" == "px-encode (pixcon) "* ]]
}
