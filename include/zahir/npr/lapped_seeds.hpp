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
/// patches whose reach is bounded by the cap. The uncovered faces are ordered by (distance, rank), rank the
/// face's place in a random order, so every choice is deterministic.
///
/// Most uncovered faces sit at the cap (nothing covered near them yet), and ordered by rank alone those are the
/// random order itself: they are kept as that array with a flag per face (a face leaves it once, when covered or
/// when something covered comes within the cap), and only the band below the cap is an ordered set. The order
/// is the same as one set of every face (what this was until issue 19's 1.38M-face runs, where that set's
/// pointer chasing was a sixth of the time), so the seeds are the same, bit for bit.
class SeedQueue {
public:
    SeedQueue(std::span<const Vec3> centroids, std::span<const float> scale, std::span<const FaceNeighbors> nbr,
              std::span<const std::uint8_t> candidate, std::span<const Index> order, float cap)
        : c_(centroids),
          scale_(scale),
          nbr_(nbr),
          cap_(cap),
          dist_(centroids.size(), cap),
          rank_(centroids.size(), 0),
          in_(centroids.size(), 0) {
        for (std::size_t i = 0; i < order.size(); ++i) rank_[order[i]] = std::uint32_t(i);
        // The faces at the cap in rank order: `order` is the ranks' inverse.
        at_cap_.reserve(order.size());
        for (Index f : order)
            if (candidate[f]) at_cap_.push_back(f), in_[f] = 1;
        cap_live_ = at_cap_.size();
    }

    bool empty() const { return band_.empty() && cap_live_ == 0; }

    /// The uncovered face whose distance is the smallest at or above `target`, or the farthest if none is that
    /// far (the middle of the largest hole left); ties go to the earlier face in the random order.
    Index next(float target) const {
        if (target <= cap_) {
            const auto b = band_.lower_bound({target, 0, 0});
            if (b != band_.end()) return b->face;
            if (cap_live_ > 0) return first_at_cap();
            return std::prev(band_.end())->face;
        }
        return cap_live_ > 0 ? last_at_cap() : std::prev(band_.end())->face;
    }
    bool contains(Index f) const { return in_[f] != 0; }

    /// Up to `count` seeds for one batch: next(target) first, then further faces in the same order (up from
    /// `target`, then down from it), each at least `spacing` scales (straight-line, so at least as far over the
    /// surface) from every seed taken, so that patches of one batch cannot reach each other; at most `scan`
    /// entries are looked at.
    std::vector<Index> batch(float target, std::size_t count, float spacing, std::size_t scan) const {
        std::vector<Index> out;
        if (empty()) return out;
        const auto far_enough = [&](Index f) {
            for (Index g : out)
                if (glm::length(c_[f] - c_[g]) < spacing * 0.5f * (scale_[f] + scale_[g])) return false;
            return true;
        };
        std::size_t looked = 0;
        // Looks at f if the batch is still open; false once it is closed.
        const auto look = [&](Index f) {
            if (out.size() >= count || looked >= scan) return false;
            if (far_enough(f)) out.push_back(f);
            ++looked;
            return true;
        };
        // The order is the band (ascending) then the faces at the cap (by rank); `start` is the first entry at
        // or above `target`: in the band, at the first face at the cap, or past the end (target above the cap).
        const bool start_in_cap = target <= cap_;
        const auto b = target <= cap_ ? band_.lower_bound({target, 0, 0}) : band_.end();
        // Up from start.
        bool open = true;
        if (start_in_cap) {
            for (auto it = b; it != band_.end() && open; ++it) open = look(it->face);
            for (std::size_t i = cap_first_; i < at_cap_.size() && open; ++i)
                if (is_at_cap(at_cap_[i])) open = look(at_cap_[i]);
        }
        // Down from start.
        if (!start_in_cap)
            for (std::size_t i = at_cap_.size(); i-- > cap_first_ && open;)
                if (is_at_cap(at_cap_[i])) open = look(at_cap_[i]);
        for (auto it = b; it != band_.begin() && open;) {
            --it;
            open = look(it->face);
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
        compact();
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
    // Distances only drop, and every one set is below the cap: a face at the cap is one never updated.
    bool is_at_cap(Index f) const { return in_[f] && !(dist_[f] < cap_); }
    Index first_at_cap() const {
        for (std::size_t i = cap_first_;; ++i)
            if (is_at_cap(at_cap_[i])) return at_cap_[i];
    }
    Index last_at_cap() const {
        for (std::size_t i = at_cap_.size(); i-- > 0;)
            if (is_at_cap(at_cap_[i])) return at_cap_[i];
        return invalid_index;  // not reached: called only while cap_live_ > 0
    }
    void remove(Index f) {
        if (!in_[f]) return;
        if (is_at_cap(f)) --cap_live_;
        else band_.erase({dist_[f], rank_[f], f});
        in_[f] = 0;
    }
    void set_dist(Index f, float d) {
        if (in_[f]) {
            if (is_at_cap(f)) --cap_live_;
            else band_.erase({dist_[f], rank_[f], f});
            band_.insert({d, rank_[f], f});
        }
        dist_[f] = d;
    }
    /// Drops the faces that left the cap from the front of its array, and rewrites it when most have left, so
    /// walking it stays linear in what is still there.
    void compact() {
        while (cap_first_ < at_cap_.size() && !is_at_cap(at_cap_[cap_first_])) ++cap_first_;
        if (2 * cap_live_ >= at_cap_.size() - cap_first_) return;
        std::size_t kept = 0;
        for (std::size_t i = cap_first_; i < at_cap_.size(); ++i)
            if (is_at_cap(at_cap_[i])) at_cap_[kept++] = at_cap_[i];
        at_cap_.resize(kept);
        cap_first_ = 0;
    }

    std::span<const Vec3> c_;
    std::span<const float> scale_;
    std::span<const FaceNeighbors> nbr_;
    float cap_;
    std::vector<float> dist_;
    std::vector<std::uint32_t> rank_;
    std::vector<std::uint8_t> in_;
    std::set<Key> band_;         // uncovered faces below the cap, by (distance, rank)
    std::vector<Index> at_cap_;  // uncovered faces at the cap, by rank (and faces that left it, skipped)
    std::size_t cap_first_ = 0;  // at_cap_[0 .. cap_first_) have all left
    std::size_t cap_live_ = 0;   // faces still at the cap
};

}  // namespace zahir::npr::detail
