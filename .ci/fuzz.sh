#!/usr/bin/env bash
# Fuzzes each reader of untrusted input with libFuzzer + ASan + UBSan for a bounded time: the
# scene loader, the particle PLY reader, the checkpoint reader and the PNG reader
# (tests/fuzz/fuzz_{scene,ply,checkpoint,png}.cpp).
# Usage: .ci/fuzz.sh [SECONDS [TARGET...]]   (default 60 s each, all four targets; env
# WCSPH_FUZZ_BUILD: build folder)
# Exit 0: no finding. Non-zero: a crash, sanitizer report, leak, hang (> 5 s on one input) or
# out-of-memory (> 2048 MB); the input that triggers it is saved in <build>/fuzz/artifacts/.
# Env WCSPH_FUZZ_KEEP_GOING=1: do not stop at the first finding (collect them all, still exit 1).
# Env WCSPH_FUZZ_FLAGS: extra compile flags (e.g. -DNDEBUG to explore past a known assertion;
# use its own WCSPH_FUZZ_BUILD folder, a flag change rebuilds everything).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "usage: .ci/fuzz.sh [SECONDS [scene|ply|checkpoint|png]...]" >&2
  exit 2
fi
shift || true
targets=("$@")
((${#targets[@]})) || targets=(scene ply checkpoint png)
for t in "${targets[@]}"; do
  [[ -f tests/fuzz/fuzz_$t.cpp ]] || { echo "fuzz: no target '$t'" >&2; exit 2; }
done
build=${WCSPH_FUZZ_BUILD:-build-fuzz}

# clang 14 and its sanitizer/fuzzer runtime (Debian).
need=()
command -v clang++ >/dev/null || need+=(clang)
[[ -n $(find /usr/lib/llvm-*/lib/clang -name 'libclang_rt.fuzzer-x86_64.a' 2>/dev/null) ]] ||
  need+=(libclang-rt-14-dev)
if ((${#need[@]})); then
  echo "fuzz: installing ${need[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${need[@]}"
fi

# Every library is instrumented for coverage (fuzzer-no-link); the target links libFuzzer.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
flags+=" -fno-omit-frame-pointer -g -O1 ${WCSPH_FUZZ_FLAGS:-}"
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="$flags" -DCMAKE_CXX_FLAGS_DEBUG="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DWCSPH_BUILD_TESTS=ON -DWCSPH_FUZZ=ON \
  >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
jobs=$(nproc 2>/dev/null || echo 2)
cmake --build "$build" -j"$jobs" --target "${targets[@]/#/fuzz_}"

work="$build/fuzz"
tmp=$(mktemp -d "${TMPDIR_FUZZ:-/dev/shm}/wcsph-fuzz.XXXXXX" 2>/dev/null || mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Keep going after a finding (libFuzzer fork mode): collects every distinct finding in one run.
extra=()
[[ "${WCSPH_FUZZ_KEEP_GOING:-0}" == 1 ]] &&
  extra=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
export WCSPH_FUZZ_TMP="$tmp"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

status=0
for t in "${targets[@]}"; do
  bin="$build/bin/fuzz_$t"
  # Seeds: shipped scenes and hand-made inputs for the loader; a valid file written by the same
  # build's writer for the PLY and checkpoint readers; every kind of PNG for the PNG reader.
  seeds="$work/$t/seeds"
  rm -rf "$seeds" "$work/$t/artifacts"
  mkdir -p "$seeds" "$work/$t/corpus" "$work/$t/artifacts"
  dict=()
  case $t in
    scene) cp scenes/*.json tests/fuzz/seeds/* "$seeds/"; dict=(-dict=tests/fuzz/scene.dict) ;;
    ply | checkpoint) WCSPH_FUZZ_SEED_OUT="$seeds/valid" "$bin" ;;
    png) python3 tests/scenes/png_kinds.py "$seeds" >/dev/null ;;
  esac
  echo "fuzz: running fuzz_$t for ${seconds}s"
  code=0
  "$bin" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=65536 "${dict[@]}" \
    -artifact_prefix="$work/$t/artifacts/" -print_final_stats=1 "${extra[@]}" \
    "$work/$t/corpus" "$seeds" >"$work/$t/last_run.log" 2>&1 || code=$?
  tail -n 12 "$work/$t/last_run.log"
  if ((code != 0)) || [[ -n $(ls -A "$work/$t/artifacts") ]]; then
    echo "fuzz: fuzz_$t FINDING (exit $code); inputs in $work/$t/artifacts/, log $work/$t/last_run.log" >&2
    ls -l "$work/$t/artifacts/" >&2
    status=1
  else
    echo "fuzz: fuzz_$t: no finding in ${seconds}s"
  fi
done
exit "$status"
