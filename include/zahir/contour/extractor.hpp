#pragma once
// ContourExtractor: zero sets of per-vertex functions, found on edges and chained into polylines by walking
// across shared edges to adjacent faces (the Zahir paper's MeshTraversal through the 1-ring).

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/polyline.hpp"
#include "zahir/contour/sign_pass.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/core/parallel.hpp"

namespace zahir {

/// Inputs of one zero-set extraction, as flat arrays (the plain core below is not a template on the surface).
struct ZeroSetInput {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;
    std::span<const Triangle> triangles;
    std::span<const FaceNeighbors> neighbors;
    std::span<const float> values;  // one per vertex
    std::span<const float> tests;   // one per vertex, or empty for no test
    std::span<const float> ndotv;   // one per vertex
    Vec3 eye{0.0f};
    bool cull_back_faces = false;
    LineFamily family = LineFamily::silhouette;
    std::span<const Vec3> gradients;  // of `values`, one per vertex: only for a HermiteZeroCrossing
};

namespace detail {

/// Splits a polyline where the interpolated test goes negative, cutting each run at the zero of the test
/// between its last kept and first dropped point. A closed line with a dropped stretch becomes open runs.
inline void split_by_test(Polyline&& line, std::vector<Polyline>& out) {
    auto& p = line.points;
    const auto kept = [&](std::size_t i) { return p[i].test >= 0.0f; };
    bool all = true, none = true;
    for (std::size_t i = 0; i < p.size(); ++i) (kept(i) ? none : all) = false;
    if (all) {
        out.push_back(std::move(line));
        return;
    }
    if (none) return;
    const bool wrap = line.closed;
    if (wrap) {
        // Start at a kept point that follows a dropped one; the run it starts then begins with the cut
        // between the last point and the first (the closing segment).
        std::size_t start = 0;
        while (!(kept(start) && !kept((start + p.size() - 1) % p.size()))) ++start;
        std::rotate(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(start), p.end());
        line.closed = false;
    }
    const auto cut = [](const LinePoint& a, const LinePoint& b) {
        const float s = a.test / (a.test - b.test);
        LinePoint c = a.test >= 0.0f ? a : b;
        c.position = a.position + s * (b.position - a.position);
        c.normal = glm::normalize(a.normal + s * (b.normal - a.normal));
        c.value = a.value + s * (b.value - a.value);
        c.ndotv = a.ndotv + s * (b.ndotv - a.ndotv);
        c.depth = a.depth + s * (b.depth - a.depth);
        c.test = 0.0f;
        return c;
    };
    Polyline run{line.family, false, {}};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (kept(i)) {
            if (run.points.empty() && i > 0) run.points.push_back(cut(p[i - 1], p[i]));
            if (run.points.empty() && i == 0 && wrap) run.points.push_back(cut(p.back(), p[0]));
            run.points.push_back(p[i]);
        } else if (!run.points.empty()) {
            run.points.push_back(cut(p[i - 1], p[i]));
            if (run.points.size() >= 2) out.push_back(std::move(run));
            run = Polyline{line.family, false, {}};
        }
    }
    if (run.points.size() >= 2) out.push_back(std::move(run));
}

}  // namespace detail

/// Buffers an extraction reuses from frame to frame.
struct ZeroSetScratch {
    std::vector<std::uint8_t> signs;
    std::vector<Index> crossed;
    std::vector<std::uint8_t> visited;
};

/// Where one family reads its sign in the per-vertex byte, and whether it culls back faces.
struct SignSelect {
    std::uint8_t positive = sign_bits::value;
    bool cull_back_faces = false;
};

