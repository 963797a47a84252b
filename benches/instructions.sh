#!/usr/bin/env bash
# Instruction counts per pose (callgrind), the stable figure on a shared machine: the float
# corner path (`float`) and the whole certificate (`both`, no direction diagnostic) for the
# planar robots at the README's first pose of each. Built for Haswell in a separate target
# directory, because valgrind does not run AVX-512 code (valgrind 3.19 cannot decode one of
# the Agile Eye's instructions either, so the Agile Eye is left out).
# Usage: bash benches/instructions.sh [iterations]   (needs valgrind)
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-4000}"
dir="${CARGO_TARGET_DIR_HSW:-target/haswell}"
RUSTFLAGS="-C target-cpu=haswell" cargo build --release --example profile_pose --target-dir "$dir" >&2
for robot in 3rpr 3prr; do
  for method in float both; do
    total=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null \
      "$dir/release/examples/profile_pose" "$robot" "$method" "$n" nodiag 2>&1 \
      | awk '/refs:/ {gsub(",", "", $NF); print $NF}')
    echo "$robot $method $((total / n)) instructions per pose"
  done
done
