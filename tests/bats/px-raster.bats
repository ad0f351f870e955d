# tests: px-raster
# requires: px-parse px-dump px-compare python3
load helper

# records.py: an independent reader of the stream's record layout (see
# px-stream(5)): "list FILE" prints TYPE, the primitive of OBJ records and
# a digest of each payload; "inject IN OUT" adds an unknown XTRA record
# before the first frame and inside every frame.
write_tools() {
	cat >"$T/records.py" <<'EOF'
import hashlib, struct, sys, zlib
def records(data):
    end = data.index(b"\n\n") + 2
    hdr, pos, out = data[:end], end, []
    while pos < len(data):
        t = data[pos:pos + 4]
        n, = struct.unpack("<I", data[pos + 4:pos + 8])
        p = data[pos + 8:pos + 8 + n]
        crc, = struct.unpack("<I", data[pos + 8 + n:pos + 12 + n])
        assert zlib.crc32(data[pos:pos + 8 + n]) == crc
        out.append((t, p))
        pos += 12 + n
    return hdr, out
def rec(t, p):
    h = t + struct.pack("<I", len(p)) + p
    return h + struct.pack("<I", zlib.crc32(h))
cmd, name = sys.argv[1], sys.argv[2]
hdr, recs = records(open(name, "rb").read())
if cmd == "list":
    for t, p in recs:
        prim = struct.unpack("<H", p[:2])[0] if t == b"OBJ " else "-"
        print(t.decode().strip(), prim, len(p), hashlib.sha1(p).hexdigest())
else:
    out = [hdr]
    first = True
    for t, p in recs:
        if t == b"FRAM" and first:
            out.append(rec(b"XTRA", b"before"))
            first = False
        out.append(rec(t, p))
        if t == b"FRAM":
            out.append(rec(b"XTRA", b"inside" + p))
    open(sys.argv[3], "wb").write(b"".join(out))
EOF
}

scene() { # a box, a sphere, a cone, camera and light, 2 frames
	cp "$ROOT/examples/box.spg" "$ROOT/examples/box.ilm" "$T/"
	cat >"$T/s.list" <<'EOF'
list
frame_count 2
object_count 9
camera { frame 1 location 0 0 10 coa 0 0 0 }
light { frame 1 type point location 4 5 10 fatt 0 0.05 0.5 }
polygon { frame 1 file box.spg shade constant box.ilm }
geosphere { frame 1 shade phong box.ilm radius 0.5 translate 3 0 0 }
geocone { frame 1 shade constant box.ilm translate -3 0 0 }
camera { frame 2 location 0 0 10 coa 0 0 0 }
polygon { frame 2 file box.spg shade wfbw }
light { frame 2 type far direction 0 0 -1 }
geosphere { frame 2 shade gouraud box.ilm radius 0.5 translate 3 0 0 }
EOF
	px-parse "$T/s.list" >"$T/s.pxs"
}

@test "px-raster -h and --version" {
	run px-raster -h
	[ "$status" -eq 0 ]
	[[ "$output" == usage:*px-raster* ]]
	run px-raster --version
	[ "$status" -eq 0 ]
	[[ "$output" == "px-raster (pixcon) "* ]]
}

@test "px-raster writes R G B A Z planes of the requested size" {
	scene
	px-raster -x 64 -y 48 s.pxs >out.pxs
	run px-dump -s out.pxs
	[ "$status" -eq 0 ]
	[ "$(grep -c 'RAST 64x48 samples 1 planes R G B A Z' <<<"$output")" -eq 2 ]
	# the header records the command line after px-parse's
	head -c 300 out.pxs | grep -a -q '^px-raster -x 64 -y 48 s.pxs$'
}

@test "px-raster defaults to 640x480 and reads standard input" {
	scene
	px-raster <s.pxs >out.pxs
	px-dump -s out.pxs | grep -q 'RAST 640x480'
	px-raster - <s.pxs >out2.pxs
	px-compare -m 0 out.pxs out2.pxs
}

