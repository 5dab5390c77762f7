#!/usr/bin/env bash
# Installs the Debian 12 packages this project builds against, and only those that are missing.
# Everything comes from Debian's archive: nothing is vendored or downloaded at build time.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libdeal.ii-dev      # deal.II 9.4 with PETSc, SLEPc, METIS, p4est, MPI (fem/, coupling/, parameters)
  openmpi-bin         # mpiexec for the 2-rank shell test (deal.II brings it; named so it stays)
  libeigen3-dev       # small dense linear algebra in dem/
  libvtk9-dev         # ParaView-readable particle snapshots
  libgtest-dev        # unit and physics tests
  libcli11-dev        # the silo command line
  nlohmann-json3-dev  # manifest.json and summaries
  clang-format        # the format check of scripts/test.sh
  gnuplot-nox         # the SVG plots of the load-case report (silo run, silo check)
  chromium            # the report test renders the page headless
  python3             # the bench scripts that tabulate runs, and their test
  xz-utils            # the parked-run archives of bench/validation-campaign and its test
  libnlopt-cxx-dev    # derivative-free fits of the diagnosis (diagnosis/)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