namespace detail {

/// Bit i: edge (v_i, v_i+1) of the face carries a crossing of the family. A vertex is "positive" when its bit
/// is set (f >= 0), so a face has either no crossed edge or exactly two. Culled (0) when no corner is in front.
inline std::uint8_t face_mask(const std::uint8_t* sign, const Triangle& t, const SignSelect& sel) {
    const std::uint8_t s0 = sign[t[0]], s1 = sign[t[1]], s2 = sign[t[2]];
    const unsigned p0 = s0 & sel.positive, p1 = s1 & sel.positive, p2 = s2 & sel.positive;
    if (p0 == p1 && p1 == p2) return 0;
    if (sel.cull_back_faces && !((s0 | s1 | s2) & sign_bits::front)) return 0;
    return static_cast<std::uint8_t>((p0 != p1) | ((p1 != p2) << 1) | ((p2 != p0) << 2));
}

/// One scan of the triangles for every family at once: crossed[k] lists, in increasing order, the faces that
/// family k's zero set crosses. Split over threads in blocks joined in block order (the same lists for any
/// thread count).
inline void scan_faces(std::span<const Triangle> tri, const std::uint8_t* sign, std::span<const SignSelect> families,
                       std::span<std::vector<Index>* const> crossed, unsigned threads = 0) {
    const std::size_t nf = tri.size(), nk = families.size();
    std::uint8_t any = 0;
    for (const SignSelect& sel : families) any = static_cast<std::uint8_t>(any | sel.positive);
    for (auto* c : crossed) c->clear();
    std::mutex blocks_mutex;
    std::vector<std::pair<std::size_t, std::vector<std::vector<Index>>>> blocks;
    parallel_for(nf, threads, [&](std::size_t begin, std::size_t end) {
        std::vector<std::vector<Index>> local(nk);
        for (auto& l : local) l.reserve((end - begin) / 256 + 16);
        const auto changes = [&](std::size_t f) {
            const Triangle& t = tri[f];
            const unsigned s0 = sign[t[0]], s1 = sign[t[1]], s2 = sign[t[2]];
            return (s0 ^ s1) | (s0 ^ s2);
        };
        const auto test = [&](std::size_t f) {
            for (std::size_t k = 0; k < nk; ++k)
                if (face_mask(sign, tri[f], families[k])) local[k].push_back(static_cast<Index>(f));
        };
        // Four faces per branch: the common case is that no family changes sign on any of them.
        std::size_t f = begin;
        for (; f + 4 <= end; f += 4) {
            if (!((changes(f) | changes(f + 1) | changes(f + 2) | changes(f + 3)) & any)) continue;
            for (std::size_t j = f; j < f + 4; ++j)
                if (changes(j) & any) test(j);
        }
        for (; f < end; ++f)
            if (changes(f) & any) test(f);
        const std::lock_guard<std::mutex> lock(blocks_mutex);
        blocks.emplace_back(begin, std::move(local));
    }, 32768);
    std::sort(blocks.begin(), blocks.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [begin, local] : blocks)
        for (std::size_t k = 0; k < nk; ++k) crossed[k]->insert(crossed[k]->end(), local[k].begin(), local[k].end());
}

/// A family's value, test and n.v at one vertex, as the chaining reads them.
struct VertexSample {
    float value = 0.0f, test = 0.0f, ndotv = 0.0f;
};

/// Chains one family's crossed faces (from scan_faces) into polylines, splitting them by the test when there
/// is one. `sample(v)` gives the value, test and n.v at a vertex of a crossed face (read from arrays by the
/// generic path, computed on demand by the frame path); `in` gives the topology, positions and normals. Each
/// crossing is computed from the edge's lower-numbered vertex, so the two faces of an edge agree on it bit for
/// bit.
template <ZeroCrossing Z, class Sampler>
std::vector<Polyline> chain_crossed_faces(const ZeroSetInput& in, const Z& crossing, const Sampler& sample,
                                          bool has_test, const std::uint8_t* sign, const SignSelect& sel,
                                          const std::vector<Index>& crossed, std::vector<std::uint8_t>& visited_flags) {
    const auto& tri = in.triangles;
    const auto& nb = in.neighbors;
    const auto face_mask = [&](std::size_t f) { return detail::face_mask(sign, tri[f], sel); };
    visited_flags.assign(crossed.size(), 0);
    // Crossed faces are listed in increasing order: a visited flag is a binary search away.
    const auto visited = [&](std::size_t f) -> std::uint8_t& {
        const auto it = std::lower_bound(crossed.begin(), crossed.end(), static_cast<Index>(f));
        return visited_flags[static_cast<std::size_t>(it - crossed.begin())];
    };

    const auto point_on = [&](std::size_t f, int e) {
        Index a = tri[f][e], b = tri[f][(e + 1) % 3];
        if (a > b) std::swap(a, b);
        const VertexSample sa = sample(a), sb = sample(b);
        const float fa = sa.value, fb = sb.value;
        float t = 0.0f;
        if constexpr (HermiteZeroCrossing<Z>) {
            const Vec3 edge = in.positions[b] - in.positions[a];
            t = static_cast<float>(crossing(fa, fb, glm::dot(in.gradients[a], edge), glm::dot(in.gradients[b], edge)));
        } else {
            t = static_cast<float>(crossing(fa, fb));
        }
        t = std::clamp(t, 0.0f, 1.0f);
        LinePoint p;
        p.edge = {a, b};
        p.t = t;
        p.face = static_cast<Index>(f);
        p.position = in.positions[a] + t * (in.positions[b] - in.positions[a]);
        const Vec3 n = in.normals[a] + t * (in.normals[b] - in.normals[a]);
        const float len = glm::length(n);
        p.normal = len > 0.0f ? n / len : in.normals[a];
        p.value = fa + t * (fb - fa);
        p.test = has_test ? sa.test + t * (sb.test - sa.test) : 0.0f;
        p.ndotv = sa.ndotv + t * (sb.ndotv - sa.ndotv);
        p.depth = glm::distance(in.eye, p.position);
        return p;
    };
    // The edge of face g that is edge e of face f (same two vertices), or -1.
    const auto entry_edge = [&](std::size_t f, int e, std::size_t g) {
        const Index a = tri[f][e], b = tri[f][(e + 1) % 3];
        for (int j = 0; j < 3; ++j) {
            const Index c = tri[g][j], d = tri[g][(j + 1) % 3];
            if ((c == b && d == a) || (c == a && d == b)) return j;
        }
        return -1;
    };
    const auto other_edge = [&](std::size_t f, int e) {
        const std::uint8_t m = face_mask(f);
        for (int j = 0; j < 3; ++j)
            if (j != e && (m >> j & 1)) return j;
        return -1;
    };
    // Walks out of `start` through edge `e`, appending crossings until a boundary, a face without a crossing,
    // or `start` again (then the line is closed).
    const auto walk = [&](std::size_t start, int e, std::vector<LinePoint>& out) {
        std::size_t f = start;
        for (;;) {
            out.push_back(point_on(f, e));
            const Index g = nb[f][e];
            if (g == invalid_index) return false;
            const std::uint8_t mg = face_mask(g);
            if (!mg) return false;
            if (g == start) return true;
            if (visited(g)) return false;  // only on inconsistent topology
            const int j = entry_edge(f, e, g);
            if (j < 0 || !(mg >> j & 1)) return false;
            visited(g) = 1;
            const int next = other_edge(g, j);
            if (next < 0) return false;
            f = g;
            e = next;
        }
    };

    std::vector<Polyline> lines;
    std::vector<LinePoint> backward;
    for (std::size_t k = 0; k < crossed.size(); ++k) {
        if (visited_flags[k]) continue;
        visited_flags[k] = 1;
        const std::size_t f = crossed[k];
        const int ea = other_edge(f, -1);
        const int eb = other_edge(f, ea);
        Polyline line{in.family, false, {}};
        if (walk(f, eb, line.points)) {
            line.closed = true;
        } else {
            backward.clear();
            walk(f, ea, backward);
            line.points.insert(line.points.begin(), backward.rbegin(), backward.rend());
        }
        if (has_test) detail::split_by_test(std::move(line), lines);
        else lines.push_back(std::move(line));
    }
    return lines;
}

}  // namespace detail

