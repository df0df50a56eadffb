#pragma once
// GpuFrame: the frame path of contour/frame_extractor.hpp on the GPU, beside the CPU's FrameExtractor and
// taking the same families (FrameFamily): the sign pass, then for each family the face scan and its per-face
// segments, all in storage buffers (geometry uploaded or taken from GpuLinearBlend's outputs). Reading back is
// a separate step: the sign bytes, each family's crossed faces and segments, or the polylines, chained on the
// CPU from the GPU's crossed faces by the CPU's own chaining (the same lines as FrameExtractor gives).
//
// Families whose sign is n.v and that need no curvature (Silhouette) run here; the others (kr's sign, the
// families' tests) are not on the GPU yet and are refused with std::invalid_argument.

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
#include "zahir/gpu/face_scan.hpp"
#include "zahir/gpu/segments.hpp"
#include "zahir/gpu/sign_pass.hpp"

namespace zahir::gpu {

/// Whether GpuFrame runs family F: its zero set is that of n.v, without curvature or a test.
template <class F>
inline constexpr bool gpu_frame_family =
    F::sign_source == SignSource::ndotv && !needs_curvature<F> && !FilteredSignPassFunction<F>;

template <gl::ComputeBackend B>
class GpuFrame {
public:
    /// A mesh of `vertices` vertices and `triangles` (uploaded once) for `families`.
    GpuFrame(B& b, std::span<const Triangle> triangles, std::size_t vertices, std::vector<FrameFamily> families)
        : b_(&b),
          vertices_(vertices),
          faces_(triangles.size()),
          families_(std::move(families)),
          selects_(zahir::detail::frame_selects(families_)),
          sign_pass_(b),
          scan_(b),
          segments_(b) {
        for (const auto& f : families_)
            std::visit(
                [](const auto& g) {
                    using F = std::decay_t<decltype(g)>;
                    if constexpr (!gpu_frame_family<F>)
                        throw std::invalid_argument(
                            "zahir: GpuFrame: this line family needs curvature or a test, which "
                            "the GPU frame path does not compute yet (Silhouette only)");
                },
                f);
        if (vertices_ > 0x7fffffffu / 3 || faces_ > 0x7fffffffu / 6)
            throw std::invalid_argument("zahir: GpuFrame: " + std::to_string(vertices_) + " vertices and " +
                                        std::to_string(faces_) + " faces is more than the GPU passes index");
        for (const Triangle& t : triangles)
            for (const Index v : t)
                if (v >= vertices_)
                    throw std::invalid_argument("zahir: GpuFrame: a triangle names vertex " + std::to_string(v) +
                                                " of " + std::to_string(vertices_));
        triangles_ = make_storage(b, std::span<const Triangle>(triangles));
        signs_ = make_storage(b, sign_words(vertices_) * sizeof(std::uint32_t));
        for (std::size_t k = 0; k < families_.size(); ++k) {
            Lists l;
            l.counter = make_storage(b, counter_bytes);
            l.faces = make_storage(b, std::max<std::size_t>(faces_, 1) * sizeof(std::uint32_t));
            l.masks = make_storage(b, std::max<std::size_t>(faces_, 1) * sizeof(std::uint32_t));
            l.points = make_storage(b, std::max<std::size_t>(faces_, 1) * sizeof(GpuSegment));
            l.edges = make_storage(b, std::max<std::size_t>(faces_, 1) * sizeof(GpuSegmentEdges));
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

    /// The sign pass for `view`, then each family's face scan and segments: GPU work only (nothing is read back).
    void run(const LineView& view) {
        if (!positions_) throw std::logic_error("zahir: GpuFrame::run before set_geometry or use_geometry");
        sign_pass_.run(positions_, normals_, vertices_, view.eye, signs_.get());
        for (std::size_t k = 0; k < lists_.size(); ++k) {
            Lists& l = lists_[k];
            scan_.run(triangles_.get(), faces_, signs_.get(), selects_[k], l.counter.get(), l.faces.get(),
                      l.masks.get());
            segments_.run(positions_, normals_, triangles_.get(), l.counter.get(), l.faces.get(), l.masks.get(),
                          view.eye, l.points.get(), l.edges.get());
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
    /// How many faces family k's zero set crosses.
    std::size_t crossed_count(std::size_t k) const {
        return read<std::uint32_t>(*b_, lists_.at(k).counter.get(), 1)[0];
    }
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
    /// Family k's segments, one per crossed face in the GPU's list order, with the faces and edges they are on.
    struct Segments {
        std::vector<std::uint32_t> faces;
        std::vector<GpuSegment> points;
        std::vector<GpuSegmentEdges> edges;
    };
    Segments read_segments(std::size_t k) const {
        const std::size_t n = crossed_count(k);
        return {read<std::uint32_t>(*b_, lists_[k].faces.get(), n), read<GpuSegment>(*b_, lists_[k].points.get(), n),
                read<GpuSegmentEdges>(*b_, lists_[k].edges.get(), n)};
    }

    /// The polylines of every family for `view`: run() on the GPU, then the crossed faces read back and chained
    /// on the CPU (contour/frame_extractor.hpp's chaining, from `surface`'s positions and normals, which must be
    /// the geometry the GPU has). The lines FrameExtractor gives the same families, without visibility.
    template <TopologicalSurface S>
    void extract(const S& surface, const LineView& view, std::vector<std::vector<Polyline>>& out,
                 unsigned threads = 0) {
        run(view);
        scratch_.crossed.resize(families_.size());
        for (std::size_t k = 0; k < families_.size(); ++k) scratch_.crossed[k] = read_crossed(k, surface.triangles());
        const SignPassInput in{surface.positions(), surface.normals(), nullptr, nullptr, view.eye};
        zahir::detail::frame_chain(surface, view, families_, LinearCrossing{}, in, scratch_, out, threads);
    }

    const std::vector<FrameFamily>& families() const { return families_; }
    gl::BufferId signs_buffer() const { return signs_.get(); }
    gl::BufferId points_buffer(std::size_t k) const { return lists_.at(k).points.get(); }
    /// Family k's scan counter: its crossed-face (and segment) count first (gpu/face_scan.hpp's layout).
    gl::BufferId counter_buffer(std::size_t k) const { return lists_.at(k).counter.get(); }

private:
    struct Lists {
        StorageBuffer<B> counter, faces, masks, points, edges;
    };
    B* b_;
    std::size_t vertices_, faces_;
    std::vector<FrameFamily> families_;
    std::vector<SignSelect> selects_;
    GpuSignPass<B> sign_pass_;
    GpuFaceScan<B> scan_;
    GpuSegments<B> segments_;
    StorageBuffer<B> triangles_, signs_, own_positions_, own_normals_;
    gl::BufferId positions_{}, normals_{};
    std::vector<Lists> lists_;
    FrameScratch scratch_;
};

}  // namespace zahir::gpu
