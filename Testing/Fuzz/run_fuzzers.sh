#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for FUZZ_SECONDS (30), as
# many at once as there are cores (FUZZ_JOBS): every target gets its whole budget on a core of its
# own, and on 2 cores the four take 1 minute instead of 2. A crash is saved under
# Testing/Fuzz/regressions/<target>/ (the C++ tests replay those files) and fails this script.
# Usage: run_fuzzers.sh BUILD_DIR
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
OUT="${1:?build directory}/fuzz"
SECONDS_PER_TARGET="${FUZZ_SECONDS:-30}"
JOBS="${FUZZ_JOBS:-$(nproc)}"
TARGETS=(read_grid:FuzzReadGrid volume:FuzzVolumeToSparseGrid read_sgpp:FuzzReadSGpp read_tasmanian:FuzzReadTasmanian)
# The CMake build's warnings (SPARSEGRID_WARNING_FLAGS), as errors: ./sgvis test runs this.
CXXFLAGS=(-std=c++17 -O1 -g -Wall -Wextra -Werror -fno-sanitize-recover=undefined -I"$ROOT/Filters/Core")
mkdir -p "$OUT/objects"

# At most JOBS commands in the background at once; `status` turns 1 when one of them fails.
status=0
running=0
start() {
  if ((running >= JOBS)); then
    wait -n || status=1
    running=$((running - 1))
  fi
  "$@" &
  running=$((running + 1))
}
finish() {
  while ((running > 0)); do
    wait -n || status=1
    running=$((running - 1))
  done
}

# Whether FILE is missing or older than any of the files after it.
stale() {
  local file="$1"
  shift
  [[ ! -e "$file" || -n "$(find "$@" -maxdepth 0 -newer "$file" 2>/dev/null | head -1)" ]]
}

compile() {
  clang++ "${CXXFLAGS[@]}" -fsanitize=fuzzer-no-link,address,undefined -c "$1" -o "$2.tmp" && mv "$2.tmp" "$2"
}

# The core is compiled once, with the fuzzers' coverage instrumentation, into objects that every
# target links (not once per target): an object is rebuilt when its source or a core header is
# newer, a target when one of its objects is.
objects=()
for source in "$ROOT"/Filters/Core/sg*.cxx; do
  objects+=("$OUT/objects/$(basename "${source%.cxx}").o")
  if stale "${objects[-1]}" "$source" "$ROOT"/Filters/Core/sg*.h; then start compile "$source" "${objects[-1]}"; fi
done
for target in "${TARGETS[@]}"; do
  source="$HERE/${target##*:}.cxx"
  object="$OUT/objects/${target##*:}.o"
  if stale "$object" "$source" "$ROOT"/Filters/Core/sg*.h; then start compile "$source" "$object"; fi
done
finish
((status == 0)) || { echo "[fuzz] the fuzz targets did not compile" >&2; exit 1; }
link() {
  clang++ -fsanitize=fuzzer,address,undefined "${objects[@]}" "$1" -o "$2.tmp" -pthread && mv "$2.tmp" "$2"
}
for target in "${TARGETS[@]}"; do
  object="$OUT/objects/${target##*:}.o" binary="$OUT/${target##*:}"
  if stale "$binary" "${objects[@]}" "$object"; then start link "$object" "$binary"; fi
done
finish
((status == 0)) || { echo "[fuzz] the fuzz targets did not link" >&2; exit 1; }

fuzz() {
  local name="$1" binary="$2"
  local work="$OUT/corpus-$name"
  mkdir -p "$work" "$HERE/regressions/$name"
  echo "[fuzz] $name: $SECONDS_PER_TARGET s"
  if ! ASAN_OPTIONS=detect_leaks=0 "$binary" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$HERE/regressions/$name/" -print_final_stats=1 \
    "$work" "$HERE/corpus/$name" 2>"$OUT/$name.log"; then
    echo "[fuzz] $name found a crash: see $OUT/$name.log and Testing/Fuzz/regressions/$name/" >&2
    tail -30 "$OUT/$name.log" >&2
    return 1
  fi
}
for target in "${TARGETS[@]}"; do
  start fuzz "${target%%:*}" "$OUT/${target##*:}"
done
finish
for target in "${TARGETS[@]}"; do
  name="${target%%:*}"
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$OUT/$name.log" | sed "s/^/[fuzz] $name /" || true
done
exit $status
