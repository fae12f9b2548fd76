#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in a build folder of
# its own (build-san/, clang), then each libFuzzer harness of fuzz/ for a short run from its seeds.
# A sanitizer report fails the test that caused it (UBSan halts on its first; LeakSanitizer
# reports at exit); the only suppressions are tests/sanitizers/*.supp, each with its reason.
#   scripts/test-sanitizers.sh [FUZZ_SECONDS]      (default 20 per parser; 0 skips the fuzzers)
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${1:-20}
./scripts/install-deps.sh --sanitizers
CXX=clang++-14 cmake -S . -B build-san -DCMAKE_BUILD_TYPE=None -DTOPONAV_BUILD_BENCHMARKS=OFF -DTOPONAV_BUILD_FUZZERS=ON \
  -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
cmake --build build-san -j"$(nproc)"
supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
# The window tests (GuiCli.*) open a GLX context on Xvfb: Mesa's DRI driver leaks 112 bytes and is
# unloaded before LeakSanitizer runs, so the leak has no module name a suppression could match.
# They run with ASan and UBSan but without the leak check; every other test has it.
ctest --test-dir build-san --output-on-failure -j"$(nproc)" --timeout 1800 -E '^GuiCli\.'
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --test-dir build-san --output-on-failure -j"$(nproc)" --timeout 1800 -R '^GuiCli\.'

if [ "$fuzz_seconds" -gt 0 ]; then
  WORK="${WORK:-$(mktemp -d)}" ./scripts/fuzz.sh "$fuzz_seconds"
fi
