#!/usr/bin/env bash
# Runs every libFuzzer target of a -DSHS_FUZZ=ON build for SECONDS each, starting from its seed
# corpus, and stops at the first failure.
#
#   tests/fuzz/run.sh BUILD_DIR SECONDS [LIBFUZZER_FLAG...]
#
# Each target works in a fresh temporary directory (printed): a copy of its seeds, which
# libFuzzer grows, its log, and its artifacts (the failing input); the source tree is never
# written. A failure is anything libFuzzer stops on: a crash or abort (a broken property, an
# unexpected exception), a sanitizer report, a leak, an input taking over 10 s, one malloc of
# 512 MB or more, or 2 GB resident: no input may make a parser allocate without bound.
#
# Exit codes: 0 every target ran clean; 1 a target failed (its name and the input's path are
# printed); 2 a usage error.
set -euo pipefail

usage() {
  echo "usage: $0 BUILD_DIR SECONDS [LIBFUZZER_FLAG...]" >&2
  exit 2
}
[[ $# -ge 2 ]] || usage
build=$1
seconds=$2
shift 2
[[ $seconds =~ ^[1-9][0-9]*$ ]] || usage
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
targets=()
for binary in "$build"/tests/fuzz/fuzz_*; do
  [[ -f $binary && -x $binary ]] && targets+=("$binary")
done
if [[ ${#targets[@]} -eq 0 ]]; then
  echo "$0: no fuzz targets in $build/tests/fuzz (configure with -DSHS_FUZZ=ON and build them)" >&2
  exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/shs-fuzz.XXXXXX")
echo "fuzz: working in $work"
# UBSan reports with a stack (it stops at the first one: -fno-sanitize-recover=all).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}

for binary in "${targets[@]}"; do
  name=$(basename "$binary")
  dir=$work/$name
  mkdir -p "$dir/corpus" "$dir/artifacts"
  if [[ -d $source_dir/corpus/$name ]]; then
    cp -- "$source_dir/corpus/$name"/* "$dir/corpus/"
  fi
  seeds=$(find "$dir/corpus" -type f | wc -l)
  start=$(date +%s%N)
  rc=0
  "$binary" -max_total_time="$seconds" -timeout=10 -malloc_limit_mb=512 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "$@" "$dir/corpus" \
    >"$dir/log" 2>&1 || rc=$?
  elapsed=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log" | tail -n 1)
  inputs=$(find "$dir/corpus" -type f | wc -l)
  if [[ $rc -ne 0 ]]; then
    printf '%s: FAILED (exit %d) after %s runs, %s s\n' "$name" "$rc" "${runs:-?}" "$elapsed"
    # The report without libFuzzer's progress lines.
    grep -v -E '^(#[0-9]+|[[:space:]]+NEW_FUNC|stat::|INFO:)' "$dir/log" | tail -n 40 >&2 || true
    found=0
    for input in "$dir"/artifacts/*; do
      [[ -f $input ]] || continue
      echo "$name: failing input $input"
      echo "$name: reproduce with $binary $input"
      found=1
    done
    [[ $found -eq 1 ]] || echo "$name: no input saved; log $dir/log"
    exit 1
  fi
  printf '%s: %s runs in %s s (%s/s), corpus %d -> %d inputs\n' "$name" "${runs:-?}" \
    "$elapsed" "${rate:-?}" "$seeds" "$inputs"
done
echo "fuzz: all ${#targets[@]} targets clean for $seconds s each"
