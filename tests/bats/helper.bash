# helper.bash - shared by every bats file: programs from $PX_BIN, a
# scratch directory per test, and the failure check every error test uses.
bats_require_minimum_version 1.5.0
: "${PX_BIN:=$BATS_TEST_DIRNAME/../../bin}"
PATH="$PX_BIN:$PATH"
ROOT="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
EX="$ROOT/examples"

setup() {
	T="$BATS_TEST_TMPDIR"
	cd "$T" || return 1
}

# fails_with STATUS TEXT: after `run --separate-stderr`, the command exited
# with STATUS, said TEXT on stderr, and wrote nothing to stdout.
fails_with() {
	if [ "$status" -ne "$1" ]; then
		echo "exit status $status, expected $1; stderr: $stderr"
		return 1
	fi
	if [[ "$stderr" != *"$2"* ]]; then
		echo "stderr was: $stderr"
		echo "expected it to contain: $2"
		return 1
	fi
	if [ -n "$output" ]; then
		echo "stdout should be empty, was: ${output:0:200}"
		return 1
	fi
}

# num_msg VALUE: how the number readers refuse VALUE: "not a finite number"
# for a NaN or an infinity spelled out, "number out of range" otherwise.
num_msg() {
	case "${1#[+-]}" in
	[nN][aA][nN]* | [iI][nN][fF]*) echo "not a finite number" ;;
	*) echo "number out of range" ;;
	esac
}
