#!/usr/bin/env bash
# Instruction counts per certificate (callgrind), the stable figure on a shared machine: the
# bench group `fastpath_nodiag` (`Problem::new` + `analyse`, no direction diagnostic) and the
# float corner path (`corners_float`) of `benches/certify.rs`, for every bench case, through
# `examples/profile_fastpath.rs`. The count per iteration is the difference of a run with N
# iterations and one with none, divided by N (the set-up is not counted).
#
# Valgrind must decode the x86-64-v3 build (`.cargo/config.toml`): 3.22 or later (3.19, in
# Debian 12, stops at the VEX register form of `vmovq` that LLVM emits; build a newer one and
# point VALGRIND at it). Usage:
#   VALGRIND=/path/to/valgrind bash benches/instructions.sh [iterations] [case-filter]
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-100}"
filter="${2:-.}"
vg="${VALGRIND:-valgrind}"
cargo build --release --example profile_fastpath >&2
bin=target/release/examples/profile_fastpath
count() {
  "$vg" --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" "$3" 2>&1 \
    | awk '/refs:/ {gsub(",", "", $NF); print $NF}'
}
for case in $("$bin" list | grep -E -- "$filter"); do
  f0=$(count "$case" float 0)
  f1=$(count "$case" float $((10 * n)))
  c0=$(count "$case" fast 0)
  c1=$(count "$case" fast "$n")
  float=$(((f1 - f0) / (10 * n)))
  cert=$(((c1 - c0) / n))
  echo "$case float $float certificate $cert ratio $(awk "BEGIN {printf \"%.2f\", $cert / $float}")"
done
