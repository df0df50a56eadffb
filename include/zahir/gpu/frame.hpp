#pragma once
// GpuFrame: the frame path of contour/frame_extractor.hpp on the GPU, beside the CPU's FrameExtractor and
// taking the same families (FrameFamily: Silhouette, LocallyVisibleSilhouette, SuggestiveContour,
// SuggestiveHighlight): the sign pass (n.v and, with curvature, kr), then for each family the face scan and its
// per-face segments trimmed by the family's test, all in storage buffers (geometry uploaded or taken from
// GpuLinearBlend's outputs; curvature uploaded from the CPU's estimate or taken from a buffer). The sign bytes,
// the crossed faces and the segments' points are the CPU frame path's bit for bit (gpu/sign_pass.hpp,
// gpu/segments.hpp). Reading back is a separate step: the sign bytes, each family's crossed faces and segments,
// or the polylines, chained on the CPU from the GPU's crossed faces by the CPU's own chaining (the same lines as
// FrameExtractor gives).
//
// With curvature (a family that needs it, or with_curvature_terms), n.v is that of the curvature view terms, as
// FrameExtractor::with_curvature_terms makes it on the CPU.

#include <algorithm>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "zahir/contour/frame_extractor.hpp"
#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/curvature_buffer.hpp"
#include "zahir/gpu/face_scan.hpp"
#include "zahir/gpu/segments.hpp"
#include "zahir/gpu/sign_pass.hpp"

namespace zahir::gpu {

/// Whether GpuFrame runs family F: one of the frame path's built-in families, whose terms gpu_family_terms gives.
template <class F>
inline constexpr bool gpu_frame_family = requires(const F& f) {
    { gpu_family_terms(f) } -> std::same_as<GpuFamilyTerms>;
};

template <gl::ComputeBackend B>
class GpuFrame {
public:
    /// A mesh of `vertices` vertices and `triangles` (uploaded once) for `families`; `with_curvature_terms`: n.v
    /// from the curvature view terms even when no family needs curvature (FrameExtractor's option of that name).
    GpuFrame(B& b, std::span<const Triangle> triangles, std::size_t vertices, std::vector<FrameFamily> families,
             bool with_curvature_terms = false)
        : b_(&b),
          vertices_(vertices),
          faces_(triangles.size()),
          families_(std::move(families)),
          selects_(zahir::detail::frame_selects(families_)),
          curvature_(with_curvature_terms || zahir::detail::frame_needs_curvature(families_)),
          sign_pass_(b, curvature_),
          scan_(b),
          segments_(b, curvature_) {
        for (const auto& f : families_)
            terms_.push_back(std::visit(
                [](const auto& g) {
                    using F = std::decay_t<decltype(g)>;
                    if constexpr (gpu_frame_family<F>) return gpu_family_terms(g);
                    else
                        throw std::invalid_argument(
                            "zahir: GpuFrame: a line family the GPU frame path does not compute (it computes "
                            "Silhouette, LocallyVisibleSilhouette, SuggestiveContour and SuggestiveHighlight)");
                    return GpuFamilyTerms{};
                },
                f));
        if (vertices_ > 0x7fffffffu / curvature_floats || faces_ > 0x7fffffffu / 6)
            throw std::invalid_argument("zahir: GpuFrame: " + std::to_string(vertices_) + " vertices and " +
                                        std::to_string(faces_) + " faces is more than the GPU passes index");
        for (const Triangle& t : triangles)
            for (const Index v : t)
                if (v >= vertices_)
                    throw std::invalid_argument("zahir: GpuFrame: a triangle names vertex " + std::to_string(v) +
                                                " of " + std::to_string(vertices_));
        triangles_ = make_storage(b, std::span<const Triangle>(triangles));
        signs_ = make_storage(b, sign_words(vertices_) * sizeof(std::uint32_t));
        const std::size_t n = std::max<std::size_t>(faces_, 1);
        for (std::size_t k = 0; k < families_.size(); ++k) {
            Lists l;
            l.counter = make_storage(b, counter_bytes);
            l.faces = make_storage(b, n * sizeof(std::uint32_t));
            l.masks = make_storage(b, n * sizeof(std::uint32_t));
            l.points = make_storage(b, n * sizeof(GpuSegment));
            l.edges = make_storage(b, n * sizeof(GpuSegmentEdges));
            l.kept = make_storage(b, kept_faces_offset + n * sizeof(std::uint32_t));
            lists_.push_back(std::move(l));
        }
    }

