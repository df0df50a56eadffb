#pragma once
// Animation clips: keyframe samplers (step, linear with slerp, cubic spline) and channels on skeleton nodes,
// exactly as glTF 2.0 defines them (spec sec. 3.11 "Animations" and Appendix C "Interpolation").

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "zahir/core/types.hpp"
#include "zahir/surface/skeleton.hpp"

namespace zahir {

enum class SamplerInterpolation { step, linear, cubic_spline };
enum class ChannelPath { translation, rotation, scale };
/// What a clip does past its end: repeat from its start, or hold the end values.
enum class Playback { loop, clamp };

/// Key times (seconds, non-decreasing) and values, `width` floats per value (3, 4 for XYZW rotations, or one per
/// morph target for weights).
/// A cubic-spline sampler stores three values per key: in-tangent a_k, value v_k, out-tangent b_k.
struct Sampler {
    SamplerInterpolation interpolation = SamplerInterpolation::linear;
    std::vector<float> times;
    std::vector<float> values;
    int width = 3;

    float start() const { return times.empty() ? 0.0f : times.front(); }
    float end() const { return times.empty() ? 0.0f : times.back(); }
};

namespace detail {

/// glTF 2.0 Appendix C, spherical linear interpolation: a = acos|d|, s = sign(d); falls back to a normalised
/// lerp when the keys are closer than float precision can tell apart.
inline void slerp_xyzw(const float* a_in, const float* b_in, float t, float* out) {
    // Keys are normalised first: files round them (0.383, 0.924 has norm 1.00023), and acos of a dot product of
    // non-unit keys would bend the angle.
    double a[4], b[4], la = 0.0, lb = 0.0;
    for (int i = 0; i < 4; ++i) a[i] = a_in[i], b[i] = b_in[i], la += a[i] * a[i], lb += b[i] * b[i];
    la = la > 0.0 ? std::sqrt(la) : 1.0, lb = lb > 0.0 ? std::sqrt(lb) : 1.0;
    double d = 0.0;
    for (int i = 0; i < 4; ++i) a[i] /= la, b[i] /= lb, d += a[i] * b[i];
    const double s = d < 0.0 ? -1.0 : 1.0;
    const double ad = std::min(1.0, std::abs(d));
    const double angle = std::acos(ad);
    const double sa = std::sin(angle);
    double wa, wb;
    if (sa < 1e-6) {
        wa = 1.0 - t;
        wb = s * t;
    } else {
        wa = std::sin(angle * (1.0 - t)) / sa;
        wb = s * std::sin(angle * t) / sa;
    }
    double q[4], len = 0.0;
    for (int i = 0; i < 4; ++i) q[i] = wa * a[i] + wb * b[i], len += q[i] * q[i];
    len = std::sqrt(len);
    for (int i = 0; i < 4; ++i) out[i] = static_cast<float>(len > 0.0 ? q[i] / len : q[i]);
}

inline void normalise4(float* q) {
    double len = 0.0;
    for (int i = 0; i < 4; ++i) len += double(q[i]) * q[i];
    len = std::sqrt(len);
    if (len > 0.0)
        for (int i = 0; i < 4; ++i) q[i] = static_cast<float>(q[i] / len);
}

}  // namespace detail

/// The sampler's value at time `t` (seconds) into `out` (width floats). Before the first key and after the last
/// the end values hold; at a key time the key itself comes back exactly. `rotation` selects slerp for linear
/// sampling and renormalisation after the cubic spline.
inline void sample(const Sampler& s, double t, bool rotation, float* out) {
    const std::size_t n = s.times.size();
    const int w = s.width;
    const bool cubic = s.interpolation == SamplerInterpolation::cubic_spline;
    // Cubic keys are (a, v, b): the value of key k starts at float (3k + 1) * w.
    const auto value = [&](std::size_t k) { return s.values.data() + (cubic ? (3 * k + 1) * w : k * w); };
    if (n == 0) return;
    if (t <= s.times.front() || n == 1) {
        std::copy(value(0), value(0) + w, out);
        return;
    }
    if (t >= s.times.back()) {
        std::copy(value(n - 1), value(n - 1) + w, out);
        return;
    }
    // k: the last key with t_k <= t (so t_k <= t < t_{k+1}).
    const std::size_t k = static_cast<std::size_t>(
        std::upper_bound(s.times.begin(), s.times.end(), static_cast<float>(t)) - s.times.begin() - 1);
    if (static_cast<double>(s.times[k]) == t || s.interpolation == SamplerInterpolation::step) {
        std::copy(value(k), value(k) + w, out);
        return;
    }
    const double td = double(s.times[k + 1]) - s.times[k];
    const double u = (t - s.times[k]) / td;
    const float* vk = value(k);
    const float* vk1 = value(k + 1);
    if (s.interpolation == SamplerInterpolation::linear) {
        if (rotation && w == 4) {
            detail::slerp_xyzw(vk, vk1, static_cast<float>(u), out);
        } else {
            for (int i = 0; i < w; ++i) out[i] = static_cast<float>((1.0 - u) * vk[i] + u * vk1[i]);
        }
        return;
    }
    // Cubic Hermite spline, tangents per second hence the factor t_d (glTF 2.0 Appendix C):
    // v = (2u^3 - 3u^2 + 1) v_k + t_d (u^3 - 2u^2 + u) b_k + (-2u^3 + 3u^2) v_{k+1} + t_d (u^3 - u^2) a_{k+1}
    const float* bk = vk + w;    // out-tangent of key k
    const float* ak1 = vk1 - w;  // in-tangent of key k + 1
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = td * (u3 - 2 * u2 + u), h01 = -2 * u3 + 3 * u2, h11 = td * (u3 - u2);
    for (int i = 0; i < w; ++i) out[i] = static_cast<float>(h00 * vk[i] + h10 * bk[i] + h01 * vk1[i] + h11 * ak1[i]);
    if (rotation && w == 4) detail::normalise4(out);
}

/// One animated property of one skeleton node, driven by `sampler` (an index into the clip's samplers).
struct Channel {
    Index node = 0;
    ChannelPath path = ChannelPath::translation;
    Index sampler = 0;
};

/// The morph weights of one morphing mesh node (an index into SkinnedMesh::morphs), driven by `sampler`, whose
/// width is that node's number of targets.
struct WeightChannel {
    Index morph = 0;
    Index sampler = 0;
};

/// A named clip (glTF "animation"). Its time range is the union of its samplers' key ranges.
struct Clip {
    std::string name;
    std::vector<Sampler> samplers;
    std::vector<Channel> channels;
    std::vector<WeightChannel> weight_channels;

