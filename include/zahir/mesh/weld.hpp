#pragma once
// Duplicate vertices: counting them (exact positions) and, when the user asks, welding them.

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "zahir/core/huge_pages.hpp"
#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::mesh {

namespace detail {

/// A position's bits as a key: -0 reads as +0.
inline std::array<std::uint32_t, 3> position_bits(const Vec3& p) {
    std::array<std::uint32_t, 3> b;
    for (int k = 0; k < 3; ++k) {
        const float x = p[k] == 0.0f ? 0.0f : p[k];
        std::memcpy(&b[static_cast<std::size_t>(k)], &x, 4);
    }
    return b;
}

inline std::uint32_t position_hash(const std::array<std::uint32_t, 3>& key) {
    std::uint64_t h = 1469598103934665603ull;
    for (auto b : key) h = (h ^ b) * 1099511628211ull;
    return static_cast<std::uint32_t>((h ^ (h >> 29)) >> 32);
}

/// Numbers of distinct positions (bit-identical, -0 = +0): an open-addressing table (a power of two of slots, at
/// most half full, doubled when it would be more) of (the position's 32-bit hash, its number) pairs. A slot
/// whose hash differs is passed over without reading that number's position (elsewhere in memory); the slot
/// comes from the hash alone, so doubling needs no position either.
class PositionTable {
public:
    explicit PositionTable(std::size_t expected) {
        std::size_t capacity = 16;
        while (capacity < 2 * expected) capacity *= 2;
        slots_ = huge_vector<std::uint64_t>(capacity, empty);
    }

    /// Where a position's search starts: fetch it early (prefetch) when the position is known ahead of time.
    const std::uint64_t* home(const Vec3& p) const {
        return &slots_[position_hash(position_bits(p)) & (slots_.size() - 1)];
    }

    /// The number of the position equal to p, `position(number)` giving the position of a number found; p is
    /// given the number `next` (returned) when it is new.
    template <class PositionOf>
    Index find_or_insert(const Vec3& p, Index next, PositionOf&& position) {
        const auto key = position_bits(p);
        const std::uint32_t h = position_hash(key);
        const std::size_t mask = slots_.size() - 1;
        for (std::size_t slot = h & mask;; slot = (slot + 1) & mask) {
            const std::uint64_t e = slots_[slot];
            if (e == empty) {
                slots_[slot] = std::uint64_t{h} << 32 | next;
                if (++size_ * 2 > slots_.size()) grow();
                return next;
            }
            const auto number = static_cast<Index>(e);
            if (e >> 32 == h && position_bits(position(number)) == key) return number;
        }
    }

private:
    static constexpr std::uint64_t empty = invalid_index;  // no number is invalid_index

    void grow() {
        std::vector<std::uint64_t> old = std::move(slots_);
        slots_ = huge_vector<std::uint64_t>(2 * old.size(), empty);
        const std::size_t mask = slots_.size() - 1;
        for (const std::uint64_t e : old) {
            if (e == empty) continue;
            std::size_t slot = static_cast<std::size_t>(e >> 32) & mask;
            while (slots_[slot] != empty) slot = (slot + 1) & mask;
            slots_[slot] = e;
        }
    }

    std::vector<std::uint64_t> slots_;
    std::size_t size_ = 0;
};

/// Calls found(v, w) for each vertex v in order, w being the first vertex at v's bit-identical position (v itself
/// when it is the first); -0 equals +0.
template <class Found>
void for_each_first_at_same_position(std::span<const Vec3> positions, Found&& found) {
    // Sized for a quarter of the vertices being distinct (an unwelded file's corners): doubled when more are.
    PositionTable table(positions.size() / 4);
    const auto position = [&](Index w) { return positions[w]; };
    constexpr std::size_t ahead = 8;
    for (std::size_t v = 0; v < positions.size(); ++v) {
        if (v + ahead < positions.size()) __builtin_prefetch(table.home(positions[v + ahead]));
        found(v, table.find_or_insert(positions[v], static_cast<Index>(v), position));
    }
}

}  // namespace detail

/// For each vertex, the first vertex at a bit-identical position (itself when it is the first); -0 equals +0.
inline std::vector<Index> first_at_same_position(std::span<const Vec3> positions) {
    std::vector<Index> out;
    reserve_huge(out, positions.size());
    out.resize(positions.size());
    detail::for_each_first_at_same_position(positions, [&](std::size_t v, Index w) { out[v] = w; });
    return out;
}

/// Number of vertices that repeat the position of an earlier one.
inline std::size_t count_duplicate_vertices(std::span<const Vec3> positions) {
    std::size_t n = 0;
    detail::for_each_first_at_same_position(positions, [&](std::size_t v, Index w) { n += w != v; });
    return n;
}

/// Merges vertices at identical positions into the first one; survivors keep their relative order.
/// Returns how many vertices were removed.
inline std::size_t weld_duplicate_vertices(PolygonSoup& soup) {
    const auto first = first_at_same_position(soup.positions);
    std::vector<Index> new_index = huge_vector<Index>(first.size(), invalid_index);
    std::vector<Vec3> kept;
    reserve_huge(kept, soup.positions.size());
    for (std::size_t v = 0; v < first.size(); ++v) {
        if (first[v] == v) {
            new_index[v] = static_cast<Index>(kept.size());
            kept.push_back(soup.positions[v]);
        }
    }
    const std::size_t removed = soup.positions.size() - kept.size();
    // corner_uv is left alone: per-vertex UVs (PLY, STOFF) are indexed by the old vertex numbers, and the uv
    // pool keeps them, so each corner keeps the coordinates it had.
    for (Index& c : soup.corner_vertex) c = new_index[first[c]];
    soup.positions = std::move(kept);
    return removed;
}

}  // namespace zahir::mesh
