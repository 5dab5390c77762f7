#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite:
#   0. every C++ source formatted as .clang-format says (clang-format 14, Debian 12's);
#   1. the full build with warnings as errors, all GoogleTest suites through ctest;
#   2. the deal.II-free unit tests again under AddressSanitizer and UndefinedBehaviorSanitizer
#      (all of dem/, meshes/ and diagnosis/ but the bed-scale column test, too slow there).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

scripts/install-deps.sh

echo "== format (clang-format --dry-run --Werror)"
git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format --dry-run --Werror

echo "== build (Release, -Werror)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSILO_WERROR=ON > /dev/null
cmake --build build -j2
echo "== tests"
ctest --test-dir build --output-on-failure --no-tests=error -j2

echo "== build (sanitizers, deal.II-free unit tests)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILO_DEM_ONLY=ON -DSILO_SANITIZE=ON \
  -DSILO_WERROR=ON -DSILO_BUILD_BENCH=OFF > /dev/null
cmake --build build-asan -j2
echo "== unit tests under sanitizers (all but the bed-scale physics, label 'bed')"
ctest --test-dir build-asan --output-on-failure --no-tests=error -j2 -LE bed
