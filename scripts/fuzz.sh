#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan; folder build-san/) and runs each
# for SECONDS (default 600) from its seeds in fuzz/seeds/. The corpus grows in a work folder, never
# in the repository; a crash, sanitizer report or stray exception stops that fuzzer, leaves its
# input in WORK/artifacts/ and makes this script exit 1.
#   scripts/fuzz.sh [SECONDS] [PARSER...]     e.g. scripts/fuzz.sh 30 episodes trace
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
parsers=("$@")
[ ${#parsers[@]} -eq 0 ] && parsers=(connectivity vp2room building episodes results results_csv trace weights regions type_markov instruction)
work=${WORK:-/tmp/toponav-fuzz}
# the sanitizer build's folder and flags (scripts/test-sanitizers.sh), so one build serves both
CXX=clang++-14 cmake -S . -B build-san -DCMAKE_BUILD_TYPE=None -DTOPONAV_BUILD_BENCHMARKS=OFF -DTOPONAV_BUILD_FUZZERS=ON \
  -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link" >/dev/null
cmake --build build-san -j"$(nproc)" --target toponav_fuzzers
mkdir -p "$work/artifacts"
failed=0
for p in "${parsers[@]}"; do
  corpus="$work/corpus/$p"
  mkdir -p "$corpus"
  # ASan's leak check stays on; UBSan stops at its first report
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
     "build-san/fuzz/fuzz_$p" "$corpus" "fuzz/seeds/$p" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 \
       -max_len=65536 -artifact_prefix="$work/artifacts/$p-" -print_final_stats=1 >"$work/$p.log" 2>&1; then
    echo "fuzz_$p: $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$work/$p.log" | grep -o '[0-9]*$') runs in ${seconds} s, no failure"
  else
    echo "fuzz_$p: FAILED (see $work/$p.log and $work/artifacts/)"
    failed=1
  fi
done
exit $failed
