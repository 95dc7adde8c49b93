#!/usr/bin/env bash
# Installs finemotion's build dependencies from Debian 12's archive, idempotently: packages
# already present are skipped, and apt is not touched at all when nothing is missing.
# Run as root (or with sudo available). docs/dependencies.md says why each package is here.
set -euo pipefail

packages=(
  build-essential cmake            # compiler, CMake >= 3.25, CTest
  ccache                           # compiler cache: rebuilds and fresh clones (CI) compile once
  pkg-config                       # CI: the installed finemotion.pc is checked with it
  libeigen3-dev                    # Eigen 3.4: poses, small matrices
  libcgal-dev                      # exact convex regions (rotation zones)
  libnlopt-cxx-dev                 # planner: robust choice of O (semi-infinite max-min)
  libfcl-dev libccd-dev            # mesh contact (contact/fcl_contact.cc)
  libyaml-cpp-dev                  # task files
  nlohmann-json3-dev               # JSON reports and plans
  libcli11-dev                     # the command line
  libgtest-dev libgmock-dev        # tests
  libtinyxml2-dev                  # tests: check that SVG output is well-formed XML
  libbenchmark-dev                 # bench/
  liburdfdom-dev                   # URDF robot models (control/urdf_loader.cc)
  libtinyxml-dev                   # urdfdom's XML parser, which the URDF loader also reads with
  liborocos-kdl-dev                # tests, bench: robot dynamics cross-check and baseline
  libtbb-dev                       # verify: trials in parallel
  libmujoco-dev libgl-dev libopengl-dev  # the MuJoCo engine and export-mjcf's load check
                                   # (FINEMOTION_WITH_MUJOCO; its CMake config needs OpenGL)
  libopenmpi-dev openmpi-bin       # verify over MPI ranks (mpirun), its tests and CI step
  python3-jsonschema python3-yaml  # tests: an independent validator for our JSON Schemas
  # Fuzzing (scripts/fuzz.sh, fuzz/): clang with the libFuzzer, ASan and UBSan runtimes
  # (libclang-rt-14-dev, not pulled in without recommends), llvm-symbolizer for readable reports.
  clang libclang-rt-14-dev llvm
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
