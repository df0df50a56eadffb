#!/bin/sh
# GNU parallel on one machine (or several, with parallel's --sshlogin): N shards of a pipeline at once, then
# their manifests merged. ./parallel.sh PIPELINE.toml [N] (default: one shard a core).
#   ZAHIR=path/to/zahir ./examples/batch/parallel.sh examples/batch/shared_orbit.toml 4
set -eu
pipeline=${1:?usage: parallel.sh PIPELINE.toml [SHARDS]}
shards=${2:-$(nproc)}
zahir=${ZAHIR:-zahir}
manifests=${MANIFESTS:-manifests}
mkdir -p "$manifests"
last=$((shards - 1))
parallel --will-cite --line-buffer -j "$shards" \
    "$zahir" run "$pipeline" --shard "{}/$shards" --manifest "$manifests/shard-{}.jsonl" --progress none \
    ::: $(seq 0 "$last") || true   # a failed job is in its shard's manifest; the merge below reports it
"$zahir" manifest merge "$manifests"/shard-*.jsonl -o "$manifests/all.jsonl"
