#pragma once
// A bound on how far a skinned model's transforms can carry a vertex, checked once at load time. Finite values
// can still overflow later: a joint scale of 3.4e38 times a position of 2, or a cubic-spline tangent of 1e30
// over a key gap of 1e10 seconds, gives infinity (or, cast to float, undefined behaviour) in the posed mesh,
// and one infinite vertex left `lines` spinning in bounding_sphere. The bound is conservative (it multiplies
// norms along each joint's chain) and cheap (one pass over the keys, one walk up each joint's ancestors); a real
// model is more than thirty orders of magnitude below it.

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "zahir/core/error.hpp"
#include "zahir/surface/skinned_surface.hpp"

namespace zahir::io::detail {

/// The largest component magnitude a sampler can produce at any time: its values for step and linear
/// interpolation; for a cubic spline, |v| <= max|v_k| + 0.3 * t_d * max|tangent| (the Hermite basis: h00 + h01 = 1,
/// |h10| + |h11| <= 8/27 of t_d), bounded here by the largest of all its floats times (1 + largest key gap).
inline double sampler_bound(const Sampler& s) {
    double most = 0.0, gap = 0.0;
    for (const float v : s.values) most = std::max(most, std::abs(double(v)));
    if (s.interpolation != SamplerInterpolation::cubic_spline) return most;
    for (std::size_t k = 1; k < s.times.size(); ++k) gap = std::max(gap, double(s.times[k]) - s.times[k - 1]);
    return most * (1.0 + gap);
}

/// Throws LoadError(file, ...) when a sampler's values between keys, or a vertex posed by any rest or animated
/// transform, could leave float's range.
inline void check_pose_range(const SkinnedModel& model, const std::string& file) {
    const Skeleton& sk = model.skeleton;
    const std::size_t n = sk.num_nodes();
    // Per node: the largest scale factor and the longest translation it can have, at rest or in any clip.
    std::vector<double> scale(n, 0.0), shift(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const Trs& t = sk.rest_pose()[i];
        for (int c = 0; c < 3; ++c) scale[i] = std::max(scale[i], std::abs(double(t.scale[c])));
        shift[i] = std::sqrt(glm::dot(DVec3(t.translation), DVec3(t.translation)));
    }
    const auto fmt = [](double x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3g", x);
        return std::string(buf);
    };
    for (std::size_t ci = 0; ci < model.clips.size(); ++ci) {
        const Clip& clip = model.clips[ci];
        for (std::size_t si = 0; si < clip.samplers.size(); ++si)
            if (!(sampler_bound(clip.samplers[si]) <= FLT_MAX))
                throw LoadError(file, "animation " + std::to_string(ci) + " sampler " + std::to_string(si) +
                                          ": values between keys can reach " + fmt(sampler_bound(clip.samplers[si])) +
                                          ", beyond float range");
        for (const Channel& c : clip.channels) {
            if (c.node >= n || c.sampler >= clip.samplers.size()) continue;
            const double b = sampler_bound(clip.samplers[c.sampler]);
            if (c.path == ChannelPath::scale) scale[c.node] = std::max(scale[c.node], b);
            if (c.path == ChannelPath::translation) shift[c.node] = std::max(shift[c.node], std::sqrt(3.0) * b);
        }
    }
    double radius = 0.0;
    for (const Vec3& p : model.mesh.positions) radius = std::max(radius, std::sqrt(glm::dot(DVec3(p), DVec3(p))));
    // Morph targets move a bind vertex by at most sum_t |w_t| max_v |d_tv|, |w_t| bounded by the defaults and by
    // every weight sampler of that node.
    const auto& morphs = model.mesh.morphs;
    std::vector<double> weight_bound(morphs.size(), 0.0);
    for (std::size_t i = 0; i < morphs.size(); ++i)
        for (const float w : morphs[i].weights) weight_bound[i] = std::max(weight_bound[i], std::abs(double(w)));
    for (const Clip& clip : model.clips)
        for (const WeightChannel& c : clip.weight_channels)
            if (c.morph < morphs.size() && c.sampler < clip.samplers.size())
                weight_bound[c.morph] = std::max(weight_bound[c.morph], sampler_bound(clip.samplers[c.sampler]));
    double morph_reach = 0.0;
    for (std::size_t i = 0; i < morphs.size(); ++i) {
        double reach = 0.0;
        for (std::size_t t = 0; t < morphs[i].targets; ++t) {
            double longest = 0.0;
            for (std::size_t v = 0; v < morphs[i].vertices; ++v) {
                const DVec3 d(morphs[i].positions[t * morphs[i].vertices + v]);
                longest = std::max(longest, std::sqrt(glm::dot(d, d)));
            }
            reach += weight_bound[i] * longest;
        }
        morph_reach = std::max(morph_reach, reach);
    }
    radius += morph_reach;
    if (!(radius <= FLT_MAX))
        throw LoadError(file, "morph targets can carry a vertex " + fmt(radius) +
                                  " from the origin, beyond float range (their deltas or weights are too large)");
    for (std::size_t j = 0; j < sk.num_joints(); ++j) {
        const glm::mat4& ibm = sk.inverse_bind()[j];
        double frobenius = 0.0;
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) frobenius += double(ibm[c][r]) * ibm[c][r];
        double reach = std::sqrt(frobenius) * radius + std::sqrt(glm::dot(DVec3(ibm[3]), DVec3(ibm[3])));
        for (Index v = sk.joints()[j]; v != invalid_index && v < n; v = sk.parents()[v])
            reach = scale[v] * reach + shift[v];
        if (!(reach <= FLT_MAX))
            throw LoadError(file, "joint '" + sk.names()[sk.joints()[j]] + "' can carry a vertex " + fmt(reach) +
                                      " from the origin, beyond float range (its rest or animated transforms, or "
                                      "its inverse bind matrix, are too large)");
    }
}

}  // namespace zahir::io::detail
