#pragma once
// The frame path: every family of a frame from one sign pass and one face scan, with n.v, kr and D_w kr
// computed only at the vertices of crossed faces (a few thousand of a million). Same lines as extract_zero_set
// given the full view terms: the sign bytes are the values' signs (sign_pass.hpp), the per-vertex values are the
// same expressions (SignPassFunction), and the face scan and chaining are the same code.

#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/chaining.hpp"
#include "zahir/contour/face_scan.hpp"
#include "zahir/contour/family_checks.hpp"
#include "zahir/contour/functions.hpp"
#include "zahir/contour/sign_pass.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/core/parallel.hpp"

namespace zahir {

/// The built-in families of the frame path, its default family set. Any FrameFunction (contour/functions.hpp)
/// enters the frame path the same way: FrameExtractor<LinearCrossing, std::variant<Silhouette, YourFamily>>, or
/// FrameExtractor<LinearCrossing, YourFamily> for one type.
using FrameFamily = std::variant<Silhouette, LocallyVisibleSilhouette, SuggestiveContour, SuggestiveHighlight>;

/// Buffers the frame path reuses from frame to frame.
struct FrameScratch {
    std::vector<std::uint8_t> signs;
    std::vector<detail::CrossedFaces> crossed;
    std::vector<detail::ChainScratch> chains;  // one per family
    bool skip_dropped_faces = true;            // see ChainScratch
    std::vector<std::size_t> skipped;          // per family: crossed faces its test dropped whole, last frame
    std::vector<std::size_t> corner_rejected;  // of those, per family: the faces rejected at their corners
};

namespace detail {

/// fn(family) for one element of a family set: the alternative a std::variant holds, or the family itself.
template <class E, class Fn>
decltype(auto) visit_family(const E& e, Fn&& fn) {
    if constexpr (is_variant<E>) return std::visit(std::forward<Fn>(fn), e);
    else return std::forward<Fn>(fn)(e);
}

/// The family type of visit_family's argument.
template <class G>
using family_of = std::remove_cvref_t<G>;

template <class Range>
bool frame_needs_curvature(const Range& families) {
    bool any = false;
    for (const auto& f : families)
        any |= visit_family(f, [](const auto& g) { return needs_curvature<family_of<decltype(g)>>; });
    return any;
}

/// What the sign pass of a frame reads: curvature when a family needs it or `with_curvature`.
template <TopologicalSurface S, class Range>
SignPassInput frame_sign_input(const S& surface, const LineView& view, const Range& families, bool with_curvature) {
    SignPassInput in{surface.positions(), surface.normals(), nullptr, nullptr, view.eye};
    if (with_curvature || frame_needs_curvature(families)) {
        // A surface that caches its curvature (SurfaceBase; contour/ridges.hpp's CurvedSurface).
        if constexpr (requires {
                          { surface.curvature() } -> std::convertible_to<const PrincipalCurvatures&>;
                          { surface.curvature_derivatives() } -> std::convertible_to<const CurvatureDerivatives&>;
                      }) {
            in.curvature = &surface.curvature();
            in.derivatives = &surface.curvature_derivatives();
        } else {
            throw std::invalid_argument(
                "zahir: this line family needs curvature, which this surface type does not "
                "provide (curvature() and curvature_derivatives())");
        }
    }
    // A surface that keeps a compact copy of these inputs while it stays still (SurfaceBase): the same signs.
    if constexpr (requires {
                      { surface.still_view_geometry(true) } -> std::convertible_to<const CompactViewGeometry*>;
                  })
        in.compact = surface.still_view_geometry(in.curvature != nullptr);
    return in;
}

/// Where each family reads its sign in the sign byte, and whether it culls back faces: the sign pass's n.v or kr
/// bit, or for a family with SignSource::value one of the bits above them (sign_bits::first_value on), in order.
template <class Range>
std::vector<SignSelect> frame_selects(const Range& families) {
    std::vector<SignSelect> sel;
    unsigned value_families = 0;
    for (const auto& f : families)
        sel.push_back(visit_family(f, [&](const auto& g) {
            using F = family_of<decltype(g)>;
            std::uint8_t bit = sign_bits::ndotv_nonnegative;
            if constexpr (F::sign_source == SignSource::kr_sin2) bit = sign_bits::kr_sin2_nonnegative;
            if constexpr (F::sign_source == SignSource::value) {
                if (value_families == sign_bits::value_bit_count)
                    throw std::invalid_argument("zahir: FrameExtractor: more than " +
                                                std::to_string(sign_bits::value_bit_count) +
                                                " families with SignSource::value in one frame (the sign byte has room "
                                                "for that many; extract the others with a second FrameExtractor)");
                bit = static_cast<std::uint8_t>(sign_bits::first_value << value_families++);
            }
            return SignSelect{bit, F::cull_back_faces};
        }));
    return sel;
}

/// The view terms the frame path gives family F at vertex v (what compute_view_terms would store for it, or n.v
/// alone for a family without curvature): one function for the sign bits of SignSource::value and the samples of
/// the chaining, so the two agree in sign.
template <class F>
[[gnu::always_inline]] inline VertexViewTerms frame_vertex_terms(const SignPassInput& in, std::size_t v) {
    VertexViewTerms t;
    if constexpr (needs_curvature<F>) {
        t = vertex_view_terms(v, in.positions, in.normals, *in.curvature, *in.derivatives, in.eye);
    } else {
        t.ndotv = in.curvature ? glm::dot(in.normals[v], unit_view(in.positions[v], in.normals[v], in.eye))
                               : vertex_ndotv(in.positions[v], in.normals[v], in.eye);
    }
    return t;
}

/// Bit `bit` of signs[v] set where family.value_at >= 0, for v in [begin, end). Never inlined, its arguments by
/// value: the loop keeps the inputs' pointers, the eye and the family in registers (inlined into the pass's lambda,
/// GCC 12 read them from memory after every byte stored, as the byte stores may alias them: 1.5x the time).
template <class F>
[[gnu::noinline]] void frame_value_block(const F family, const SignPassInput in, std::uint8_t* signs,
                                         const std::uint8_t bit, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
        const bool positive = family.value_at(frame_vertex_terms<F>(in, v)) >= 0.0f;
        signs[v] = static_cast<std::uint8_t>(signs[v] | (positive ? bit : 0));
    }
}

/// The sign bits of the families with SignSource::value (bit sel[k].positive: value_at >= 0), added to `signs`.
template <class Range>
void frame_value_signs(const Range& families, std::span<const SignSelect> sel, const SignPassInput& in,
                       std::uint8_t* signs, unsigned threads) {
    std::size_t k = 0;
    for (const auto& f : families) {
        visit_family(f, [&](const auto& g) {
            using F = family_of<decltype(g)>;
            if constexpr (F::sign_source == SignSource::value) {
                const std::uint8_t bit = sel[k].positive;
                parallel_for(
                    in.positions.size(), threads,
                    [&](std::size_t begin, std::size_t end) { frame_value_block<F>(g, in, signs, bit, begin, end); },
                    16384);
            }
        });
        ++k;
    }
}

/// Steps 1 and 2 of the frame path: the sign bytes (scratch.signs) and every family's crossed faces
/// (scratch.crossed). `families` (those `sel` was made from) gives the bits of those with SignSource::value; it
/// may be left out when none has that source.
template <TopologicalSurface S, class Range = std::span<const FrameFamily>>
void frame_signs_and_faces(const S& surface, const SignPassInput& in, std::span<const SignSelect> sel,
                           FrameScratch& scratch, unsigned threads, const Range& families = {}) {
    const std::size_t nk = sel.size();
    if (std::size(families) != nk)
        for (const SignSelect& s : sel)
            if (s.positive >= sign_bits::first_value)
                throw std::logic_error(
                    "zahir: frame_signs_and_faces: a family with SignSource::value needs the "
                    "families, not only their selects");
    scratch.signs.resize(in.positions.size() + sign_padding);
    sign_pass(in, std::span(scratch.signs).first(in.positions.size()), threads);
    frame_value_signs(families, sel, in, scratch.signs.data(), threads);
    scratch.crossed.resize(nk);
    std::vector<CrossedFaces*> crossed(nk);
    for (std::size_t k = 0; k < nk; ++k) crossed[k] = &scratch.crossed[k];
    scan_faces(surface.triangles(), scratch.signs.data(), sel, crossed, threads);
}

/// A frame family's value, test and n.v at a vertex, from frame_vertex_terms.
template <class F>
struct FrameSampler {
    const F& family;
    const SignPassInput& in;

