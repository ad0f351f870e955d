# tests: px-parse px-raster px-aa px-composite anitroll (binary output to a terminal)
# requires: script (util-linux), px-pattern
load helper

# run CMD with a pseudo-terminal as standard output: the stage must refuse,
# exit 1, say why and how to fix it, and write no stream bytes
on_tty() {
	run script -qec "$1" /dev/null
	[ "$status" -eq 1 ] || { echo "status $status: $output"; return 1; }
	[[ "$output" == *"refusing to write a binary stream to a terminal; redirect it to a file or pipe it into px-dump"* ]] ||
		{ echo "$output"; return 1; }
	[[ "$output" != *"PIXCON-STREAM"* ]]
}

@test "every stream writer refuses a terminal with a hint" {
	px-pattern -x 4 -y 3 > p.pxs
	on_tty "$PX_BIN/px-parse $EX/box.list"
	on_tty "$PX_BIN/anitroll $EX/anim/walk.cnt"
	on_tty "$PX_BIN/px-raster $T/p.pxs"
	on_tty "$PX_BIN/px-aa $T/p.pxs"
	on_tty "$PX_BIN/px-composite -over $T/p.pxs $T/p.pxs"
	on_tty "$PX_BIN/px-pattern -x 2 -y 2"
}
