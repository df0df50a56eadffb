#!/bin/bash
# Issue 20's batch benchmark: the shared static meshes x 8 views x 3 styles, as one `zahir run` and as a shell
# loop of `zahir render` calls on the same jobs (one process, GL context and model load per picture). Prints
# pictures per minute for both, their ratio, the load average around each, and checks that both wrote the
# same bytes. benchmarks/batch.sh [ZAHIR] (default build/release/bin/zahir); SIZE, SAMPLES, STYLES and DATA
# (the shared static meshes' folder) change the batch.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
zahir=$(realpath "${1:-$here/../build/release/bin/zahir}")
data=$(realpath "${DATA:-$here/../../shared/data/static}")
size=${SIZE:-400x400}
samples=${SAMPLES:-4}
read -r -a styles <<< "${STYLES:-gooch toon hatching}"
models=(armadillo/armadillo_libigl.obj bob/bob_tri.obj bunny/bunny_libigl.off camelhead/camelhead_libigl.off
        fandisk/fandisk_pmp.off maxplanck/max-planck.obj sphere/sphere_pmp.off spot/spot_triangulated.obj
        teapot/teapot.obj)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

{
    echo "[input]"
    printf 'files = ['
    for m in "${models[@]}"; do printf '"%s", ' "$data/$m"; done
    echo ']'
    echo "[camera]"
    echo "size = [${size%x*}, ${size#*x}]"
    echo "samples = $samples"
    echo "orbit = 8"
    echo "[[render]]"
    echo "output = \"$work/run/{model}-{view}-{style}.png\""
    printf 'style = ['
    for s in "${styles[@]}"; do printf '"%s", ' "$s"; done
    echo ']'
} > "$work/batch.toml"
pictures=$(( ${#models[@]} * 8 * ${#styles[@]} ))

load() { cut -d' ' -f1-3 /proc/loadavg; }
echo "batch: ${#models[@]} models x 8 views x ${#styles[@]} styles (${styles[*]}) = $pictures pictures, ${size}, $samples samples"

echo "zahir run: load before $(load)"
t0=$(date +%s.%N)
"$zahir" run "$work/batch.toml" --progress none
t1=$(date +%s.%N)
echo "zahir run: load after $(load)"

mkdir -p "$work/loop"
echo "shell loop: load before $(load)"
t2=$(date +%s.%N)
for m in "${models[@]}"; do
    stem=$(basename "${m%.*}")
    for k in 0 1 2 3 4 5 6 7; do
        for s in "${styles[@]}"; do
            "$zahir" render "$data/$m" -o "$work/loop/$stem-orbit$k-$s.png" --style "$s" --size "$size" \
                --samples "$samples" --azimuth $((30 + 45 * k))
        done
    done
done
t3=$(date +%s.%N)
echo "shell loop: load after $(load)"

same=0
for f in "$work"/loop/*.png; do cmp -s "$f" "$work/run/$(basename "$f")" && same=$((same + 1)); done
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" -v n="$pictures" -v same="$same" 'BEGIN {
    run = b - a; loop = d - c;
    printf "zahir run:  %.1f s, %.1f pictures/min\n", run, 60 * n / run;
    printf "shell loop: %.1f s, %.1f pictures/min\n", loop, 60 * n / loop;
    printf "ratio: %.2fx; identical pictures: %d of %d\n", loop / run, same, n }'