/// The plain core: the zero set of `in.values` (every vertex's value given), found on edges and chained face
/// to face. The frame extractor (contour/frame.hpp) shares its face scan and chaining but computes only signs
/// for every vertex.
template <ZeroCrossing Z>
std::vector<Polyline> extract_zero_set(const ZeroSetInput& in, const Z& crossing, ZeroSetScratch& scratch) {
    auto& signs = scratch.signs;
    // The sign bytes make the face scan read a quarter of what the values would take.
    signs.resize(in.values.size());
    const bool cull = in.cull_back_faces;
    parallel_for(in.values.size(), 0, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v)
            signs[v] = static_cast<std::uint8_t>((in.values[v] >= 0.0f ? sign_bits::value : 0) |
                                                 (cull && in.ndotv[v] > 0.0f ? sign_bits::front : 0));
    }, 32768);
    const SignSelect sel{sign_bits::value, cull};
    std::vector<Index>* crossed[1] = {&scratch.crossed};
    detail::scan_faces(in.triangles, signs.data(), std::span<const SignSelect>(&sel, 1), crossed);
    const bool has_test = !in.tests.empty();
    const auto sample = [&](Index v) {
        return detail::VertexSample{in.values[v], has_test ? in.tests[v] : 0.0f, in.ndotv[v]};
    };
    return detail::chain_crossed_faces(in, crossing, sample, has_test, signs.data(), sel, scratch.crossed,
                                       scratch.visited);
}

