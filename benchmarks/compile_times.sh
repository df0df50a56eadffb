#!/bin/bash
# Compile time and peak memory of the example programs, the umbrella header and the CLI: what a researcher waits
# for after editing one file. Each translation unit is compiled alone (one process, -O2, the release preset's
# -march), three times; the median wall time, its user time and the peak resident memory are printed.
#   bash benchmarks/compile_times.sh [FILE.cpp ...]   (from the repository root; Debian's packages installed)
# Quote it with the machine's load (uptime): compiles share the cores with whatever else runs.
set -euo pipefail
cd "$(dirname "$0")/.."
cxx=${CXX:-g++}
flags=(-std=gnu++20 -O2 -march=x86-64-v2 -Iinclude $(pkg-config --cflags eigen3 stb epoxy) -DZAHIR_VERSION=\"0\" -c -o /dev/null)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '#include <zahir/zahir.hpp>\nint main() {}\n' > "$tmp/umbrella.cpp"
# FILE@FLAG compiles FILE with one extra flag: custom_family against the compiled core (zahir::compiled, whose
# loaders are compiled once into zahir_compiled: core/compiled.hpp).
units=(examples/custom_family/custom_family.cpp examples/custom_family/custom_family.cpp@-DZAHIR_COMPILED_CORE
       examples/animated_lines/animated_lines.cpp
       examples/custom_pipeline/custom_pipeline.cpp "$tmp/umbrella.cpp" examples/zahir/main.cpp)
[ $# -gt 0 ] && units=("$@")  # or the files named
echo "# $($cxx --version | head -1); $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-48s %8s %8s %9s\n' "translation unit" "wall s" "user s" "peak MB"
for unit in "${units[@]}"; do
    u=${unit%@*}
    extra=()
    [ "$u" != "$unit" ] && extra=("${unit#*@}")
    rows=()
    for _ in 1 2 3; do
        /usr/bin/time -f '%e %U %M' -o "$tmp/t" "$cxx" "${flags[@]}" "${extra[@]}" -Iexamples/zahir "$u"
        rows+=("$(cat "$tmp/t")")
    done
    median=$(printf '%s\n' "${rows[@]}" | sort -n | sed -n 2p)
    read -r wall user kb <<< "$median"
    name=$u
    [ ${#extra[@]} -gt 0 ] && name="$u ${extra[0]}"
    [ "$u" = "$tmp/umbrella.cpp" ] && name="#include <zahir/zahir.hpp>, empty main"
    printf '%-48s %8.1f %8.1f %9d\n' "$name" "$wall" "$user" "$((kb / 1024))"
done
