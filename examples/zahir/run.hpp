#pragma once
// zahir run PIPELINE.toml: every job of a pipeline file (input x frame x view), or one shard of them, with one
// GL context and one load of each model per process; a JSON-lines manifest; --resume skips what a manifest says
// is done. A model that fails fails its jobs and the run goes on.

#include <span>
#include <string_view>

namespace zahir::cli {

inline constexpr std::string_view run_help =
    R"(usage: zahir run PIPELINE.toml [--shard K/N] [--manifest FILE] [--resume] [--force]
                 [--progress text|json|none]

Runs a pipeline file: its inputs ([input]: files, glob, list; animation with time, times or frames and fps),
its views ([camera]: the view options of zahir render, orbit N or views front|back|left|right|top|bottom) and its
outputs ([[render]]: a PNG per style, the options of zahir render; [[lines]]: JSON or SVG, those of zahir
lines; shader = "FILE.frag" runs a GLSL fragment program of yours over the picture, reading it as
sampler2D u_input0, with [render.uniforms] NAME = number | [x, y, z] | [x, y, z, w]; [[animate]]: output = DIR
of frames, apng, gif, the options of zahir animate (its own fps, duration, frames); [[lapped]]: a PNG and
uv_out, those of zahir lapped; [[curvature]]: CSV or PLY, once per model; [[export]]: a posed mesh, once per
model and frame), names made from {model}, {view}, {style}, {frame} and {time}. Keys are those options' names
with '_' for '-' (line_width for --line-width); relative paths start at the pipeline file's folder. The file is checked
whole before any work: an unknown key, a wrong type, a missing input or an output that cannot be written is
one line FILE:LINE: key 'KEY': message and exit 2, with nothing written.

Jobs are every input x frame x view, numbered in that order; each writes all outputs (atomically).
  --shard K/N       run only the jobs whose number mod N is K (a job array's index and size)
  --manifest FILE   write one JSON line a job: job, id, inputs and their FNV-1a 64 hashes, outputs, seconds,
                    status (ok or failed) and message; {shard} in FILE becomes K (also the key manifest)
  --resume          skip jobs the manifest lists as ok for this pipeline and these inputs whose outputs exist;
                    replace the other outputs (needs a manifest)
  --force           replace existing outputs
  --progress MODE   text (a line on a terminal; default), json (a JSON line a job on stderr) or none
  --check-keys      (no PIPELINE) list the options of render, lines, animate, lapped, curvature and export
                    that no pipeline key stands for, one "COMMAND OPTION" a line; exit 3 when there is one
Exit codes: 0 every job ok, 3 a job failed (the others ran; see the manifest and stderr), 2 bad pipeline or
command line, 1 internal error.
)";

/// zahir run: the exit code.
int run_run(std::span<const std::string_view> argv);

}  // namespace zahir::cli