    float start() const {
        float t = samplers.empty() ? 0.0f : samplers.front().start();
        for (const auto& s : samplers) t = std::min(t, s.start());
        return t;
    }
    float end() const {
        float t = 0.0f;
        for (const auto& s : samplers) t = std::max(t, s.end());
        return t;
    }
    /// Length in seconds from time 0, as viewers report it (glTF clips usually start at 0).
    float duration() const { return end(); }

    /// Clip time for a playback time: looping repeats [start, end); clamping leaves t to the samplers.
    double local_time(double t, Playback playback) const {
        const double a = start(), b = end();
        if (playback == Playback::clamp || !(b > a)) return t;
        const double r = std::fmod(t - a, b - a);
        return a + (r < 0.0 ? r + (b - a) : r);
    }

    /// Overwrites the animated components of `pose` (one Trs per skeleton node) with their values at `t`.
    /// Nodes the clip does not animate keep what `pose` held (normally the rest pose).
    void apply(double t, std::span<Trs> pose, Playback playback = Playback::clamp) const {
        const double lt = local_time(t, playback);
        float v[4];
        for (const Channel& c : channels) {
            if (c.node >= pose.size() || c.sampler >= samplers.size()) continue;  // validated by the loader
            Trs& trs = pose[c.node];
            const bool rot = c.path == ChannelPath::rotation;
            sample(samplers[c.sampler], lt, rot, v);
            switch (c.path) {
                case ChannelPath::translation: trs.translation = Vec3(v[0], v[1], v[2]); break;
                case ChannelPath::rotation:
                    // Files store rotations rounded (SimpleSkin's 0.707, 0.707 has norm 0.99985); the TRS matrix
                    // needs a unit quaternion, so every sampled rotation is normalised, not only cubic ones.
                    detail::normalise4(v);
                    trs.rotation = glm::quat(v[3], v[0], v[1], v[2]);
                    break;
                case ChannelPath::scale: trs.scale = Vec3(v[0], v[1], v[2]); break;
            }
        }
    }

    /// Overwrites the weights of the morphing nodes the clip animates (one vector per node, indexed as
    /// WeightChannel::morph) with their values at `t`; a channel whose width is not its vector's size is skipped
    /// (the loader refuses such files). The weights the clip does not animate keep what they held.
    void apply_weights(double t, std::span<std::vector<float>* const> weights,
                       Playback playback = Playback::clamp) const {
        const double lt = local_time(t, playback);
        for (const WeightChannel& c : weight_channels) {
            if (c.morph >= weights.size() || c.sampler >= samplers.size()) continue;
            std::vector<float>& w = *weights[c.morph];
            if (static_cast<std::size_t>(samplers[c.sampler].width) != w.size()) continue;
            sample(samplers[c.sampler], lt, false, w.data());
        }
    }
};

}  // namespace zahir
