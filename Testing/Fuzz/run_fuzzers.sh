#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for FUZZ_SECONDS (60).
# A crash is saved under Testing/Fuzz/regressions/<target>/ (the C++ tests replay those files) and
# fails this script. Usage: run_fuzzers.sh BUILD_DIR
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
OUT="${1:?build directory}/fuzz"
SECONDS_PER_TARGET="${FUZZ_SECONDS:-60}"
mkdir -p "$OUT"
CORE=("$ROOT"/Filters/Core/sg*.cxx)
status=0
for target in read_grid:FuzzReadGrid volume:FuzzVolumeToSparseGrid read_sgpp:FuzzReadSGpp \
    read_tasmanian:FuzzReadTasmanian; do
  name="${target%%:*}"
  source="${target##*:}"
  binary="$OUT/$source"
  # Rebuilt whenever the target or any core file it compiles is newer than the binary.
  stale=$(find "$HERE/$source.cxx" "$ROOT"/Filters/Core/sg*.{h,cxx} -maxdepth 0 -newer "$binary" 2>/dev/null | head -1 || true)
  if [[ ! -x "$binary" || -n "$stale" ]]; then
    clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
      -I"$ROOT/Filters/Core" "${CORE[@]}" "$HERE/$source.cxx" -o "$binary" -pthread
  fi
  work="$OUT/corpus-$name"
  mkdir -p "$work" "$HERE/regressions/$name"
  echo "[fuzz] $name: $SECONDS_PER_TARGET s"
  if ! ASAN_OPTIONS=detect_leaks=0 "$binary" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="$HERE/regressions/$name/" -print_final_stats=1 \
      "$work" "$HERE/corpus/$name" 2>"$OUT/$name.log"; then
    echo "[fuzz] $name found a crash: see $OUT/$name.log and Testing/Fuzz/regressions/$name/" >&2
    tail -30 "$OUT/$name.log" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$OUT/$name.log" | sed "s/^/[fuzz] $name /"
done
exit $status
