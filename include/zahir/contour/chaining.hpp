#pragma once
// Chaining: one family's crossed faces (contour/face_scan.hpp) walked face to adjacent face across shared
// edges into polylines, the Zahir paper's MeshTraversal through the 1-ring.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/corner_test.hpp"
#include "zahir/contour/face_scan.hpp"
#include "zahir/contour/radix_sort.hpp"
#include "zahir/contour/split_by_test.hpp"
#include "zahir/contour/zero_set_input.hpp"
#include "zahir/core/parallel.hpp"

namespace zahir {

namespace detail {

/// A vertex of a crossed face as the walk reads it: gathered once per family and frame, so the walk reads one
/// compact table instead of scattered per-vertex arrays (position, normal and the curvature terms of vertices
/// a few kilobytes apart in the mesh: a dependent cache miss per step otherwise).
struct ChainVertex {
    Vec3 position{0.0f};
    Vec3 normal{0.0f};
    Index id = 0;
    VertexSample sample;
};

inline constexpr std::uint32_t no_record = 0xffffffffu;

/// A crossed face as the walk reads it: its corners' entries in the vertex table and, across each crossed edge,
/// the record of the neighbour (no_record at a boundary or when the neighbour has no crossing) and the
/// number of that edge in the neighbour (-1 when unpaired).
struct ChainFace {
    std::array<std::uint32_t, 3> slot{};
    std::array<std::uint32_t, 3> next{no_record, no_record, no_record};
    std::array<std::int8_t, 3> entry{-1, -1, -1};
    std::uint8_t mask = 0;
};

/// A crossing on an edge: the edge's ends, lower-numbered vertex first, and the parameter t from it.
struct EdgeCrossing {
    const ChainVertex* a;
    const ChainVertex* b;
    float t;
};

/// The test and n.v at parameter t between two samples. Never inlined: the face filter and the points of the walk
/// must get the same bits (one copy of the arithmetic, contracted into FMAs or not the same way for both).
struct TestSample {
    float test, ndotv;
};
[[gnu::noinline]] inline TestSample interpolate_test(const VertexSample& a, const VertexSample& b, float t) {
    return {a.test + t * (b.test - a.test), a.ndotv + t * (b.ndotv - a.ndotv)};
}

/// Buffers of one family's chaining, reused from frame to frame.
struct ChainScratch {
    std::vector<std::uint64_t> keys, tmp;  // (vertex << 32 | corner), sorted to give each vertex one entry
    std::vector<std::uint64_t> edges;      // (slot pair, corner), sorted to pair the crossed edges (chain_pair_edges)
    std::vector<ChainVertex> vertices;
    std::vector<ChainFace> faces;
    std::vector<std::uint8_t> visited;
    /// Leave out of the pairing and the walk the crossed faces whose two crossings the test drops (the same
    /// trimmed lines, less work); off only to compare against the full chaining (tests, benchmarks).
    bool skip_dropped_faces = true;
    std::size_t skipped = 0;          // faces left out in the last call (both ways, step 2b)
    std::size_t corner_rejected = 0;  // of those, faces rejected by the test at their corners (corners_drop_face)
};

/// Whether a crossing rule gives a finite t for finite values of opposite signs (corners_drop_face's RTSC case).
template <class Z>
inline constexpr bool finite_crossing = std::is_same_v<Z, LinearCrossing> || std::is_same_v<Z, HermiteCrossing>;

/// Step 1 of chain_crossed_faces: a record per crossed face and each distinct vertex once (a radix sort of the
/// corners), the vertices' data not read yet.
inline void chain_records(const ZeroSetInput& in, const CrossedFaces& crossed, ChainScratch& cs) {
    const std::size_t nc = crossed.size();
    auto& verts = cs.vertices;
    auto& faces = cs.faces;
    auto& keys = cs.keys;
    faces.resize(nc);
    keys.resize(3 * nc);
    for (std::size_t r = 0; r < nc; ++r) {
        faces[r] = ChainFace{};
        faces[r].mask = crossed.masks[r];
        for (std::size_t c = 0; c < 3; ++c) keys[3 * r + c] = std::uint64_t{crossed.corners[r][c]} << 32 | (3 * r + c);
    }
    radix_sort_high(keys, cs.tmp, std::max(1, static_cast<int>(std::bit_width(in.positions.size()))));
    verts.clear();
    for (const std::uint64_t k : keys) {
        const auto v = static_cast<Index>(k >> 32);
        const auto corner = static_cast<std::size_t>(k & 0xffffffffu);
        // Made in place: a pushed temporary was built on the stack and copied back over the id just stored.
        if (verts.empty() || verts.back().id != v) verts.emplace_back().id = v;
        faces[corner / 3].slot[corner % 3] = static_cast<std::uint32_t>(verts.size() - 1);
    }
    cs.visited.assign(nc, 0);
}

/// Step 2: positions, normals and samples of vertices [begin, end) of the table, in increasing vertex order
/// (prefetched a few ahead). Each depends on its vertex alone, so blocks may run on any threads.
template <class Sampler>
void chain_samples(const ZeroSetInput& in, const Sampler& sample, ChainScratch& cs, std::size_t begin,
                   std::size_t end) {
    constexpr std::size_t ahead = 32;  // prefetch distance, in vertices
    auto& verts = cs.vertices;
    for (std::size_t i = begin; i < end; ++i) {
        if (i + ahead < end) {
            const Index w = verts[i + ahead].id;
            prefetch(&in.positions[w]);
            prefetch(&in.normals[w]);
            if constexpr (requires { sample.prefetch(w); }) sample.prefetch(w);
        }
        ChainVertex& x = verts[i];
        x.position = in.positions[x.id];
        x.normal = in.normals[x.id];
        x.sample = sample(x.id);
    }
}

/// The crossing on edge e of record r, from the edge's lower-numbered vertex, so the two faces of an edge agree
/// on it bit for bit.
template <ZeroCrossing Z>
EdgeCrossing crossing_on(const ZeroSetInput& in, const Z& crossing, const ChainScratch& cs, std::size_t r, int e) {
    const auto ue = static_cast<std::size_t>(e);
    const ChainVertex* va = &cs.vertices[cs.faces[r].slot[ue]];
    const ChainVertex* vb = &cs.vertices[cs.faces[r].slot[(ue + 1) % 3]];
    if (va->id > vb->id) std::swap(va, vb);
    const float fa = va->sample.value, fb = vb->sample.value;
    float t = 0.0f;
    if constexpr (HermiteZeroCrossing<Z>) {
        const Vec3 edge = vb->position - va->position;
        t = static_cast<float>(
            crossing(fa, fb, glm::dot(in.gradients[va->id], edge), glm::dot(in.gradients[vb->id], edge)));
    } else {
        t = static_cast<float>(crossing(fa, fb));
    }
    return EdgeCrossing{va, vb, std::clamp(t, 0.0f, 1.0f)};
}

/// Step 2b, records [begin, end): the faces the test drops whole, marked done before the pairing and the walk.
/// Such a face adds nothing to the trimmed lines (split_by_test keeps runs of kept points and cuts only between a
/// kept point and a dropped one), so the work after this step is in proportion to the lines that survive the
/// test. First (mark 2) the faces whose test fails at their three corners (corners_drop_face: no crossing
/// computed), then (mark 1) those whose two crossings the test drops, decided from the interpolated test and n.v
/// as split_by_test decides it. Each mark depends on its own record alone, so blocks may run on any threads.
template <ZeroCrossing Z>
void chain_marks(const ZeroSetInput& in, const Z& crossing, ChainScratch& cs, std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
        const ChainFace& f = cs.faces[r];
        const VertexSample* const corner[3] = {&cs.vertices[f.slot[0]].sample, &cs.vertices[f.slot[1]].sample,
                                               &cs.vertices[f.slot[2]].sample};
        if (corners_drop_face(corner, f.mask, in.test_rule, finite_crossing<Z>)) {
            cs.visited[r] = 2;
            continue;
        }
        bool kept = false;
        for (int e = 0; e < 3; ++e)
            if (f.mask >> e & 1) {
                const EdgeCrossing c = crossing_on(in, crossing, cs, r, e);
                const TestSample ts = interpolate_test(c.a->sample, c.b->sample, c.t);
                kept = kept || test_keeps(ts.test, ts.ndotv, in.test_rule);
            }
        cs.visited[r] = !kept;
    }
}

/// Whether chain_marks runs: a test to drop faces by, and the skip on.
inline bool chain_marks_apply(bool has_test, const ChainScratch& cs) { return has_test && cs.skip_dropped_faces; }

/// Step 3 of chain_crossed_faces: across each crossed edge of records [0, nc) not yet visited, the other record
/// that carries the same edge (the same two vertex slots) and the edge's number there, by a radix sort of the
/// crossed edges on their slot pair (no read of the mesh's neighbour table, whose entries for the crossed faces are
/// scattered cache misses). An edge of a manifold mesh has at most two faces, which are then the faces
/// face_neighbors pairs; an edge found on one crossed face only (a boundary, or a neighbour without a crossing or
/// culled) or on more than two is left unpaired. The slot pair takes the high 2 x bit_width(slots) bits of each
/// key and the corner the bits below (at least 32 of them while the pair fits in 32; the earlier key, pair << 32,
/// lost the pair's top bits above 65,536 slots, and two different edges out of one vertex then met under one key).
inline void chain_pair_edges(ChainScratch& cs, std::size_t nc) {
    auto& faces = cs.faces;
    auto& edges = cs.edges;
    const std::size_t nu = cs.vertices.size();
    const int slot_bits = std::max(1, static_cast<int>(std::bit_width(nu)));
    const int pair_bits = 2 * slot_bits;
    const int shift = pair_bits <= 32 ? 32 : 64 - pair_bits;
    const bool fits = shift >= static_cast<int>(std::bit_width(3 * nc));
    edges.clear();
    // Without room for the corner below the pair (the slot pair and 3 x records need more than 64 bits: above
    // about half a million crossed faces), the pair and the corner side by side, sorted together.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> wide;
    for (std::size_t r = 0; r < nc; ++r)
        for (std::size_t e = 0; e < 3; ++e)
            if (!cs.visited[r] && (faces[r].mask >> e & 1)) {
                const std::uint64_t a = faces[r].slot[e], b = faces[r].slot[(e + 1) % 3];
                const std::uint64_t pair = std::min(a, b) << slot_bits | std::max(a, b);
                const auto corner = static_cast<std::uint32_t>(3 * r + e);
                if (fits) edges.push_back(pair << shift | corner);
                else wide.emplace_back(pair, corner);
            }
    if (!fits) {
        std::sort(wide.begin(), wide.end());
        for (const auto& [pair, corner] : wide) edges.push_back(pair);
    } else {
        radix_sort_bits(edges, cs.tmp, shift, pair_bits);
    }
    const auto pair_of = [&](std::size_t i) { return fits ? edges[i] >> shift : edges[i]; };
    const auto corner_of = [&](std::size_t i) {
        return static_cast<std::size_t>(fits ? edges[i] & ((std::uint64_t{1} << shift) - 1) : wide[i].second);
    };
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i + 1;
        while (j < edges.size() && pair_of(j) == pair_of(i)) ++j;
        if (j == i + 2) {
            const std::size_t c0 = corner_of(i), c1 = corner_of(i + 1);
            const std::size_t r0 = c0 / 3, e0 = c0 % 3, r1 = c1 / 3, e1 = c1 % 3;
            if (r0 != r1) {
                faces[r0].next[e0] = static_cast<std::uint32_t>(r1);
                faces[r0].entry[e0] = static_cast<std::int8_t>(e1);
                faces[r1].next[e1] = static_cast<std::uint32_t>(r0);
                faces[r1].entry[e1] = static_cast<std::int8_t>(e0);
            }
        }
        i = j;
    }
}