    VertexSample operator()(Index v) const {
        const VertexViewTerms t = frame_vertex_terms<F>(in, v);
        VertexSample out{family.value_at(t), 0.0f, t.ndotv};
        if constexpr (FilteredSignPassFunction<F>) out.test = family.test_at(t);
        return out;
    }
    /// The curvature data operator() will read at v (positions and normals are the chaining's).
    void prefetch(Index v) const {
        if constexpr (needs_curvature<F>) {
            detail::prefetch(&in.curvature->d1[v]);
            detail::prefetch(&in.curvature->d2[v]);
            detail::prefetch(&in.curvature->k1[v]);
            detail::prefetch(&in.curvature->k2[v]);
            detail::prefetch(&in.derivatives->c[v]);
        }
    }
};

/// Calls body(k, begin, end) on pieces [begin, end) of items [0, counts[k]) of every k, split over `threads` in
/// blocks of about equal cost, an item of k costing weights[k] (0: k left out). Which block runs an item depends on
/// the counts and weights alone, and each item's result on the item alone: the same results for any thread count.
template <class Body>
void weighted_for(std::span<const std::size_t> counts, std::span<const std::size_t> weights, unsigned threads,
                  std::size_t serial_below, Body&& body) {
    std::vector<std::size_t> offset(counts.size() + 1, 0);
    for (std::size_t k = 0; k < counts.size(); ++k) offset[k + 1] = offset[k] + counts[k] * weights[k];
    parallel_for(
        offset.back(), threads,
        [&](std::size_t vb, std::size_t ve) {
            for (std::size_t k = 0; k < counts.size(); ++k) {
                if (weights[k] == 0 || ve <= offset[k] || vb >= offset[k + 1]) continue;
                // Item i of k is at offset[k] + i weights[k]: it belongs to the block that holds that point.
                const auto first = [&](std::size_t v) {
                    return v <= offset[k] ? 0 : std::min(counts[k], (v - offset[k] + weights[k] - 1) / weights[k]);
                };
                const std::size_t begin = first(vb), end = first(ve);
                if (begin < end) body(k, begin, end);
            }
        },
        serial_below);
}

/// Step 3 of the frame path: each family's crossed faces chained (chain_crossed_faces' steps), with its value,
/// test and n.v computed at the vertices of its crossed faces only. With threads > 1, the records and the walk
/// run family by family on several threads, and the samples (the costly step: a family with curvature computes
/// kr and D_w kr there) and the marks of faces the test drops are split over all families' vertices and faces at
/// once, in blocks of equal cost: the lines are the same for any thread count.
template <TopologicalSurface S, ZeroCrossing Z, class Range>
requires(!HermiteZeroCrossing<Z>) void frame_chain(const S& surface, const LineView& view, const Range& families,
                                                   const Z& crossing, const SignPassInput& in, FrameScratch& scratch,
                                                   std::vector<std::vector<Polyline>>& out, unsigned threads) {
    const std::size_t nk = std::size(families);
    const std::span<const Vec3> positions = in.positions, normals = in.normals;
    const std::span<const Triangle> tri = surface.triangles();
    out.resize(nk);
    scratch.skipped.assign(nk, 0);
    scratch.corner_rejected.assign(nk, 0);
    if (scratch.chains.size() < nk) scratch.chains.resize(nk);
    std::vector<ZeroSetInput> zin(nk);
    std::vector<std::size_t> vertices(nk), faces(nk), sample_cost(nk), mark_cost(nk);
    for (std::size_t k = 0; k < nk; ++k) {
        visit_family(families[k], [&](const auto& g) {
            using F = family_of<decltype(g)>;
            zin[k] = ZeroSetInput{positions,          normals,   tri, surface.face_neighbors(), {}, {}, {}, view.eye,
                                  F::cull_back_faces, F::family, {},  test_rule_of(g)};
            sample_cost[k] = needs_curvature<F> ? 4 : 1;  // kr and D_w kr against n.v alone
            mark_cost[k] = FilteredSignPassFunction<F> ? 1 : 0;
        });
        scratch.chains[k].skip_dropped_faces = scratch.skip_dropped_faces;
        if (!chain_marks_apply(mark_cost[k] != 0, scratch.chains[k])) mark_cost[k] = 0;
    }
    // 1. Records and vertex tables, family by family.
    parallel_for(
        nk, threads,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) {
                chain_records(zin[k], scratch.crossed[k], scratch.chains[k]);
                vertices[k] = scratch.chains[k].vertices.size();
                faces[k] = scratch.crossed[k].size();
            }
        },
        2);
    // 2. Samples, over every family's vertices at once.
    weighted_for(vertices, sample_cost, threads, 16384, [&](std::size_t k, std::size_t begin, std::size_t end) {
        visit_family(families[k], [&](const auto& g) {
            const FrameSampler<family_of<decltype(g)>> sample{g, in};
            chain_samples(zin[k], sample, scratch.chains[k], begin, end);
        });
    });
    // 2b. Marks of the faces each test drops, over every tested family's faces at once.
    weighted_for(faces, mark_cost, threads, 4096, [&](std::size_t k, std::size_t begin, std::size_t end) {
        chain_marks(zin[k], crossing, scratch.chains[k], begin, end);
    });
    // 3. Pairing, walk and split, family by family.
    parallel_for(
        nk, threads,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) {
                visit_family(families[k], [&](const auto& g) {
                    using F = family_of<decltype(g)>;
                    out[k] = chain_walk(zin[k], crossing, FilteredSignPassFunction<F>, scratch.crossed[k],
                                        scratch.chains[k]);
                });
                scratch.skipped[k] = scratch.chains[k].skipped;
                scratch.corner_rejected[k] = scratch.chains[k].corner_rejected;
            }
        },
        2);
}