// ---------------------------------------------------------------------------------------------------------------
// The frame path: every family of a frame from one sign pass and one face scan, with n.v, kr and D_w kr
// computed only at the vertices of crossed faces (a few thousand of a million). Same lines as extract_zero_set
// given the full view terms: the sign bytes are the values' signs (sign_pass.hpp), the per-vertex values are the
// same expressions (SignPassFunction), and the face scan and chaining are the same code.

/// The families the frame path draws: those whose value and test are per-vertex expressions of n.v, kr and
/// D_w kr (contour/functions.hpp's SignPassFunction).
using FrameFamily = std::variant<Silhouette, LocallyVisibleSilhouette, SuggestiveContour, SuggestiveHighlight>;

template <class F>
inline constexpr bool is_frame_family = false;
template <>
inline constexpr bool is_frame_family<Silhouette> = true;
template <>
inline constexpr bool is_frame_family<LocallyVisibleSilhouette> = true;
template <>
inline constexpr bool is_frame_family<SuggestiveContour> = true;
template <>
inline constexpr bool is_frame_family<SuggestiveHighlight> = true;

/// Buffers the frame path reuses from frame to frame.
struct FrameScratch {
    std::vector<std::uint8_t> signs;
    std::vector<std::vector<Index>> crossed;
    std::vector<std::uint8_t> visited;
};

namespace detail {

inline bool frame_needs_curvature(std::span<const FrameFamily> families) {
    bool any = false;
    for (const auto& f : families) any |= std::visit([](const auto& g) { return needs_curvature<std::decay_t<decltype(g)>>; }, f);
    return any;
}

/// The frame path for `families` (one list of polylines per family, in order). `with_curvature` makes n.v that
/// of the curvature view terms (surface.view_terms(eye)) even when no family needs kr, for callers that mix
/// these lines with families computed from those terms.
template <TopologicalSurface S, ZeroCrossing Z>
    requires(!HermiteZeroCrossing<Z>)
void extract_frame(const S& surface, const LineView& view, std::span<const FrameFamily> families, const Z& crossing,
                   FrameScratch& scratch, std::vector<std::vector<Polyline>>& out, bool with_curvature = false,
                   unsigned threads = 0) {
    const std::span<const Vec3> positions = surface.positions(), normals = surface.normals();
    const std::size_t nv = positions.size(), nk = families.size();
    out.assign(nk, {});
    if (nk == 0) return;
    SignPassInput in{positions, normals, nullptr, nullptr, view.eye};
    if (with_curvature || frame_needs_curvature(families)) {
        // A surface that caches its curvature (SurfaceBase; contour/ridges.hpp's CurvedSurface).
        if constexpr (requires {
                          { surface.curvature() } -> std::convertible_to<const PrincipalCurvatures&>;
                          { surface.curvature_derivatives() } -> std::convertible_to<const CurvatureDerivatives&>;
                      }) {
            in.curvature = &surface.curvature();
            in.derivatives = &surface.curvature_derivatives();
        } else {
            throw std::invalid_argument("zahir: this line family needs curvature, which this surface type does not "
                                        "provide (curvature() and curvature_derivatives())");
        }
    }
    // 1. One byte of signs per vertex.
    scratch.signs.resize(nv);
    sign_pass(in, scratch.signs, threads);
    // 2. One scan of the triangles for every family.
    std::vector<SignSelect> sel(nk);
    for (std::size_t k = 0; k < nk; ++k)
        sel[k] = std::visit([](const auto& g) {
            using F = std::decay_t<decltype(g)>;
            return SignSelect{F::sign_source == SignSource::ndotv ? sign_bits::ndotv_nonnegative
                                                                  : sign_bits::kr_sin2_nonnegative,
                              F::cull_back_faces};
        }, families[k]);
    scratch.crossed.resize(nk);
    std::vector<std::vector<Index>*> crossed(nk);
    for (std::size_t k = 0; k < nk; ++k) crossed[k] = &scratch.crossed[k];
    scan_faces(surface.triangles(), scratch.signs.data(), sel, crossed, threads);
    // 3. Chaining, family by family, as extract_zero_set does, with each family's value, test and n.v computed
    // at the vertices of crossed faces only, when the chaining reaches them (a vertex is shared by a few
    // crossings; recomputing is cheaper than storing per vertex and reading back scattered entries).
    const std::span<const Triangle> tri = surface.triangles();
    for (std::size_t k = 0; k < nk; ++k) {
        std::visit([&](const auto& g) {
            using F = std::decay_t<decltype(g)>;
            const auto sample = [&](Index v) {
                VertexViewTerms t;
                if constexpr (needs_curvature<F>) {
                    t = vertex_view_terms(v, positions, normals, *in.curvature, *in.derivatives, view.eye);
                } else {
                    t.ndotv = in.curvature ? glm::dot(normals[v], unit_view(positions[v], normals[v], view.eye))
                                           : vertex_ndotv(positions[v], normals[v], view.eye);
                }
                VertexSample out_v{g.value_at(t), 0.0f, t.ndotv};
                if constexpr (FilteredSignPassFunction<F>) out_v.test = g.test_at(t);
                return out_v;
            };
            const ZeroSetInput zin{positions, normals, tri,      surface.face_neighbors(), {}, {}, {},
                                   view.eye,  F::cull_back_faces, F::family, {}};
            out[k] = chain_crossed_faces(zin, crossing, sample, FilteredSignPassFunction<F>, scratch.signs.data(),
                                         sel[k], scratch.crossed[k], scratch.visited);
        }, families[k]);
    }
}

}  // namespace detail

