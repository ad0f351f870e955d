# tests: the source layout (STYLE.md: each folder's README lists its files)
# requires: nothing but the tree
load helper

@test "every source file is listed in its folder's README" {
	missing=
	for d in cmd libpx formats; do
		for f in "$ROOT/$d"/*.[ch]; do
			n=$(basename "$f")
			stem=${n%.*}
			# "name.[ch]" lists both halves of a module
			grep -qE "(^|[ /])($n|$stem\.\[ch\])( |$)|$n" "$ROOT/$d/README" || missing="$missing $d/$n"
		done
	done
	[ -z "$missing" ] || { echo "not in a README:$missing"; false; }
}

@test "every file format and program has its man page" {
	for p in "$ROOT"/cmd/*.c; do
		[ -f "$ROOT/man/man1/$(basename "$p" .c).1" ]
	done
	for f in stream list spg sp ilm scenefiles images filter cnt atm evt; do
		[ -f "$ROOT/man/man5/px-$f.5" ] || { echo "no px-$f.5"; false; }
	done
}
