#!/usr/bin/env bash
# Builds the libFuzzer parser targets with clang (ASan + UBSan) and runs each for a bounded
# time from its seed corpus fuzz/corpus/<target>/ (read only: what the fuzzer learns goes to
# BUILD_DIR/corpus/<target>/). A crash leaves its input in BUILD_DIR/crashes/ and fails.
#   scripts/fuzz.sh [BUILD_DIR] [SECONDS_PER_TARGET]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-fuzz}
seconds=${2:-60}

CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DEKFSLAM_FUZZ=ON -DEKFSLAM_BUILD_TESTS=OFF \
  -DEKFSLAM_BUILD_BENCH=OFF --log-level=WARNING
cmake --build "$build_dir" -j"${JOBS:-2}" --target fuzzers

export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
failed=()
for seeds in fuzz/corpus/*/; do
  name=$(basename "$seeds")
  mkdir -p "$build_dir/corpus/$name" "$build_dir/crashes"
  echo "fuzz: $name for $seconds s"
  if ! "$build_dir/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build_dir/crashes/$name-" \
      "$build_dir/corpus/$name" "$seeds" > "$build_dir/fuzz_$name.log" 2>&1; then
    failed+=("$name")
    tail -n 40 "$build_dir/fuzz_$name.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build_dir/fuzz_$name.log" || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: crashes in ${failed[*]}: inputs in $build_dir/crashes/; fix the parser and add" \
       "the input to fuzz/corpus/<target>/ as crash_<what>" >&2
  exit 1
fi
echo "fuzz: no crash in $(ls -d fuzz/corpus/*/ | wc -l) targets"
