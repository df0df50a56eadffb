#pragma once
// Duplicate vertices: counting them (exact positions) and, when the user asks, welding them.

#include <cstring>
#include <unordered_map>
#include <vector>

#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::mesh {

/// For each vertex, the first vertex at a bit-identical position (itself when it is the first); -0 equals +0.
inline std::vector<Index> first_at_same_position(std::span<const Vec3> positions) {
    struct Key {
        std::uint32_t bits[3];
        bool operator==(const Key&) const = default;
    };
    struct Hash {
        std::size_t operator()(const Key& k) const noexcept {
            std::uint64_t h = 1469598103934665603ull;
            for (auto b : k.bits) h = (h ^ b) * 1099511628211ull;
            return static_cast<std::size_t>(h);
        }
    };
    std::unordered_map<Key, Index, Hash> first;
    first.reserve(positions.size());
    std::vector<Index> out(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
        Vec3 p = positions[v];
        for (int k = 0; k < 3; ++k)
            if (p[k] == 0.0f) p[k] = 0.0f;
        Key key;
        std::memcpy(key.bits, &p, sizeof key.bits);
        out[v] = first.try_emplace(key, static_cast<Index>(v)).first->second;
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
    std::vector<Index> new_index(first.size(), invalid_index);
    std::vector<Vec3> kept;
    kept.reserve(soup.positions.size());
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