    /// Uploads positions and normals into buffers of the frame's own (for a surface the CPU moves).
    void set_geometry(std::span<const Vec3> positions, std::span<const Vec3> normals) {
        if (positions.size() != vertices_ || normals.size() != vertices_)
            throw std::invalid_argument("zahir: GpuFrame::set_geometry: " + std::to_string(positions.size()) +
                                        " positions and " + std::to_string(normals.size()) + " normals for " +
                                        std::to_string(vertices_) + " vertices");
        if (!own_positions_) {
            own_positions_ = make_storage(*b_, positions);
            own_normals_ = make_storage(*b_, normals);
        } else {
            write(*b_, own_positions_.get(), positions);
            write(*b_, own_normals_.get(), normals);
        }
        positions_ = own_positions_.get(), normals_ = own_normals_.get();
    }
    /// Reads positions and normals from buffers the caller keeps (3 floats per vertex: GpuLinearBlend's).
    void use_geometry(gl::BufferId positions, gl::BufferId normals) {
        const std::size_t need = 3 * vertices_ * sizeof(float);
        if (b_->buffer_bytes(positions) < need || b_->buffer_bytes(normals) < need)
            throw std::invalid_argument("zahir: GpuFrame::use_geometry: buffers smaller than " +
                                        std::to_string(vertices_) + " vertices' positions and normals");
        positions_ = positions, normals_ = normals;
    }
    /// Whether the passes read curvature (a family needs it, or with_curvature_terms).
    bool needs_curvature() const { return curvature_; }
    /// Uploads the curvature the kr bit, the values and the tests read (the CPU's estimate for these positions).
    void set_curvature(const PrincipalCurvatures& k, const CurvatureDerivatives& c) {
        const std::vector<float> packed = pack_curvature(k, c, vertices_);
        if (!own_curvature_) own_curvature_ = make_storage(*b_, std::span<const float>(packed));
        else write(*b_, own_curvature_.get(), std::span<const float>(packed));
        curvature_buffer_ = own_curvature_.get();
    }
    /// Reads curvature from a buffer the caller keeps (gpu/curvature_buffer.hpp's 12 floats a vertex).
    void use_curvature(gl::BufferId curvature) {
        if (b_->buffer_bytes(curvature) < curvature_floats * vertices_ * sizeof(float))
            throw std::invalid_argument("zahir: GpuFrame::use_curvature: a buffer smaller than " +
                                        std::to_string(vertices_) + " vertices' curvature");
        curvature_buffer_ = curvature;
    }

    /// The sign pass for `view`, then each family's face scan and segments: GPU work only (nothing is read back).
    void run(const LineView& view) {
        if (!positions_) throw std::logic_error("zahir: GpuFrame::run before set_geometry or use_geometry");
        if (curvature_ && !curvature_buffer_)
            throw std::logic_error("zahir: GpuFrame::run: these families need curvature: set_curvature first");
        sign_pass_.run(positions_, normals_, vertices_, view.eye, signs_.get(), curvature_buffer_);
        for (std::size_t k = 0; k < lists_.size(); ++k) {
            Lists& l = lists_[k];
            scan_.run(triangles_.get(), faces_, signs_.get(), selects_[k], l.counter.get(), l.faces.get(),
                      l.masks.get());
            segments_.run({positions_, normals_, triangles_.get(), l.counter.get(), l.faces.get(), l.masks.get(),
                           l.points.get(), l.edges.get(), l.kept.get(), curvature_buffer_},
                          view.eye, terms_[k]);
        }
    }

    // Read-back (each waits for the GPU work before it).

