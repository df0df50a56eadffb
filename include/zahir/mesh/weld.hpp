#pragma once
// Duplicate vertices: counting them (exact positions) and, when the user asks, welding them.

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "zahir/core/huge_pages.hpp"
#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::mesh {

/// For each vertex, the first vertex at a bit-identical position (itself when it is the first); -0 equals +0.
/// An open-addressing table of vertex numbers (a power of two, at most half full) keyed by the position's bits.
inline std::vector<Index> first_at_same_position(std::span<const Vec3> positions) {
    const auto bits = [&](std::size_t v) {
        std::array<std::uint32_t, 3> b;
        for (int k = 0; k < 3; ++k) {
            const float x = positions[v][k] == 0.0f ? 0.0f : positions[v][k];
            std::memcpy(&b[static_cast<std::size_t>(k)], &x, 4);
        }
        return b;
    };
    std::size_t capacity = 16;
    while (capacity < 2 * positions.size()) capacity *= 2;
    std::vector<Index> table, out;
    reserve_huge(table, capacity);
    table.assign(capacity, invalid_index);
    reserve_huge(out, positions.size());
    out.resize(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
        const auto key = bits(v);
        std::uint64_t h = 1469598103934665603ull;
        for (auto b : key) h = (h ^ b) * 1099511628211ull;
        std::size_t slot = static_cast<std::size_t>(h ^ (h >> 29)) & (capacity - 1);
        while (true) {
            const Index w = table[slot];
            if (w == invalid_index) {
                table[slot] = out[v] = static_cast<Index>(v);
                break;
            }
            if (bits(w) == key) {
                out[v] = w;
                break;
            }
            slot = (slot + 1) & (capacity - 1);
        }
    }
    return out;
}

/// Number of vertices that repeat the position of an earlier one.
inline std::size_t count_duplicate_vertices(std::span<const Vec3> positions) {
    const auto first = first_at_same_position(positions);
    std::size_t n = 0;
    for (std::size_t v = 0; v < first.size(); ++v) n += first[v] != v;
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
