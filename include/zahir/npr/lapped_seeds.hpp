#pragma once
// Where the next lapped-texture patch goes: among the uncovered faces, the one at a chosen surface distance from
// the covered region, so each new patch's opaque region overlaps what is covered by a small rim instead of
// landing in the middle of it (Praun 2000 seeds at random uncovered faces; this placement is ours and is what
// brings the draws per face from 6-18 down to about 2).

#include <cstdint>
#include <iterator>
#include <queue>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"

namespace zahir::npr::detail {

/// Distance from each face to the covered faces, over the face graph (centroid to centroid, in units of the
/// field's scale), capped at `cap`: updated locally as faces get covered (a Dijkstra from the newly covered
/// faces that stops where the distance no longer drops or passes the cap), so the total work is O(n log n) for
/// patches whose reach is bounded by the cap. The uncovered faces sit in an ordered set by (distance, rank),
/// rank the face's place in a random order, so every choice is deterministic.
class SeedQueue {
public:
    SeedQueue(std::span<const Vec3> centroids, std::span<const float> scale, std::span<const FaceNeighbors> nbr,
              std::span<const std::uint8_t> candidate, std::span<const Index> order, float cap)
        : c_(centroids), scale_(scale), nbr_(nbr), cap_(cap), dist_(centroids.size(), cap),
          rank_(centroids.size(), 0), in_(centroids.size(), 0) {
        for (std::size_t i = 0; i < order.size(); ++i) rank_[order[i]] = std::uint32_t(i);
        for (std::size_t f = 0; f < c_.size(); ++f)
            if (candidate[f]) set_.insert({cap_, rank_[f], Index(f)}), in_[f] = 1;
    }

    bool empty() const { return set_.empty(); }

    /// The uncovered face whose distance is the smallest at or above `target`, or the farthest if none is that
    /// far (the middle of the largest hole left); ties go to the earlier face in the random order.
    Index next(float target) const {
        auto it = set_.lower_bound({target, 0, 0});
        if (it == set_.end()) it = std::prev(set_.end());
        return it->face;
    }
    bool contains(Index f) const { return in_[f] != 0; }

    /// Up to `count` seeds for one batch: next(target) first, then further faces in the same order (up from
    /// `target`, then down from it), each at least `spacing` scales (straight-line, so at least as far over the
    /// surface) from every seed taken, so that patches of one batch cannot reach each other; at most `scan`
    /// entries are looked at.
    std::vector<Index> batch(float target, std::size_t count, float spacing, std::size_t scan) const {
        std::vector<Index> out;
        if (set_.empty()) return out;
        const auto far_enough = [&](Index f) {
            for (Index g : out)
                if (glm::length(c_[f] - c_[g]) < spacing * 0.5f * (scale_[f] + scale_[g])) return false;
            return true;
        };
        const auto start = set_.lower_bound({target, 0, 0});
        std::size_t looked = 0;
        for (auto it = start; it != set_.end() && out.size() < count && looked < scan; ++it, ++looked)
            if (far_enough(it->face)) out.push_back(it->face);
        for (auto it = start; it != set_.begin() && out.size() < count && looked < scan; ++looked) {
            --it;
            if (far_enough(it->face)) out.push_back(it->face);
        }
        return out;
    }

    /// `faces` are now covered: they leave the set and the distances around them drop.
    void cover(std::span<const Index> faces) {
        using Item = std::pair<float, Index>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
        for (Index f : faces) {
            set_dist(f, 0.0f);
            remove(f);
            queue.push({0.0f, f});
        }
        while (!queue.empty()) {
            const auto [d, f] = queue.top();
            queue.pop();
            if (d > dist_[f]) continue;
            for (Index g : nbr_[f]) {
                if (g == invalid_index) continue;
                const float step = glm::length(c_[g] - c_[f]) * 2.0f / (scale_[f] + scale_[g]);
                const float nd = d + step;
                if (!(nd < dist_[g]) || nd >= cap_) continue;
                set_dist(g, nd);
                queue.push({nd, g});
            }
        }
    }

    /// A face that cannot be covered (its seed patch failed) leaves the set without changing distances.
    void drop(Index f) { remove(f); }

private:
    struct Key {
        float dist;
        std::uint32_t rank;
        Index face;
        bool operator<(const Key& o) const { return dist != o.dist ? dist < o.dist : rank < o.rank; }
    };
    void remove(Index f) {
        if (!in_[f]) return;
        set_.erase({dist_[f], rank_[f], f});
        in_[f] = 0;
    }
    void set_dist(Index f, float d) {
        if (in_[f]) {
            set_.erase({dist_[f], rank_[f], f});
            set_.insert({d, rank_[f], f});
        }
        dist_[f] = d;
    }

    std::span<const Vec3> c_;
    std::span<const float> scale_;
    std::span<const FaceNeighbors> nbr_;
    float cap_;
    std::vector<float> dist_;
    std::vector<std::uint32_t> rank_;
    std::vector<std::uint8_t> in_;
    std::set<Key> set_;
};

}  // namespace zahir::npr::detail
