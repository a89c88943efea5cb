#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer: builds the fuzz targets with clang in build-fuzz/
# (everything with ASan+UBSan), then runs each for SECONDS (default 30) from the seed corpus
# in test/fuzz/corpus/<target>. The corpus it grows stays in build-fuzz/corpus/; a crashing or
# contract-breaking input is written to build-fuzz/artifacts/ and fails the script.
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     targets: cfg urdf kinematics kinematics_cli
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-30}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(cfg urdf kinematics kinematics_cli)

# binutils' ar and ranlib (build-essential has them): CMake would otherwise take llvm-ar where a
# machine happens to have it, a package setup.sh does not install (scripts/check-packages.py).
cmake -S "$root" -B "$root/build-fuzz" -DSTAR_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_AR=/usr/bin/ar -DCMAKE_RANLIB=/usr/bin/ranlib -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$root/build-fuzz" -j2 --target "${targets[@]/#/fuzz_}"

status=0
mkdir -p "$root/build-fuzz/artifacts"
for t in "${targets[@]}"; do
  corpus="$root/build-fuzz/corpus/$t"
  mkdir -p "$corpus"
  echo "=== fuzz_$t for ${seconds} s"
  # -timeout: an input that takes longer is a hang and counts as a failure.
  if ! ASAN_OPTIONS="detect_leaks=1:halt_on_error=1" UBSAN_OPTIONS="print_stacktrace=1" \
    LSAN_OPTIONS="suppressions=$root/test/fuzz/lsan.supp" \
    "$root/build-fuzz/bin/fuzz_$t" "$corpus" "$root/test/fuzz/corpus/$t" \
    -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$root/build-fuzz/artifacts/${t}-" 2>"$root/build-fuzz/fuzz_$t.log"; then
    tail -40 "$root/build-fuzz/fuzz_$t.log"
    echo "=== fuzz_$t FAILED: the input is in build-fuzz/artifacts/ (log: build-fuzz/fuzz_$t.log)"
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$root/build-fuzz/fuzz_$t.log" | tail -2
  fi
done
exit $status
