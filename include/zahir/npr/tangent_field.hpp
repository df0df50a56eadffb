#pragma once
// TangentField: one tangent direction and one scale per face, the field lapped textures follow (Praun 2000,
// sec. 3): from smoothed principal curvature directions, from a world axis, or from a few user-given faces.

#include <algorithm>
#include <cmath>
#include <deque>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"
#include "zahir/core/types.hpp"
#include "zahir/surface/curvature.hpp"

namespace zahir::npr {

/// Per face: `up[f]` is the unit tangent the texture's v axis follows (Praun's T direction) and `scale[f]` the
/// model-space length one texture width covers (|T|). The texture's u axis is S = T x n, so the map from the
/// surface to the texture keeps orientation (Praun's S = n x T would mirror it).
struct TangentField {
    std::vector<Vec3> up;
    std::vector<float> scale;

    std::size_t size() const { return up.size(); }
    Vec3 t(std::size_t f) const { return up[f] * scale[f]; }
};

namespace detail {

/// A face's unit normal and an orthonormal tangent frame (e1 along its first edge); zero vectors when degenerate.
struct FaceFrame {
    Vec3 n{0.0f}, e1{0.0f}, e2{0.0f};
    bool valid = false;
};

inline FaceFrame face_frame(std::span<const Vec3> p, const Triangle& t) {
    FaceFrame fr;
    const Vec3 a = p[t[1]] - p[t[0]], b = p[t[2]] - p[t[0]];
    const Vec3 c = glm::cross(a, b);
    const float len = glm::length(c), la = glm::length(a);
    if (!(len > 0.0f) || !(la > 0.0f) || !std::isfinite(len)) return fr;
    fr.n = c / len;
    fr.e1 = a / la;
    fr.e2 = glm::cross(fr.n, fr.e1);
    fr.valid = true;
    return fr;
}

inline std::vector<FaceFrame> face_frames(std::span<const Vec3> p, std::span<const Triangle> tris) {
    std::vector<FaceFrame> out(tris.size());
    for (std::size_t f = 0; f < tris.size(); ++f) out[f] = face_frame(p, tris[f]);
    return out;
}

/// A direction in a face's plane, as the complex number w * e^{i n theta} in the face frame: n = 2 for line
/// fields (d and -d are the same), 1 for vector fields. Averaging these is how symmetric fields are smoothed.
inline Vec2 encode(const FaceFrame& fr, const Vec3& d, float weight, int n) {
    const float x = glm::dot(d, fr.e1), y = glm::dot(d, fr.e2);
    if (x == 0.0f && y == 0.0f) return Vec2(0.0f);
    const float theta = std::atan2(y, x) * float(n);
    return weight * Vec2(std::cos(theta), std::sin(theta));
}

inline Vec3 decode(const FaceFrame& fr, const Vec2& z, int n) {
    const float theta = std::atan2(z.y, z.x) / float(n);
    return std::cos(theta) * fr.e1 + std::sin(theta) * fr.e2;
}

/// `iterations` Jacobi steps of averaging each face's encoded direction with its edge neighbours' (each
/// carried into the face's plane by projection); faces with `fixed[f]` keep their value.
inline void smooth_encoded(std::span<const FaceFrame> frames, std::span<const FaceNeighbors> nbr, std::vector<Vec2>& z,
                           int n, int iterations, std::span<const std::uint8_t> fixed = {}) {
    std::vector<Vec2> next(z.size());
    for (int it = 0; it < iterations; ++it) {
        for (std::size_t f = 0; f < z.size(); ++f) {
            if (!frames[f].valid || (!fixed.empty() && fixed[f])) {
                next[f] = z[f];
                continue;
            }
            Vec2 sum = z[f];
            for (Index g : nbr[f]) {
                if (g == invalid_index || !frames[g].valid) continue;
                const float w = glm::length(z[g]);
                if (w == 0.0f) continue;
                sum += encode(frames[f], decode(frames[g], z[g], n), w, n);
            }
            next[f] = sum * 0.25f;
        }
        z.swap(next);
    }
}

/// Gives each face's direction the sign that agrees with the face it was reached from, breadth first from the
/// lowest-numbered face of each component (whose sign makes the direction point toward +`prefer`). A line field
/// has no sign of its own; this makes neighbours agree everywhere except across the unavoidable cut lines.
inline void comb(std::span<const FaceNeighbors> nbr, std::vector<Vec3>& up, const Vec3& prefer) {
    std::vector<std::uint8_t> seen(up.size(), 0);
    std::deque<Index> queue;
    for (std::size_t root = 0; root < up.size(); ++root) {
        if (seen[root]) continue;
        if (glm::dot(up[root], prefer) < 0.0f) up[root] = -up[root];
        seen[root] = 1;
        queue.push_back(Index(root));
        while (!queue.empty()) {
            const Index f = queue.front();
            queue.pop_front();
            for (Index g : nbr[f]) {
                if (g == invalid_index || seen[g]) continue;
                if (glm::dot(up[g], up[f]) < 0.0f) up[g] = -up[g];
                seen[g] = 1;
                queue.push_back(g);
            }
        }
    }
}

inline void check_scale(float scale) {
    if (!(scale > 0.0f) || !std::isfinite(scale))
        throw std::invalid_argument("tangent field: the scale must be positive and finite, got " +
                                    std::to_string(scale));
}

}  // namespace detail

enum class PrincipalDirection { minimum, maximum };

struct PrincipalFieldOptions {
    float scale = 1.0f;             // model units per texture width, on every face
    int smoothing_iterations = 20;  // Jacobi steps of neighbour averaging (each reaches one ring further)
    PrincipalDirection follow = PrincipalDirection::minimum;  // texture up along d2 (least curving) or d1
    Vec3 prefer{0.0f, 1.0f, 0.0f};                            // the sign each component's combing starts from
};

/// The texture's up along a principal curvature direction, as a line field: each face averages its vertices'
/// directions weighted by anisotropy |k1 - k2| (so umbilic, noisy directions count for little), then the field is
/// smoothed by averaging with neighbours and combed to one sign. Praun 2001 (sec. 4) smooths its hatching field
/// the same way in spirit; Hertzmann-Zorin's global optimisation is not done here.
inline TangentField principal_direction_field(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                              std::span<const FaceNeighbors> neighbors, const PrincipalCurvatures& c,
                                              const PrincipalFieldOptions& o = {}) {
    detail::check_scale(o.scale);
    const auto frames = detail::face_frames(positions, triangles);
    std::vector<Vec2> z(triangles.size(), Vec2(0.0f));
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        if (!frames[f].valid) continue;
        for (Index v : triangles[f]) {
            const Vec3 d = o.follow == PrincipalDirection::minimum ? c.d2[v] : c.d1[v];
            const float w = std::abs(c.k1[v] - c.k2[v]);
            if (std::isfinite(w)) z[f] += detail::encode(frames[f], d, w, 2);
        }
    }
    // Normalise the weights to the mesh's typical anisotropy, so the smoothing does not depend on its units.
    std::vector<float> w;
    w.reserve(z.size());
    for (const Vec2& q : z) w.push_back(glm::length(q));
    std::nth_element(w.begin(), w.begin() + std::ptrdiff_t(w.size() / 2), w.end());
    const float median = w.empty() ? 0.0f : w[w.size() / 2];
    if (median > 0.0f)
        for (Vec2& q : z) q /= median;
    detail::smooth_encoded(frames, neighbors, z, 2, o.smoothing_iterations);
    TangentField out;
    out.up.resize(triangles.size());
    out.scale.assign(triangles.size(), o.scale);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        out.up[f] = glm::length(z[f]) > 0.0f ? detail::decode(frames[f], z[f], 2) : frames[f].e1;
    detail::comb(neighbors, out.up, o.prefer);
    return out;
}

