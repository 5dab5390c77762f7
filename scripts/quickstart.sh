#!/usr/bin/env bash
# Sets up, builds and runs the main job on its embedded default case (the quick preset of the
# study's 12 % / 40 mm condition, cases/paper/soy12_d40_quick.prm): the DEM discharge, then the
# wall check of its loads (shell model, load cases, verdict, report). Prints where the outputs are.
# Arguments go to `silo run` (e.g. --full for the study's whole 7 kg charge).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSILO_BUILD_TESTS=OFF -DSILO_BUILD_BENCH=OFF > build.log 2>&1 \
  || { cat build.log; exit 1; }
cmake --build build -j2 --target silo >> build.log 2>&1 || { tail -50 build.log; exit 1; }
rm -f build.log

# A new folder per run: earlier results are never overwritten.
out="out/reference-$(date -u +%Y%m%dT%H%M%SZ)"
build/bin/silo run --out "$out" "$@"