/// Extracts several families of one view together: silhouettes, locally visible silhouettes, suggestive
/// contours and highlights (FrameFamily), from one sign pass over the vertices (n.v and kr signs from position,
/// normal, d1, k1, k2) and one scan of the triangles, with the view terms computed only where lines are. The
/// lines are those ContourExtractor gives each family from the full view terms (surface.view_terms(eye) when a
/// family needs curvature, compute_view_terms(surface, view) otherwise), without visibility: apply a policy
/// to each list. Not shared between threads (it keeps scratch).
template <ZeroCrossing Crossing = LinearCrossing>
    requires(!HermiteZeroCrossing<Crossing>)
class FrameExtractor {
public:
    explicit FrameExtractor(std::vector<FrameFamily> families, Crossing crossing = {})
        : families_(std::move(families)), crossing_(std::move(crossing)) {}

    /// n.v from the curvature view terms even without a curvature family (to match lines of other families
    /// extracted from surface.view_terms(eye)).
    FrameExtractor& with_curvature_terms(bool on = true) {
        with_curvature_ = on;
        return *this;
    }
    /// Threads for the sign pass and the face scan (0: default_threads()).
    FrameExtractor& threads(unsigned n) {
        threads_ = n;
        return *this;
    }

    /// One list of polylines per family, in the order of `families()`.
    template <TopologicalSurface S>
    std::vector<std::vector<Polyline>> extract(const S& surface, const LineView& view) const {
        std::vector<std::vector<Polyline>> out;
        extract(surface, view, out);
        return out;
    }
    template <TopologicalSurface S>
    void extract(const S& surface, const LineView& view, std::vector<std::vector<Polyline>>& out) const {
        detail::extract_frame(surface, view, families_, crossing_, scratch_, out, with_curvature_, threads_);
    }

    const std::vector<FrameFamily>& families() const { return families_; }

private:
    std::vector<FrameFamily> families_;
    [[no_unique_address]] Crossing crossing_;
    bool with_curvature_ = false;
    unsigned threads_ = 0;
    mutable FrameScratch scratch_;
};

namespace detail {

/// Per-vertex gradients of a piecewise-linear function: the area-weighted mean of the gradients of the faces
/// around each vertex (exact for a linear function). Feeds Hermite crossings.
inline void vertex_gradients(std::span<const Vec3> p, std::span<const Triangle> tri, std::span<const float> f,
                             std::vector<Vec3>& out) {
    out.assign(p.size(), Vec3(0.0f));
    std::vector<float> area(p.size(), 0.0f);
    for (const Triangle& t : tri) {
        const Vec3 n = glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
        const float a2 = glm::length(n);  // twice the area
        if (!(a2 > 0.0f)) continue;
        const Vec3 un = n / a2;
        // grad f = sum_i f_i (n x e_i) / 2A, e_i the edge opposite corner i, counter-clockwise; times A.
        Vec3 g(0.0f);
        for (int c = 0; c < 3; ++c) g += f[t[c]] * glm::cross(un, p[t[(c + 2) % 3]] - p[t[(c + 1) % 3]]);
        for (int c = 0; c < 3; ++c) out[t[c]] += 0.5f * g, area[t[c]] += 0.5f * a2;
    }
    for (std::size_t v = 0; v < p.size(); ++v)
        if (area[v] > 0.0f) out[v] /= area[v];
}

}  // namespace detail

