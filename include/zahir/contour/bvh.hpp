#pragma once
// A bounding volume hierarchy over a triangle mesh, for CPU ray casts (visibility of lines).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir {

/// Binary BVH, median split on the longest axis of the centroid bounds, leaves of up to 4 triangles.
/// Built once per geometry; query with `any_hits`.
class TriangleBvh {
public:
    TriangleBvh() = default;

    TriangleBvh(std::span<const Vec3> positions, std::span<const Triangle> triangles)
        : positions_(positions.begin(), positions.end()), triangles_(triangles.begin(), triangles.end()) {
        order_.resize(triangles.size());
        std::iota(order_.begin(), order_.end(), Index{0});
        centroids_.resize(triangles.size());
        for (std::size_t f = 0; f < triangles.size(); ++f)
            centroids_[f] =
                (positions_[triangles_[f][0]] + positions_[triangles_[f][1]] + positions_[triangles_[f][2]]) / 3.0f;
        if (!triangles.empty()) {
            nodes_.reserve(2 * triangles.size() / leaf_size + 1);
            build(0, static_cast<Index>(triangles.size()));
        }
        centroids_.clear();
        centroids_.shrink_to_fit();
    }

    /// Counts the triangles the segment origin + s * dir, s in (s_min, s_max), crosses, stopping once `limit`
    /// hits are found; `skip(face)` returning true excludes a face.
    template <class Skip>
    unsigned count_hits(Vec3 origin, Vec3 dir, float s_min, float s_max, unsigned limit, const Skip& skip) const {
        if (nodes_.empty()) return 0;
        const Vec3 inv(1.0f / dir.x, 1.0f / dir.y, 1.0f / dir.z);
        unsigned hits = 0;
        Index stack[64];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = nodes_[stack[--top]];
            if (!slab(node, origin, inv, s_min, s_max)) continue;
            if (node.count > 0) {
                for (Index k = node.first; k < node.first + node.count; ++k) {
                    const Index f = order_[k];
                    if (skip(f)) continue;
                    if (intersect(f, origin, dir, s_min, s_max) && ++hits >= limit) return hits;
                }
            } else {
                if (top + 2 > 64) continue;  // cannot happen for median splits under 2^32 faces; never overflow
                stack[top++] = node.first;
                stack[top++] = node.first + 1;
            }
        }
        return hits;
    }

private:
    static constexpr Index leaf_size = 4;

    struct Node {
        Vec3 lo, hi;
        Index first = 0;  // leaf: first index into order_; inner: index of the left child (right is first + 1)
        Index count = 0;  // triangles in a leaf, 0 for an inner node
    };

    void build(Index begin, Index end) {
        // Iterative, with an explicit work list, so deep meshes cannot overflow the call stack.
        struct Task {
            Index node, begin, end;
        };
        nodes_.push_back({});
        std::vector<Task> work{{0, begin, end}};
        while (!work.empty()) {
            const Task task = work.back();
            work.pop_back();
            Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
            Vec3 clo = lo, chi = hi;
            for (Index k = task.begin; k < task.end; ++k) {
                const Triangle& t = triangles_[order_[k]];
                for (Index v : t) lo = glm::min(lo, positions_[v]), hi = glm::max(hi, positions_[v]);
                clo = glm::min(clo, centroids_[order_[k]]), chi = glm::max(chi, centroids_[order_[k]]);
            }
            nodes_[task.node].lo = lo;
            nodes_[task.node].hi = hi;
            const Index n = task.end - task.begin;
            const Vec3 extent = chi - clo;
            if (n <= leaf_size || (extent.x <= 0.0f && extent.y <= 0.0f && extent.z <= 0.0f)) {
                nodes_[task.node].first = task.begin;
                nodes_[task.node].count = n;
                continue;
            }
            const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
            const Index mid = task.begin + n / 2;
            std::nth_element(order_.begin() + task.begin, order_.begin() + mid, order_.begin() + task.end,
                             [&](Index a, Index b) { return centroids_[a][axis] < centroids_[b][axis]; });
            const auto left = static_cast<Index>(nodes_.size());
            nodes_.push_back({});
            nodes_.push_back({});
            nodes_[task.node].first = left;
            nodes_[task.node].count = 0;
            work.push_back({left, task.begin, mid});
            work.push_back({left + 1, mid, task.end});
        }
    }

    static bool slab(const Node& node, Vec3 o, Vec3 inv, float s_min, float s_max) {
        for (int k = 0; k < 3; ++k) {
            float a = (node.lo[k] - o[k]) * inv[k], b = (node.hi[k] - o[k]) * inv[k];
            if (a > b) std::swap(a, b);
            if (std::isnan(a) || std::isnan(b)) continue;  // ray parallel to and inside the slab's plane
            s_min = std::max(s_min, a);
            s_max = std::min(s_max, b);
            if (s_min > s_max) return false;
        }
        return true;
    }

    // Moller and Trumbore 1997, in double precision: grazing rays at silhouettes are the common case here.
    bool intersect(Index f, Vec3 origin, Vec3 dir, float s_min, float s_max) const {
        const DVec3 p0(positions_[triangles_[f][0]]), p1(positions_[triangles_[f][1]]),
            p2(positions_[triangles_[f][2]]);
        const DVec3 o(origin), d(dir);
        const DVec3 e1 = p1 - p0, e2 = p2 - p0;
        const DVec3 h = glm::cross(d, e2);
        const double det = glm::dot(e1, h);
        if (std::abs(det) < 1e-30) return false;
        const double inv = 1.0 / det;
        const DVec3 s = o - p0;
        const double u = inv * glm::dot(s, h);
        if (u < 0.0 || u > 1.0) return false;
        const DVec3 q = glm::cross(s, e1);
        const double v = inv * glm::dot(d, q);
        if (v < 0.0 || u + v > 1.0) return false;
        const double t = inv * glm::dot(e2, q);
        return t > s_min && t < s_max;
    }

    std::vector<Vec3> positions_;
    std::vector<Triangle> triangles_;
    std::vector<Index> order_;
    std::vector<Vec3> centroids_;
    std::vector<Node> nodes_;
};

}  // namespace zahir
