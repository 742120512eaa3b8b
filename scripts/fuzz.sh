#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan + UBSan) and runs each from a seed corpus of
# real captures and the project's own files: FUZZ_RUNS inputs per reader with the fixed
# FUZZ_SEED (default 1), so that CI explores much the same inputs on every machine (what .ci/run does; libFuzzer is not strictly reproducible), or
# for FUZZ_SECONDS each when that is set (by hand: FUZZ_SECONDS=600 scripts/fuzz.sh; new inputs
# every time). Prints executions per reader; any crash, leak, slow input (> 5 s) or input
# needing more than 1 GB is a failure, kept in build-fuzz/findings/. FUZZ_DATA: the real
# captures' folder (default ../shared/data).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-}"
runs="${FUZZ_RUNS:-20000}"
seed="${FUZZ_SEED:-1}"
if [[ -n "$seconds" ]]; then budget=(-max_total_time="$seconds"); what="${seconds} s"; else budget=(-runs="$runs" -seed="$seed"); what="seed $seed"; fi
build="${FUZZ_BUILD_DIR:-build-fuzz}"
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DITMNAV_FUZZ=ON -DITMNAV_BUILD_TESTS=OFF \
  > "$build.cmake.log" 2>&1 || { cat "$build.cmake.log"; exit 1; }
# The corpus is made with a release itmnav when there is one (ITMNAV_BIN, else build/), faster
# than the instrumented one.
itmnav="${ITMNAV_BIN:-build/apps/itmnav/itmnav}"
targets=(fuzzers)
if [[ ! -x "$itmnav" ]]; then itmnav="$build/apps/itmnav/itmnav"; targets+=(itmnav); fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
corpus="$build/corpus"
rm -rf "$corpus"
data_args=()
if [[ -n "${FUZZ_DATA:-}" ]]; then data_args=(--data "$FUZZ_DATA"); fi
/usr/bin/python3 fuzz/make_corpus.py "$corpus" --itmnav "$itmnav" "${data_args[@]}"
mkdir -p "$build/findings"
failed=0
for h in ply scan_csv scan_binary scan_ply dem_esri dem_geotiff config; do
  log="$build/fuzz_$h.log"
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 "$build/fuzz/fuzz_$h" "$corpus/$h" "${budget[@]}" -rss_limit_mb=1024 -timeout=5 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/findings/${h}_" > "$log" 2>&1; then
    status=ok
  else
    status=FAILED; failed=1
  fi
  executed=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz $h: $status, $executed executions ($what), corpus $(ls "$corpus/$h" | wc -l) inputs"
  if [[ $status != ok ]]; then grep -E "ERROR|SUMMARY|==[0-9]+==|Test unit written" "$log" | head -20; fi
done
exit $failed
