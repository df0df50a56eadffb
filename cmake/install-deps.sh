#!/bin/sh
# Installs the Debian 12 packages Zahir needs to build, test and benchmark. Idempotent and non-interactive:
# when everything is present it changes nothing and does not touch the network.
# Run as root, or as a user with sudo. With the argument `fuzz`, also what the fuzz preset needs.
set -eu

# build tools; meshes and math; offscreen OpenGL (EGL + Mesa's llvmpipe, loaded through libepoxy);
# images (PNG through libpng, stb for the other formats); glTF (tinygltf and the JSON it parses with);
# tests and benchmarks (gifsicle: a second GIF decoder for the animate tests);
# zahir run's pipeline files (toml++, header-only: it gives every node's line and column, which the
# pipeline's error messages name) and GNU parallel (the batch tests and examples/batch/ run shards with it)
packages="cmake g++ make pkg-config
libopenmesh-dev libeigen3-dev libglm-dev
libegl-dev libegl1-mesa-dev libgl1-mesa-dri libepoxy-dev
libpng-dev libstb-dev
libtinygltf-dev nlohmann-json3-dev
doctest-dev libbenchmark-dev
gifsicle
libtomlplusplus-dev parallel"
# `install-deps.sh fuzz`: also clang and its runtimes for the libFuzzer targets (the fuzz preset, CI), and
# clang-format for CI's layout check (.ci/format-check)
if [ "${1:-}" = "fuzz" ]; then
    packages="$packages clang libclang-rt-14-dev clang-format"
fi

missing=""
for p in $packages; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    case "$status" in
        *"install ok installed"*) ;;
        *) missing="$missing $p" ;;
    esac
done

if [ -z "$missing" ]; then
    echo "install-deps: all $(echo $packages | wc -w) packages present"
    exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
    as_root=""
elif command -v sudo >/dev/null 2>&1; then
    as_root="sudo"
else
    echo "install-deps: missing:$missing; run this script as root (or install sudo)" >&2
    exit 1
fi

echo "install-deps: installing$missing"
export DEBIAN_FRONTEND=noninteractive
$as_root apt-get update -qq
# shellcheck disable=SC2086
$as_root apt-get install -y -qq --no-install-recommends $missing