/// Steps 3 and 4 of chain_crossed_faces, after the records, samples and marks: the pairing across crossed edges,
/// the walk and the split by the test.
template <ZeroCrossing Z>
std::vector<Polyline> chain_walk(const ZeroSetInput& in, const Z& crossing, bool has_test, const CrossedFaces& crossed,
                                 ChainScratch& cs) {
    const std::size_t nc = crossed.size();
    auto& faces = cs.faces;
    auto& visited = cs.visited;
    cs.skipped = 0;
    cs.corner_rejected = 0;
    for (const std::uint8_t v : visited) cs.skipped += v != 0, cs.corner_rejected += v == 2;
    // 3. Across each crossed edge: the other record that carries the same edge (chain_pair_edges).
    chain_pair_edges(cs, nc);

    const auto point_on = [&](std::size_t r, int e) {
        const auto [va, vb, t] = crossing_on(in, crossing, cs, r, e);
        const Index a = va->id, b = vb->id;
        const VertexSample &sa = va->sample, &sb = vb->sample;
        const float fa = sa.value, fb = sb.value;
        const TestSample ts = interpolate_test(sa, sb, t);
        LinePoint p;
        p.edge = {a, b};
        p.t = t;
        p.face = crossed.faces[r];
        p.position = va->position + t * (vb->position - va->position);
        const Vec3 n = va->normal + t * (vb->normal - va->normal);
        const float len = glm::length(n);
        p.normal = len > 0.0f ? n / len : va->normal;
        p.value = fa + t * (fb - fa);
        p.test = has_test ? ts.test : 0.0f;
        p.ndotv = ts.ndotv;
        p.depth = glm::distance(in.eye, p.position);
        return p;
    };
    const auto other_edge = [&](std::size_t r, int e) {
        const std::uint8_t m = faces[r].mask;
        for (int j = 0; j < 3; ++j)
            if (j != e && (m >> j & 1)) return j;
        return -1;
    };
    // Walks out of record `start` through edge `e`, appending crossings until a boundary, a face without a
    // crossing, or `start` again (then the line is closed).
    const auto walk = [&](std::size_t start, int e, std::vector<LinePoint>& out) {
        std::size_t r = start;
        for (;;) {
            out.push_back(point_on(r, e));
            const auto ue = static_cast<std::size_t>(e);
            const std::uint32_t q = faces[r].next[ue];
            if (q == no_record) return false;
            if (q == start) return true;
            if (visited[q]) return false;  // only on inconsistent topology
            const int j = faces[r].entry[ue];
            if (j < 0) return false;
            visited[q] = 1;
            const int next = other_edge(q, j);
            if (next < 0) return false;
            r = q;
            e = next;
        }
    };

    std::vector<Polyline> lines;
    std::vector<LinePoint> backward;
    for (std::size_t k = 0; k < nc; ++k) {
        if (visited[k]) continue;
        visited[k] = 1;
        const int ea = other_edge(k, -1);
        const int eb = other_edge(k, ea);
        Polyline line{in.family, false, {}};
        if (walk(k, eb, line.points)) {
            line.closed = true;
        } else {
            backward.clear();
            walk(k, ea, backward);
            line.points.insert(line.points.begin(), backward.rbegin(), backward.rend());
        }
        if (has_test) detail::split_by_test(std::move(line), lines, in.test_rule);
        else lines.push_back(std::move(line));
    }
    return lines;
}

