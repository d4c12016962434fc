#!/usr/bin/env bash
# Installs the Debian 12 packages meshcolors needs to build and test (docs/design.md section 12).
# Idempotent: asks dpkg what is already there and runs apt only for what is missing (one
# `apt-get update`, then one install). Runs as root, or through sudo when available. Also
# pip-installs what the Python package needs to build and test (nanobind, numpy, pytest,
# usd-core, dask and distributed) when the python3 on PATH lacks it.
#
#   scripts/setup.sh [--quiet]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

quiet=0
for arg in "$@"; do
    case "$arg" in
        --quiet) quiet=1 ;;
        -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "scripts/${0##*/}"; exit 0 ;;
        *) echo "setup.sh: unknown option '$arg'" >&2; exit 2 ;;
    esac
done
say() { if [[ $quiet == 0 ]]; then echo "setup: $*"; fi; }

packages=(
    # toolchain: clang builds everything (and the libFuzzer targets), g++ is the alternative
    cmake ninja-build pkg-config g++ clang libclang-rt-14-dev
    # core / io / subdiv / rt layers
    libglm-dev libopenmesh-dev libopenimageio-dev openimageio-tools libosd-dev libtbb-dev
    libembree-dev
    # gl layer: headless OpenGL 4.5 through EGL on Mesa (llvmpipe)
    libegl-dev libegl-mesa0 libgl1-mesa-dri libopengl-dev libgl-dev
    # exchange layer: glTF 2.0 (a shared library in Debian, with its JSON and stb inside)
    libtinygltf-dev
    # io layer's cad component: STEP/IGES through OpenCASCADE 7.6 (the data-exchange dev
    # package pulls in the foundation, modeling and its other -dev packages), and
    # occt-misc: OpenCASCADE's sample models, which the cad tests read
    libocct-data-exchange-dev occt-misc
    # tests and benchmarks
    libgtest-dev libgmock-dev libbenchmark-dev
)

# The Python package's build and tests (docs/python.md): nanobind, numpy and pytest from
# PyPI, for the python3 on PATH (what CMake's FindPython finds first); dask and distributed
# (Dask's distributed scheduler) for `meshcolors batch` (docs/batch.md).
python_modules=(nanobind numpy pytest dask distributed)
python_missing=()
for module in "${python_modules[@]}"; do
    if ! python3 -c "import $module" >/dev/null 2>&1; then
        python_missing+=("$module")
    fi
done
# USD in and out (docs/usd.md): Pixar's usd-core wheel (about 28 MB), imported as pxr.
if ! python3 -c "import pxr" >/dev/null 2>&1; then
    python_missing+=(usd-core)
fi
if [[ ${#python_missing[@]} != 0 ]]; then
    say "pip install ${python_missing[*]}"
    pip_quiet=()
    if [[ $quiet == 1 ]]; then pip_quiet=(-q); fi
    python3 -m pip install "${pip_quiet[@]}" "${python_missing[@]}" </dev/null
fi

missing=()
for pkg in "${packages[@]}"; do
    status=$(dpkg-query -W -f='${db:Status-Abbrev}' "$pkg" 2>/dev/null || true)
    if [[ $status != ii* ]]; then
        missing+=("$pkg")
    fi
done

if [[ ${#missing[@]} == 0 ]]; then
    say "all ${#packages[@]} packages are installed"
    exit 0
fi
say "missing: ${missing[*]}"

if ! command -v apt-get >/dev/null 2>&1; then
    echo "setup.sh: apt-get not found; install these packages (Debian 12 names): ${missing[*]}" >&2
    exit 1
fi
sudo=()
if [[ $(id -u) != 0 ]]; then
    if command -v sudo >/dev/null 2>&1; then
        sudo=(sudo)
    else
        echo "setup.sh: not root and no sudo; as root run: apt-get install ${missing[*]}" >&2
        exit 1
    fi
fi
apt_quiet=()
if [[ $quiet == 1 ]]; then
    apt_quiet=(-qq)
fi

say "apt-get update"
"${sudo[@]}" apt-get "${apt_quiet[@]}" update </dev/null
say "apt-get install ${missing[*]}"
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get "${apt_quiet[@]}" install -y --no-install-recommends "${missing[@]}" </dev/null
say "installed ${#missing[@]} packages"