@test "px-raster passes unknown, camera, light and unrendered records through unchanged" {
	scene
	write_tools
	python3 records.py inject s.pxs in.pxs
	px-raster -x 40 -y 30 in.pxs >out.pxs
	# expected: the input's records without polygon (8) and geosphere (3) objects
	python3 records.py list in.pxs | awk '!($1 == "OBJ" && ($2 == 8 || $2 == 3)) && $1 != "FEND" && $1 != "END"' >want
	python3 records.py list out.pxs | awk '$1 != "RAST" && $1 != "PLNE" && $1 != "FEND" && $1 != "END"' >got
	diff want got
	grep -q '^XTRA' got
	grep -q '^OBJ 4 ' got   # the geocone waits for a later stage
	[ "$(grep -c '^OBJ 1 ' got)" -eq 2 ]   # cameras
	# and the raster comes last in each frame
	python3 records.py list out.pxs | awk '{print $1}' | tr '\n' ' ' | grep -q 'RAST PLNE PLNE PLNE PLNE PLNE FEND'
}

@test "px-raster draws the front of the box seen from +z" {
	cat >b.list <<EOF
list
frame_count 1
object_count 2
camera { location 0 0 10 coa 0 0 0 }
polygon { file $ROOT/examples/box.spg shade constant $ROOT/examples/box.ilm }
EOF
	px-parse b.list | px-raster -x 65 -y 49 >out.pxs
	# the face at z = +1 is 9 units away: Z there is 9
	run px-dump -s out.pxs
	[[ "$output" == *"PLNE Z min 9 max 9"* ]] || [[ "$output" == *"PLNE Z min 8.99999"* ]]
}

@test "px-raster renders into an input raster and keeps it when nothing is left to draw" {
	scene
	px-raster -x 40 -y 30 s.pxs >one.pxs
	px-raster one.pxs >two.pxs
	run px-compare -m 0 one.pxs two.pxs
	[ "$status" -eq 0 ]
	# -x/-y given explicitly must match the raster
	run --separate-stderr px-raster -x 64 -y 48 one.pxs
	fails_with 1 "frame 1: the input raster is 40x30, but -x 64 -y 48 was asked for"
}

@test "px-raster -v prints statistics per frame" {
	scene
	run --separate-stderr px-raster -v -x 32 -y 24 s.pxs
	[ "$status" -eq 0 ]
	[[ "$stderr" == *"frame 1: 2 objects drawn, 0 culled, 1 passed on;"*"pixels written"* ]]
	[[ "$stderr" == *"frame 2: 2 objects drawn"* ]]
}

@test "px-raster warns once about an up vector along the view" {
	cat >u.list <<'EOF'
list
frame_count 2
object_count 4
camera { frame 1 location 0 5 0 coa 0 0 0 up 0 1 0 }
geosphere { frame 1 shade wfbw }
camera { frame 2 location 0 5 0 coa 0 0 0 up 0 1 0 }
geosphere { frame 2 shade wfbw }
EOF
	px-parse u.list >u.pxs
	run --separate-stderr px-raster -x 32 -y 24 u.pxs
	[ "$status" -eq 0 ]
	[ "$(grep -c 'parallel to the view direction' <<<"$stderr")" -eq 1 ]
	run --separate-stderr px-raster -q -x 32 -y 24 u.pxs
	[ "$status" -eq 0 ]
	[ -z "$stderr" ]
}

@test "px-raster: camera coa equal to location is an error" {
	cat >c.list <<'EOF'
list
frame_count 1
object_count 1
camera { location 1 2 3 coa 1 2 3 }
EOF
	px-parse c.list >c.pxs
	run --separate-stderr px-raster c.pxs
	fails_with 1 "px-raster: frame 1: camera coa equals location"
}

@test "px-raster: usage errors" {
	run --separate-stderr px-raster -x 0
	fails_with 1 "-x '0': expected a whole number from 1 to 32768"
	run --separate-stderr px-raster -y
	fails_with 1 "-y needs a number"
	run --separate-stderr px-raster -k
	fails_with 1 "unknown option '-k'"
	run --separate-stderr px-raster a b
	fails_with 1 "more than one input file"
	run --separate-stderr px-raster -x 32768 -y 32768
	fails_with 1 "is too large"
}

@test "px-raster: bad input streams" {
	run --separate-stderr px-raster missing.pxs
	fails_with 1 "missing.pxs: No such file or directory"
	printf 'not a stream\n' >bad.pxs
	run --separate-stderr px-raster bad.pxs
	fails_with 1 "bad.pxs"
	scene
	head -c 400 s.pxs >cut.pxs
	run --separate-stderr px-raster cut.pxs
	fails_with 1 "cut.pxs"
}