/// Visibility policies mark each point's `visible` (and `invisibility`); see contour/visibility.hpp.
template <class V, class S>
concept VisibilityPolicy = requires(const V& vis, const S& s, const LineView& view, std::vector<Polyline>& lines) {
    vis.apply(s, view, lines);
};

/// Every point visible: the lines as the mesh has them, occluded or not.
struct NoVisibility {
    template <class S>
    void apply(const S&, const LineView&, std::vector<Polyline>&) const {}
};

/// Extracts one family: `Function` says what (silhouette, suggestive...), `Crossing` where on an edge,
/// `Visibility` what can be seen. Several extractors share one ViewTerms per view.
template <class Function, ZeroCrossing Crossing = LinearCrossing, class Visibility = NoVisibility>
class ContourExtractor {
public:
    explicit ContourExtractor(Function function = {}, Crossing crossing = {}, Visibility visibility = {})
        : function_(std::move(function)), crossing_(std::move(crossing)), visibility_(std::move(visibility)) {}

    template <TopologicalSurface S>
        requires(ContourFunction<Function, S> || SegmentFamily<Function, S>) && VisibilityPolicy<Visibility, S>
    std::vector<Polyline> extract(const S& surface, const LineView& view, const ViewTerms& terms) const {
        std::vector<Polyline> lines;
        if constexpr (SegmentFamily<Function, S>) lines = function_.lines(surface, terms);
        else lines = zero_set(surface, view, terms);
        visibility_.apply(surface, view, lines);
        return lines;
    }

    /// Without view terms: the frame path (n.v, kr and D_w kr only where the lines are; see FrameExtractor) for
    /// the families it knows with a linear crossing, else the full view terms (with curvature when the family
    /// needs it). Extract several families of one view with one FrameExtractor, or from one ViewTerms.
    template <TopologicalSurface S>
        requires(ContourFunction<Function, S> || SegmentFamily<Function, S>) && VisibilityPolicy<Visibility, S>
    std::vector<Polyline> extract(const S& surface, const LineView& view) const {
        if constexpr (is_frame_family<Function> && !HermiteZeroCrossing<Crossing>) {
            const FrameFamily family = function_;
            detail::extract_frame(surface, view, std::span<const FrameFamily>(&family, 1), crossing_, frame_scratch_,
                                  frame_out_);
            std::vector<Polyline> lines = std::move(frame_out_[0]);
            visibility_.apply(surface, view, lines);
            return lines;
        } else if constexpr (needs_curvature<Function> && requires { surface.view_terms(view.eye); }) {
            return extract(surface, view, surface.view_terms(view.eye));
        } else {
            return extract(surface, view, compute_view_terms(surface, view));
        }
    }

    const Function& function() const { return function_; }

private:
    template <TopologicalSurface S>
    std::vector<Polyline> zero_set(const S& surface, const LineView& view, const ViewTerms& terms) const {
        const std::size_t nv = surface.positions().size();
        values_.resize(nv);
        function_.values(surface, terms, std::span<float>(values_));
        ZeroSetInput in{surface.positions(), surface.normals(), surface.triangles(), surface.face_neighbors(),
                        values_,             {},                terms.ndotv,          view.eye,
                        Function::cull_back_faces, Function::family, {}};
        if constexpr (FilteredContourFunction<Function, S>) {
            tests_.resize(nv);
            function_.tests(surface, terms, std::span<float>(tests_));
            in.tests = tests_;
        }
        if constexpr (HermiteZeroCrossing<Crossing>) {
            detail::vertex_gradients(surface.positions(), surface.triangles(), values_, gradients_);
            in.gradients = gradients_;
        }
        return extract_zero_set(in, crossing_, scratch_);
    }

    [[no_unique_address]] Function function_;
    [[no_unique_address]] Crossing crossing_;
    [[no_unique_address]] Visibility visibility_;
    // Scratch reused between frames (an extractor is not shared between threads).
    mutable std::vector<float> values_, tests_;
    mutable std::vector<Vec3> gradients_;
    mutable ZeroSetScratch scratch_;
    mutable FrameScratch frame_scratch_;
    mutable std::vector<std::vector<Polyline>> frame_out_;
};

}  // namespace zahir
