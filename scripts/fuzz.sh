#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang (ASan + UBSan) and runs each for SECONDS
# (default 60) from a seed corpus of the project's own files; prints executions and findings
# per target (docs/reliability.md has the last results). With --regressions it only replays
# the saved inputs of tests/fuzz/regressions/ and the seeds once (quick: for ./test.sh and CI).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: off ply stl scene strokes
#   scripts/fuzz.sh --regressions
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ENVY_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
MODE=run
SECONDS_EACH=60
if [ "${1:-}" = "--regressions" ]; then MODE=replay; shift; elif [[ "${1:-}" =~ ^[0-9]+$ ]]; then SECONDS_EACH=$1; shift; fi
TARGETS=("$@")
[ "${#TARGETS[@]}" -gt 0 ] || TARGETS=(off ply stl scene strokes)

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (scripts/setup.sh installs clang)" >&2; exit 1; }
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CXX=clang++ cmake -S "$ROOT/tests/fuzz" -B "$BUILD" -DCMAKE_BUILD_TYPE=None >/dev/null
fi
cmake --build "$BUILD" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${TARGETS[@]}") >/dev/null

# Seeds: valid files of each format, so the fuzzer starts inside the formats.
seed() {  # seed TARGET NAME TEXT
  mkdir -p "$BUILD/corpus/$1"
  printf '%b' "$3" > "$BUILD/corpus/$1/$2"
}
seed off quad 'OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n'
seed off coff 'COFF 3 1 0\n0 0 0 1 2 3 4\n1 0 0 1 2 3 4\n0 1 0 1 2 3 4\n3 0 1 2\n'
for m in tet-shuffled.off reference_tetrahedron.off triangle.off quad.off; do
  [ -f "$ROOT/data/samples/meshes/$m" ] && cp "$ROOT/data/samples/meshes/$m" "$BUILD/corpus/off/"
done
seed ply ascii 'ply\nformat ascii 1.0\ncomment c\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n'
seed ply binle 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\x03\0\0\0\0\x01\0\0\0\x02\0\0\0'
seed ply binbe 'ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar short vertex_indices\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x3f\xf0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x3f\x80\0\0\x03\0\0\0\x01\0\x02'
seed stl ascii 'solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n'
seed stl binary "$(printf 'solid binary%68s' '')\x01\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0"
mkdir -p "$BUILD/corpus/scene" "$BUILD/corpus/strokes"
cp "$ROOT"/graphs/scenes/*.json "$BUILD/corpus/scene/"
# The shipped scenes name sample meshes; the fuzz target's folder has m.off.
for f in "$BUILD"/corpus/scene/*.json; do sed -i 's#"mesh": *"[^"]*"#"mesh": "m.off"#' "$f"; done
seed strokes s '{"in": [{"points": [[10, 12], [14, 12.5]], "radius": 2}], "out": [{"points": [[3, 4]], "radius": 1.5}]}'

status=0
printf '%-8s %14s %10s  %s\n' target executions "exec/s" result
for t in "${TARGETS[@]}"; do
  bin="$BUILD/fuzz_$t"
  mkdir -p "$BUILD/findings"
  log="$BUILD/fuzz_$t.log"
  inputs=("$BUILD/corpus/$t")
  [ -d "$ROOT/tests/fuzz/regressions/$t" ] && inputs+=("$ROOT/tests/fuzz/regressions/$t")
  if [ "$MODE" = replay ]; then
    args=(-runs=0)
  else
    # The corpus grows in build-fuzz/; what it finds stays out of the source tree.
    args=(-max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536)
  fi
  rc=0
  ( cd "$BUILD" && "$bin" "${args[@]}" -print_final_stats=1 -artifact_prefix="$BUILD/findings/$t-" "${inputs[@]}" ) \
    >"$log" 2>&1 || rc=$?
  execs=$(awk '/stat::number_of_executed_units:/ {v = $2} END {print v}' "$log")
  speed=$(awk '/stat::average_exec_per_sec:/ {v = $2} END {print v}' "$log")
  if [ "$rc" -eq 0 ]; then result=ok; else result="FINDING (exit $rc): see $log and $BUILD/findings/"; status=1; fi
  printf '%-8s %14s %10s  %s\n' "$t" "${execs:-?}" "${speed:-?}" "$result"
done
exit "$status"
