#pragma once
// GpuFrameExtractor: contour/frame_extractor.hpp's FrameExtractor with the frame's per-vertex and per-face work on
// the GPU: the same families (std::vector<FrameFamily>), the same options and the same lines. Its extract() runs
// GpuFrame's sign pass, face scans and segments, reads back the crossed faces and chains them on the CPU with the
// CPU's chaining (the samples at the crossed faces' vertices from the CPU's view terms), so the polylines are
// FrameExtractor's bit for bit; the GPU's own segments stay in its buffers for strokes drawn from them
// (gpu/segment_strokes.hpp) or an optional read-back (frame().read_segments(k)).
//
// The execution is a choice beside the CPU's, not a fork: where FrameExtractor<Crossing> is used, a
// GpuFrameExtractor<B> (B a ComputeBackend, gl::EglBackend for a real context) takes the same arguments plus the
// backend. Only the linear crossing: the GPU places points by LinearCrossing's rule.
//
// Each extract() uploads the surface's positions and normals (and its curvature when a family needs it): the
// surface may have moved since the last one. Geometry kept on the GPU (GpuLinearBlend's outputs) goes through
// GpuFrame directly (use_geometry, use_curvature).

#include <memory>
#include <stdexcept>
#include <vector>

#include "zahir/contour/frame_extractor.hpp"
#include "zahir/gpu/frame.hpp"

namespace zahir::gpu {

template <gl::ComputeBackend B>
class GpuFrameExtractor {
public:
    GpuFrameExtractor(B& b, std::vector<FrameFamily> families) : b_(&b), families_(std::move(families)) {
        // Refuses a family the GPU does not compute now, not at the first frame.
        for (const auto& f : families_)
            std::visit(
                [](const auto& g) {
                    if constexpr (!gpu_frame_family<std::decay_t<decltype(g)>>)
                        throw std::invalid_argument(
                            "zahir: GpuFrameExtractor: a line family the GPU frame path "
                            "does not compute");
                },
                f);
    }

    /// FrameExtractor::with_curvature_terms: n.v from the curvature view terms even without a curvature family.
    GpuFrameExtractor& with_curvature_terms(bool on = true) {
        with_curvature_ = on;
        frame_.reset();
        return *this;
    }
    /// Threads of the CPU's chaining (FrameExtractor::threads; the lines are the same for any count).
    GpuFrameExtractor& threads(unsigned n) {
        threads_ = n;
        return *this;
    }

    template <TopologicalSurface S>
    std::vector<std::vector<Polyline>> extract(const S& surface, const LineView& view) {
        std::vector<std::vector<Polyline>> out;
        extract(surface, view, out);
        return out;
    }
    template <TopologicalSurface S>
    void extract(const S& surface, const LineView& view, std::vector<std::vector<Polyline>>& out) {
        out.assign(families_.size(), {});
        if (families_.empty()) return;
        const std::size_t nv = surface.positions().size();
        if (!frame_ || nv != vertices_ || surface.triangles().size() != faces_ || surface.triangles().data() != tri_) {
            frame_ = std::make_unique<GpuFrame<B>>(*b_, surface.triangles(), nv, families_, with_curvature_);
            vertices_ = nv, faces_ = surface.triangles().size(), tri_ = surface.triangles().data();
        }
        frame_->set_geometry(surface.positions(), surface.normals());
        if (frame_->needs_curvature()) {
            if constexpr (requires {
                              surface.curvature();
                              surface.curvature_derivatives();
                          })
                frame_->set_curvature(surface.curvature(), surface.curvature_derivatives());
            else
                throw std::invalid_argument(
                    "zahir: GpuFrameExtractor: these line families need curvature, which this surface type does "
                    "not provide (curvature() and curvature_derivatives())");
        }
        frame_->extract(surface, view, out, threads_);
    }

    /// The GPU frame of the last extract() (its buffers: segments, counts, read-back); throws before the first.
    GpuFrame<B>& frame() {
        if (!frame_) throw std::logic_error("zahir: GpuFrameExtractor::frame() before the first extract()");
        return *frame_;
    }
    /// Per family, the faces its zero set crossed in the last extract() (FrameExtractor::crossed_faces).
    std::vector<std::size_t> crossed_faces() const {
        std::vector<std::size_t> n;
        if (frame_)
            for (const auto& c : frame_->scratch().crossed) n.push_back(c.size());
        return n;
    }
    const std::vector<FrameFamily>& families() const { return families_; }

private:
    B* b_;
    std::vector<FrameFamily> families_;
    bool with_curvature_ = false;
    unsigned threads_ = 0;
    std::unique_ptr<GpuFrame<B>> frame_;
    std::size_t vertices_ = 0, faces_ = 0;
    const Triangle* tri_ = nullptr;  // the triangles uploaded (a new frame for another mesh)
};

}  // namespace zahir::gpu