/// The frame path for `families` (one list of polylines per family, in order). `with_curvature` makes n.v that
/// of the curvature view terms (surface.view_terms(eye)) even when no family needs kr, for callers that mix
/// these lines with families computed from those terms.
template <TopologicalSurface S, ZeroCrossing Z, class Range>
requires(!HermiteZeroCrossing<Z>) void extract_frame(const S& surface, const LineView& view, const Range& families,
                                                     const Z& crossing, FrameScratch& scratch,
                                                     std::vector<std::vector<Polyline>>& out,
                                                     bool with_curvature = false, unsigned threads = 0) {
    out.assign(std::size(families), {});
    if (std::size(families) == 0) return;
    const SignPassInput in = frame_sign_input(surface, view, families, with_curvature);
    const std::vector<SignSelect> sel = frame_selects(families);
    // 1. One byte of signs per vertex (and the bits of families with SignSource::value); 2. one scan of the
    // triangles for every family.
    frame_signs_and_faces(surface, in, sel, scratch, threads, families);
    // 3. Chaining, family by family, as extract_zero_set does.
    frame_chain(surface, view, families, crossing, in, scratch, out, threads);
}

}  // namespace detail

/// Extracts several families of one view together: silhouettes, locally visible silhouettes, suggestive
/// contours and highlights (FrameFamily, the default set), or any FrameFunction of yours (`Families`: one such type,
/// or a std::variant of them), from one sign pass over the vertices (n.v and kr signs from position, normal, d1,
/// k1, k2, and value_at's sign for a family with SignSource::value) and one scan of the triangles, with the view
/// terms computed only where lines are. The lines are those ContourExtractor gives each family from the full view
/// terms (surface.view_terms(eye) when a family needs curvature, compute_view_terms(surface, view) otherwise),
/// without visibility: apply a policy to each list. Not shared between threads (it keeps scratch).
template <ZeroCrossing Crossing = LinearCrossing, class Families = FrameFamily>
requires(!HermiteZeroCrossing<Crossing>) class FrameExtractor {
    static_assert(detail::check_frame_families<Families>());  // names what a family type lacks

public:
    using family_type = Families;

    explicit FrameExtractor(std::vector<Families> families, Crossing crossing = {})
        : families_(std::move(families)), crossing_(std::move(crossing)) {}

    /// n.v from the curvature view terms even without a curvature family (to match lines of other families
    /// extracted from surface.view_terms(eye)).
    FrameExtractor& with_curvature_terms(bool on = true) {
        with_curvature_ = on;
        return *this;
    }
    /// Threads for the sign pass, the face scan and the chaining (its samples and marks split over all families'
    /// vertices and faces in blocks of equal cost, its records and walks family by family; 0: default_threads()).
    /// The lines are the same, bit for bit and in order, for any count.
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

    /// Whether the chaining leaves out the crossed faces a family's test drops whole (default: yes). The lines
    /// are the same either way (the same segments, bit for bit; a line may be walked from its other end); off, the
    /// chaining does the work of the whole zero set, for comparing the two in tests and benchmarks.
    FrameExtractor& skip_dropped_faces(bool on) {
        scratch_.skip_dropped_faces = on;
        return *this;
    }

    /// Per family, the crossed faces of the last extract() whose test dropped them whole (0 without a test).
    const std::vector<std::size_t>& skipped_faces() const { return scratch_.skipped; }
    /// Of skipped_faces(), those rejected by the test at their three corners before any crossing was computed.
    const std::vector<std::size_t>& corner_rejected_faces() const { return scratch_.corner_rejected; }
    /// Per family, the faces its zero set crossed in the last extract() (before any test).
    std::vector<std::size_t> crossed_faces() const {
        std::vector<std::size_t> n;
        for (const auto& c : scratch_.crossed) n.push_back(c.size());
        return n;
    }

    const std::vector<Families>& families() const { return families_; }

private:
    std::vector<Families> families_;
    [[no_unique_address]] Crossing crossing_;
    bool with_curvature_ = false;
    unsigned threads_ = 0;
    mutable FrameScratch scratch_;
};

}  // namespace zahir
