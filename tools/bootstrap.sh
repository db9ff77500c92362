#!/usr/bin/env bash
# Sets up a Debian 12 machine for onb and runs it: installs what is missing
# (apt, as root; chromium-common for SwiftShader, the second Vulkan driver),
# configures, builds, then either runs `onb check` on lavapipe
# or the whole test suite.
#   tools/bootstrap.sh check   # build, then onb check
#   tools/bootstrap.sh test    # build, then every test (what CI runs)
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-check}
case "$mode" in check | test) ;; *) echo "usage: $0 check|test" >&2; exit 2 ;; esac

packages=(
    cmake ninja-build g++ clang libclang-rt-14-dev pkg-config chromium-common
    glslang-tools spirv-tools glslc
    mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers
    libglm-dev googletest libgtest-dev libbenchmark-dev
    libcli11-dev nlohmann-json3-dev libpng-dev
    python3 python3-matplotlib python3-numpy time
    python3-venv chromium
)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "bootstrap: installing ${missing[*]}"
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ "$mode" = check ]; then
    # Only what `onb check` needs: the host and its kernels, not the tests,
    # the stage shaders or the CPU benchmarks.
    cmake --preset default
    cmake --build --preset default --target onb_cli
    exec ./build/onb check
fi

# The WGSL tests (tests/CMakeLists.txt, wgsl_*) run wgpu from PyPI, pinned, in
# .venv (gitignored), made from Debian's python3 once; a venv with another
# version is remade. ONB_WGSL_REQUIRED makes a missing harness a failure.
wgpu_version=0.32.0
if ! .venv/bin/python -c "import sys, wgpu; sys.exit(wgpu.__version__ != '$wgpu_version')" 2>/dev/null; then
    echo "bootstrap: making .venv with wgpu $wgpu_version"
    rm -rf .venv
    /usr/bin/python3 -m venv .venv
    .venv/bin/pip install -q "wgpu==$wgpu_version"
fi
export ONB_WGSL_REQUIRED=1

# The whole suite: a -Werror build with its tests (ctest), then the same
# tests under AddressSanitizer and UndefinedBehaviorSanitizer, then a bounded
# libFuzzer run of the vector-file and flag parsers (clang, its own build).
# Each stage prints how long it took.
stage() { echo "bootstrap: $1 took $((SECONDS - $2)) s"; }
t=$SECONDS
cmake --preset ci
cmake --build --preset ci
ctest --preset ci
stage "ci build + tests" $t

t=$SECONDS
cmake --preset asan
cmake --build --preset asan
ctest --preset asan
stage "asan build + tests" $t

t=$SECONDS
cmake --preset fuzz
cmake --build --preset fuzz
tests/fuzz/run_fuzz.sh build-fuzz 20
stage "fuzz build + 3 x 20 s run" $t
echo "bootstrap: test mode took $SECONDS s in all"
