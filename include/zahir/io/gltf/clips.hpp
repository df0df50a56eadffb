#pragma once
// Step 5 of load_gltf: every animation as a clip of the skeleton (translation, rotation and scale channels) and
// of the morph targets (weights channels); channels on nodes that move no mesh, and weights of nodes without
// morph targets, left out with a warning.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/io/gltf/info.hpp"
#include "zahir/io/gltf/reader.hpp"
#include "zahir/io/gltf/skeleton.hpp"
#include "zahir/surface/animation_clip.hpp"
#include "zahir/surface/skeleton.hpp"

namespace zahir::io {

namespace detail {

/// `morph_of_node`: per glTF node, its morph targets in out.model.mesh.morphs (gltf_mesh's answer).
inline void gltf_clips(const tinygltf::Model& m, const GltfReader& rd, const GltfJoints& joints,
                       const std::vector<Index>& morph_of_node, GltfFile& out) {
    const std::size_t nn = m.nodes.size();
    GltfInfo& info = out.info;
    auto& warnings = out.model.warnings;
    const std::vector<Index>& local = joints.local;
    const std::vector<Index>& members = joints.members;
    const Skeleton& sk = out.model.skeleton;
    // Animations.
    for (std::size_t ai = 0; ai < m.animations.size(); ++ai) {
        const auto& a = m.animations[ai];
        const std::string where = "animation " + std::to_string(ai) + (a.name.empty() ? "" : " '" + a.name + "'");
        Clip clip;
        clip.name = a.name;
        GltfInfo::Animation ia;
        ia.name = a.name, ia.channels = a.channels.size(), ia.samplers = a.samplers.size();
        std::vector<Index> sampler_slot(a.samplers.size(), invalid_index);
        std::vector<int> sampler_width(a.samplers.size(), 0);
        for (std::size_t ci = 0; ci < a.channels.size(); ++ci) {
            const auto& c = a.channels[ci];
            const std::string cw = where + " channel " + std::to_string(ci);
            if (c.sampler < 0 || static_cast<std::size_t>(c.sampler) >= a.samplers.size())
                rd.fail(cw + ": sampler " + std::to_string(c.sampler) + " does not exist (" +
                        std::to_string(a.samplers.size()) + " samplers)");
            if (c.target_node < 0 || static_cast<std::size_t>(c.target_node) >= nn)
                rd.fail(cw + ": target node " + std::to_string(c.target_node) + " is not in the node tree (" +
                        std::to_string(nn) + " nodes)");
            ChannelPath target = ChannelPath::translation;
            const bool weights = c.target_path == "weights";
            if (c.target_path == "translation") target = ChannelPath::translation;
            else if (c.target_path == "rotation") target = ChannelPath::rotation;
            else if (c.target_path == "scale") target = ChannelPath::scale;
            else if (!weights) rd.fail(cw + ": unknown target path '" + c.target_path + "'");
            const Index node = local[static_cast<std::size_t>(c.target_node)];
            const Index morph = morph_of_node[static_cast<std::size_t>(c.target_node)];
            if (weights ? morph == invalid_index : (node == invalid_index || members.empty())) {
                ++ia.ignored_channels;
                continue;
            }
            // A weights sampler's output holds one scalar per morph target per key (three per key for a cubic
            // spline: in-tangents, values, out-tangents, each one per target; glTF 2.0 sec. 3.11).
            const int width = weights                           ? static_cast<int>(out.model.mesh.morphs[morph].targets)
                              : target == ChannelPath::rotation ? 4
                                                                : 3;
            const std::size_t si = static_cast<std::size_t>(c.sampler);
            if (sampler_slot[si] == invalid_index) {
                const auto& s = a.samplers[si];
                const std::string sw = where + " sampler " + std::to_string(si);
                Sampler out_s;
                out_s.width = width;
                if (s.interpolation == "LINEAR") out_s.interpolation = SamplerInterpolation::linear;
                else if (s.interpolation == "STEP") out_s.interpolation = SamplerInterpolation::step;
                else if (s.interpolation == "CUBICSPLINE") out_s.interpolation = SamplerInterpolation::cubic_spline;
                else rd.fail(sw + ": unknown interpolation '" + s.interpolation + "'");
                out_s.times = rd.floats(s.input, sw + " input", 1);
                out_s.values = rd.floats(s.output, sw + " output", weights ? 1 : static_cast<std::size_t>(width));
                const std::size_t n = out_s.times.size();
                const bool cubic = out_s.interpolation == SamplerInterpolation::cubic_spline;
                if (n == 0 || (cubic && n < 2)) rd.fail(sw + ": " + std::to_string(n) + " keys is too few");
                for (std::size_t k = 0; k < n; ++k)
                    if (!std::isfinite(out_s.times[k]) || (k > 0 && out_s.times[k] < out_s.times[k - 1]))
                        rd.fail(sw + " input: key time " + std::to_string(k) + " is not finite and non-decreasing");
                const std::size_t expect = (cubic ? 3 : 1) * n * static_cast<std::size_t>(width);
                if (out_s.values.size() != expect && weights)
                    rd.fail(sw + " output: " + std::to_string(out_s.values.size()) + " weights for " +
                            std::to_string(n) + " keys of the " + std::to_string(width) + " morph targets of node " +
                            std::to_string(c.target_node) + " (" + std::to_string(expect) + " expected" +
                            (cubic ? ": the cubic spline needs 3 per key and target)" : ")"));
                if (out_s.values.size() != expect)
                    rd.fail(sw + " output: " + std::to_string(out_s.values.size() / static_cast<std::size_t>(width)) +
                            " values for " + std::to_string(n) + " keys" +
                            (cubic ? " (cubic spline needs 3 per key)" : ""));
                sampler_slot[si] = static_cast<Index>(clip.samplers.size());
                sampler_width[si] = width;
                clip.samplers.push_back(std::move(out_s));
            } else if (sampler_width[si] != width) {
                rd.fail(cw + ": sampler " + std::to_string(si) + " is shared by channels of different widths");
            }
            if (weights) {
                clip.weight_channels.push_back({morph, sampler_slot[si]});
                ++ia.weight_channels;
                info.animates_weights = true;
            } else {
                clip.channels.push_back({sk.node_of_source(node), target, sampler_slot[si]});
            }
        }
        ia.duration = clip.duration();
        if (ia.ignored_channels)
            warnings.push_back(where + ": " + std::to_string(ia.ignored_channels) +
                               " channels ignored (nodes that move no mesh, or weights of nodes without morph "
                               "targets)");
        info.animations.push_back(ia);
        out.model.clips.push_back(std::move(clip));
    }
}

}  // namespace detail

}  // namespace zahir::io
