#!/usr/bin/env bash
# One-command set-up for a Debian 12 machine, even a minimal one (no compiler, no cmake).
#   scripts/setup.sh run    install what is missing, build, fly the default exploration
#   scripts/setup.sh test   install what is missing, build, run every test (CI calls this)
#   scripts/setup.sh build  install what is missing and build
#   scripts/setup.sh sanitize   the tests again under ASan + UBSan (clang, build-sanitize/), then
#                           a short campaign of every fuzz target (CI runs it after `test`)
# Run as root, or as a user with sudo. Installing is idempotent: only missing packages are
# fetched. Environment: BUILD_DIR (default build), BUILD_TYPE (default Release), JOBS (nproc).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
mode="${1:-run}"
build_dir="${BUILD_DIR:-build}"
build_type="${BUILD_TYPE:-Release}"
jobs="${JOBS:-$(nproc)}"

# Everything the project builds and tests with, as Debian 12 packages.
packages=(
  g++ make cmake
  libeigen3-dev libyaml-cpp-dev libboost-dev libboost-filesystem-dev
  libcli11-dev nlohmann-json3-dev
  libembree-dev libassimp-dev zlib1g-dev liboctomap-dev libfcl-dev  # zlib: named by Assimp's CMake package
  libompl-dev
  pkg-config coinor-libcbc-dev  # the orienteering MIP of lattice_coverage (CBC, found through pkg-config)
  parallel python3-matplotlib  # sweeps under GNU parallel; `mavex report` plots (Debian's /usr/bin/python3)
  libjs-three  # three.js r111, compiled into `mavex view`'s pages
  libgtest-dev libgmock-dev libbenchmark-dev
)
# And for `test` only: a one-node Slurm cluster that tests/slurm/ starts and stops itself, the
# headless browser the viewer's test opens its page in (scripts/view_in_chromium.sh), and
# clang-format for the style check (scripts/check_style.sh).
test_packages=(slurmctld slurmd slurm-client munge procps chromium clang-format)  # procps: ps, pkill for its teardown
# And for `sanitize`: clang with its sanitizer and libFuzzer runtimes, and llvm-symbolizer for
# readable reports.
sanitize_packages=(clang libclang-rt-14-dev llvm-14)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages present"
    return
  fi
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: missing packages (${missing[*]}); run as root or install sudo" >&2; exit 1; }
    sudo=(sudo)
  fi
  echo "setup: installing ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  # Installed daemons (munge, slurmctld, slurmd) are not started: the tests start their own.
  local no_start=""
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    no_start=/usr/sbin/policy-rc.d
    printf '#!/bin/sh\nexit 101\n' | "${sudo[@]}" tee "$no_start" > /dev/null
    "${sudo[@]}" chmod +x "$no_start"
  fi
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" || {
    [ -z "$no_start" ] || "${sudo[@]}" rm -f "$no_start"
    exit 1
  }
  [ -z "$no_start" ] || "${sudo[@]}" rm -f "$no_start"
}

build() {
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type"
  cmake --build "$build_dir" --parallel "$jobs"
}

case "$mode" in
  build)
    install_missing
    build
    ;;
  test)
    packages+=("${test_packages[@]}")
    install_missing
    build
    cd "$build_dir"
    ctest --output-on-failure --parallel "$jobs"
    ;;
  sanitize)
    # A build of its own: every library and plugin with AddressSanitizer and UBSan (-O2: the
    # tests fly missions), and libFuzzer's programs (tests/fuzz/README.md). FUZZ_SECONDS: the
    # campaign of each fuzz target (default 60).
    packages+=("${test_packages[@]}" "${sanitize_packages[@]}")
    install_missing
    build_dir="${BUILD_DIR:-build-sanitize}"
    cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DMAVEX_FUZZ=ON \
      -DMAVEX_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only" \
      -DMAVEX_FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
    cmake --build "$build_dir" --parallel "$jobs"
    cd "$build_dir"
    export ASAN_SYMBOLIZER_PATH=/usr/bin/llvm-symbolizer-14 UBSAN_OPTIONS=print_stacktrace=1
    ctest --output-on-failure --parallel "$jobs" --label-exclude fuzz
    ctest --output-on-failure --parallel "$jobs" --label-regex fuzz
    ;;
  run)
    install_missing
    build
    # The default exploration: configs/default.yaml (the seed-001 apartment flown by the seed-001
    # planner), progress on stderr, a summary and the run directory's path at the end.
    "$build_dir/bin/mavex" run configs/default.yaml
    ;;
  *)
    echo "usage: scripts/setup.sh [run|test|build|sanitize]" >&2
    exit 2
    ;;
esac