/// Chains one family's crossed faces (from scan_faces) into polylines, splitting them by the test when there
/// is one. `sample(v)` gives the value, test and n.v at a vertex of a crossed face (read from arrays by the
/// generic path, computed on demand by the frame path), called once per such vertex, in increasing vertex
/// order within each of `threads` blocks (and `sample.prefetch(v)` a few vertices ahead when the sampler has it),
/// from several threads at once when threads > 1; `in` gives the positions and normals (the topology comes with
/// the crossed faces' corners). With a test (and skip_dropped_faces), a face whose test fails at its three corners
/// (corners_drop_face: then the test drops every point the face could give) is left out before any crossing is
/// computed. The crossed faces and their vertices are first gathered into compact records (the vertices by a
/// radix sort of the corners, the neighbours across crossed edges by a radix sort of those edges: no scattered
/// access; the vertices' data read in increasing order with prefetching, so the cache misses overlap), then the
/// walk goes from record to record, face to adjacent face across shared edges. Each crossing is computed from the
/// edge's lower-numbered vertex, so the two faces of an edge agree on it bit for bit. The lines are the same for
/// any thread count (steps 2 and 2b split over blocks whose results depend on their own items alone).
template <ZeroCrossing Z, class Sampler>
std::vector<Polyline> chain_crossed_faces(const ZeroSetInput& in, const Z& crossing, const Sampler& sample,
                                          bool has_test, const CrossedFaces& crossed, ChainScratch& cs,
                                          unsigned threads = 1) {
    chain_records(in, crossed, cs);
    parallel_for(
        cs.vertices.size(), threads,
        [&](std::size_t begin, std::size_t end) { chain_samples(in, sample, cs, begin, end); }, 8192);
    if (chain_marks_apply(has_test, cs))
        parallel_for(
            crossed.size(), threads,
            [&](std::size_t begin, std::size_t end) { chain_marks(in, crossing, cs, begin, end); }, 8192);
    return chain_walk(in, crossing, has_test, crossed, cs);
}

}  // namespace detail

}  // namespace zahir