/// The texture's up along `axis` projected onto each face; where the face is nearly perpendicular to it (the
/// poles of a sphere about it) the projection of `fallback` is used instead.
inline TangentField axis_field(std::span<const Vec3> positions, std::span<const Triangle> triangles, Vec3 axis,
                               float scale, Vec3 fallback = Vec3(0.0f, 0.0f, 1.0f)) {
    detail::check_scale(scale);
    if (!(glm::length(axis) > 0.0f)) throw std::invalid_argument("axis_field: the axis is zero");
    axis = glm::normalize(axis);
    if (glm::length(glm::cross(axis, fallback)) < 1e-3f) fallback = Vec3(1.0f, 0.0f, 0.0f);
    TangentField out;
    out.up.resize(triangles.size());
    out.scale.assign(triangles.size(), scale);
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const auto fr = detail::face_frame(positions, triangles[f]);
        if (!fr.valid) {
            out.up[f] = Vec3(0.0f);
            continue;
        }
        Vec3 d = axis - glm::dot(axis, fr.n) * fr.n;
        if (glm::length(d) < 0.05f) d = fallback - glm::dot(fallback, fr.n) * fr.n;
        out.up[f] = glm::length(d) > 0.0f ? glm::normalize(d) : fr.e1;
    }
    return out;
}

/// A field set by the user on a few faces (a direction each, projected into its face) and carried to every
/// other face (Praun 2000, sec. 3): breadth first from the nearest constraint, then smoothed as a vector field
/// with the constraints held. Faces no constraint reaches (other components) get their first edge.
inline TangentField interpolate_field(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                      std::span<const FaceNeighbors> neighbors,
                                      std::span<const std::pair<Index, Vec3>> constraints, float scale,
                                      int smoothing_iterations = 20) {
    detail::check_scale(scale);
    const auto frames = detail::face_frames(positions, triangles);
    std::vector<Vec2> z(triangles.size(), Vec2(0.0f));
    std::vector<std::uint8_t> fixed(triangles.size(), 0), seen(triangles.size(), 0);
    std::deque<Index> queue;
    for (const auto& [f, d] : constraints) {
        if (f >= triangles.size())
            throw std::invalid_argument("interpolate_field: face " + std::to_string(f) + " of " +
                                        std::to_string(triangles.size()));
        if (!frames[f].valid) continue;
        z[f] = detail::encode(frames[f], d, 1.0f, 1);
        if (glm::length(z[f]) == 0.0f) continue;
        fixed[f] = seen[f] = 1;
        queue.push_back(f);
    }
    while (!queue.empty()) {
        const Index f = queue.front();
        queue.pop_front();
        for (Index g : neighbors[f]) {
            if (g == invalid_index || seen[g] || !frames[g].valid) continue;
            z[g] = detail::encode(frames[g], detail::decode(frames[f], z[f], 1), 1.0f, 1);
            seen[g] = 1;
            queue.push_back(g);
        }
    }
    detail::smooth_encoded(frames, neighbors, z, 1, smoothing_iterations, fixed);
    TangentField out;
    out.up.resize(triangles.size());
    out.scale.assign(triangles.size(), scale);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        out.up[f] = glm::length(z[f]) > 0.0f ? detail::decode(frames[f], z[f], 1) : frames[f].e1;
    return out;
}

/// principal_direction_field for any surface that caches curvature (StaticSurface and the animated ones).
template <TopologicalSurface S>
TangentField principal_direction_field(const S& s, const PrincipalFieldOptions& o = {}) {
    return principal_direction_field(s.positions(), s.triangles(), s.face_neighbors(), s.curvature(), o);
}

}  // namespace zahir::npr
