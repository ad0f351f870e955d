#!/usr/bin/env bash
# anitroll-boids.sh - time anitroll's flock for 2,500, 5,000 and 10,000
# boids (10 frames each, output to a pipe). The neighbour search uses a
# uniform grid sorted by cell, so a step costs O(n log n + n k): doubling
# n should roughly double the time. Timings are printed, never asserted.
set -eu
: "${PX_BIN:=$(cd "$(dirname "$0")/../.." && pwd)/bin}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
echo "anitroll boids: n, seconds for 10 frames, seconds per frame"
for n in 2500 5000 10000; do
	awk -v n="$n" 'BEGIN {
		side = int(exp(log(n) / 3)) + 1
		printf "quark { children %d\n", n + 1
		for (i = 0; i < n; i++)
			printf "boid { origin %g %g %g boid_range 0.6 1.5 velocity 0.1 velocity_range 0.08 0.15 max_acceleration 0.05 red_alert 0.5 yellow_alert 2 0.8 }\n",
				(i % side) * 0.9, int(i / side) % side * 0.9, int(i / side / side) * 0.9
		print "buckey { origin 5 5 -3 radius 2 bound bsphere 2 }"
		print "}"
	}' > f.atm
	echo "frame_count 10 actors 1 f.atm { }" > f.cnt
	start=$(date +%s.%N)
	"$PX_BIN/anitroll" f.cnt | cat > /dev/null
	end=$(date +%s.%N)
	awk -v n="$n" -v s="$start" -v e="$end" 'BEGIN { printf "  %6d  %7.3f  %7.4f\n", n, e - s, (e - s) / 10 }'
done