    /// The sign byte of every vertex (contour/sign_pass.hpp's bits).
    std::vector<std::uint8_t> read_signs() const {
        std::vector<std::uint8_t> out(sign_words(vertices_) * 4);
        b_->read_buffer(signs_.get(), 0, std::as_writable_bytes(std::span(out)));
        out.resize(vertices_);
        return out;
    }
    /// How many faces family k's zero set crosses (before its test).
    std::size_t crossed_count(std::size_t k) const {
        return read<std::uint32_t>(*b_, lists_.at(k).counter.get(), 1)[0];
    }
    /// How many segments family k's test keeps (crossed_count(k) without a test).
    std::size_t segment_count(std::size_t k) const { return read<std::uint32_t>(*b_, lists_.at(k).kept.get(), 1)[0]; }
    /// Family k's crossed faces with their edge masks, in increasing face order (as the CPU's face scan lists
    /// them; the GPU's list is in scheduling order). The corners are the mesh's triangles (`triangles`).
    zahir::detail::CrossedFaces read_crossed(std::size_t k, std::span<const Triangle> triangles) const {
        const std::size_t n = crossed_count(k);
        const auto faces = read<std::uint32_t>(*b_, lists_[k].faces.get(), n);
        const auto masks = read<std::uint32_t>(*b_, lists_[k].masks.get(), n);
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return faces[a] < faces[b]; });
        zahir::detail::CrossedFaces out;
        for (const std::size_t i : order)
            out.push_back(static_cast<Index>(faces[i]), triangles[faces[i]], static_cast<std::uint8_t>(masks[i]));
        return out;
    }
    /// Family k's kept segments in the GPU's list order, with the faces and edges they are on.
    struct Segments {
        std::vector<std::uint32_t> faces;
        std::vector<GpuSegment> points;
        std::vector<GpuSegmentEdges> edges;
    };
    Segments read_segments(std::size_t k) const {
        const std::size_t n = segment_count(k);
        return {read<std::uint32_t>(*b_, lists_[k].kept.get(), n, kept_faces_offset / sizeof(std::uint32_t)),
                read<GpuSegment>(*b_, lists_[k].points.get(), n), read<GpuSegmentEdges>(*b_, lists_[k].edges.get(), n)};
    }

    /// The polylines of every family for `view`: run() on the GPU, then the crossed faces read back and chained
    /// on the CPU (contour/frame_extractor.hpp's chaining, from `surface`'s positions, normals and curvature, which
    /// must be the data the GPU has). The lines FrameExtractor gives the same families, without visibility.
    template <TopologicalSurface S>
    void extract(const S& surface, const LineView& view, std::vector<std::vector<Polyline>>& out,
                 unsigned threads = 0) {
        run(view);
        scratch_.crossed.resize(families_.size());
        for (std::size_t k = 0; k < families_.size(); ++k) scratch_.crossed[k] = read_crossed(k, surface.triangles());
        const SignPassInput in = zahir::detail::frame_sign_input(surface, view, families_, curvature_);
        zahir::detail::frame_chain(surface, view, families_, LinearCrossing{}, in, scratch_, out, threads);
    }

    const std::vector<FrameFamily>& families() const { return families_; }
    gl::BufferId signs_buffer() const { return signs_.get(); }
    /// Family k's segment points (6 floats a segment, segment_buffer(k)'s count of them).
    gl::BufferId points_buffer(std::size_t k) const { return lists_.at(k).points.get(); }
    /// Family k's scan counter: its crossed-face count first (gpu/face_scan.hpp's layout).
    gl::BufferId counter_buffer(std::size_t k) const { return lists_.at(k).counter.get(); }
    /// Family k's kept-segment list: their count first (what GpuSegmentStrokes::draw takes as its counter).
    gl::BufferId segment_buffer(std::size_t k) const { return lists_.at(k).kept.get(); }
    /// The chaining's scratch of the last extract() (its per-family counts: FrameScratch).
    const FrameScratch& scratch() const { return scratch_; }

private:
    struct Lists {
        StorageBuffer<B> counter, faces, masks, points, edges, kept;
    };
    B* b_;
    std::size_t vertices_, faces_;
    std::vector<FrameFamily> families_;
    std::vector<SignSelect> selects_;
    std::vector<GpuFamilyTerms> terms_;
    bool curvature_;
    GpuSignPass<B> sign_pass_;
    GpuFaceScan<B> scan_;
    GpuSegments<B> segments_;
    StorageBuffer<B> triangles_, signs_, own_positions_, own_normals_, own_curvature_;
    gl::BufferId positions_{}, normals_{}, curvature_buffer_{};
    std::vector<Lists> lists_;
    FrameScratch scratch_;
};

}  // namespace zahir::gpu
