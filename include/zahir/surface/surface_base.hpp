#pragma once
// SurfaceBase: the CRTP root of Zahir's surfaces. It derives cached quantities (bounding sphere, point areas,
// curvature and its derivatives, feature size) from the primitives the Derived class provides, recomputing them
// only after the geometry changed.

#include <cstdint>
#include <mutex>
#include <optional>
#include <utility>

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/surface/compact_geometry.hpp"
#include "zahir/surface/curvature.hpp"
#include "zahir/surface/feature_size.hpp"

namespace zahir {

/// Derived provides positions(), normals(), triangles(). Caches are filled on first request and dropped by
/// `invalidate_geometry()`, which Derived calls whenever positions change (a deformation, a new time).
/// The caches are not synchronised: share a surface between threads only after requesting what they read.
template <class Derived>
class SurfaceBase {
public:
    std::size_t num_vertices() const { return derived().positions().size(); }
    std::size_t num_faces() const { return derived().triangles().size(); }

    /// Smallest enclosing sphere of the vertices (Welzl), cached.
    const BoundingSphere& bounding_sphere() const {
        if (!bounding_sphere_) bounding_sphere_ = zahir::bounding_sphere(derived().positions());
        return *bounding_sphere_;
    }

    /// Feature size in model units, cached: RTSC's min(0.01 / 10th-percentile |k|, 0.05 * bounding radius)
    /// from the unsmoothed curvature (see curvature_feature_size in surface/feature_size.hpp).
    float feature_size() const {
        if (!feature_size_) {
            const auto& c = curvature();
            feature_size_ = curvature_feature_size(c.k1, c.k2, bounding_sphere().radius);
        }
        return *feature_size_;
    }

    // Curvature, computed on first request with default_threads() and kept until the geometry changes
    // (the require/release idea of geometry-central, done statically). Smoothing is not cached: call
    // compute_curvature() with CurvatureOptions::smoothing_sigma for that.

    /// For each vertex, its face corners; depends on the triangles only, so it survives invalidate_geometry().
    const VertexCorners& vertex_corners() const {
        if (!corners_) {
            corners_ = build_vertex_corners(num_vertices(), derived().triangles());
            ++counts_.vertex_corners;
        }
        return *corners_;
    }
    /// Mixed Voronoi corner and vertex areas.
    const PointAreas& point_areas() const {
        if (!areas_) {
            PointAreas a = std::move(spare_areas_);
            compute_point_areas(derived().positions(), derived().triangles(), vertex_corners(), a);
            areas_ = std::move(a);
            ++counts_.point_areas;
        }
        return *areas_;
    }
    /// Principal curvatures (k1 >= k2) and directions, unsmoothed. When the point areas are not cached yet they
    /// are made in the same passes (compute_areas_and_curvatures) and cached too.
    const PrincipalCurvatures& curvature() const {
        if (!curvature_) {
            PrincipalCurvatures c = std::move(spare_curvature_);
            if (areas_) {
                compute_principal_curvatures(derived().positions(), derived().normals(), derived().triangles(),
                                             vertex_corners(), *areas_, c, 0, scratch());
            } else {
                PointAreas a = std::move(spare_areas_);
                compute_areas_and_curvatures(derived().positions(), derived().normals(), derived().triangles(),
                                             vertex_corners(), a, c, 0, scratch());
                areas_ = std::move(a);
                ++counts_.point_areas;
            }
            curvature_ = std::move(c);
            ++counts_.curvature;
        }
        return *curvature_;
    }
    /// The derivative tensor (C111, C112, C122, C222) in curvature()'s (d1, d2).
    const CurvatureDerivatives& curvature_derivatives() const {
        if (!derivatives_) {
            CurvatureDerivatives d = std::move(spare_derivatives_);
            compute_curvature_derivatives(derived().positions(), derived().normals(), derived().triangles(),
                                          vertex_corners(), point_areas(), curvature(), d, 0, scratch());
            derivatives_ = std::move(d);
            ++counts_.derivatives;
        }
        return *derivatives_;
    }
    /// kr, Dw kr and n.v for an eye point (not cached: a view changes every frame).
    ViewTerms view_terms(const Vec3& eye) const {
        ViewTerms out;
        compute_view_terms(derived().positions(), derived().normals(), curvature(), curvature_derivatives(), eye, out);
        return out;
    }
    /// The compact copy of what the frame sign pass reads (surface/compact_geometry.hpp; with d1, k1, k2 when
    /// `with_curvature`, which then fills curvature()), made only at the second request at the same geometry
    /// and then cached until the geometry changes: a surface that moves every frame never pays for it, one that
    /// stays still while the eye moves pays once (about one pass over the float inputs) and its later frames
    /// read 26 bytes a vertex instead of 44. nullptr until then. Calls from several threads at once are safe
    /// once curvature() is cached (as for the other caches).
    const CompactViewGeometry* still_view_geometry(bool with_curvature) const {
        const PrincipalCurvatures* c = with_curvature ? &curvature() : nullptr;
        const std::lock_guard<std::mutex> lock(compact_mutex_.m);
        if (compact_ && (!with_curvature || compact_->has_curvature())) return &*compact_;
        if (++compact_requests_ < 2) return nullptr;
        CompactViewGeometry g = compact_ ? std::move(*compact_) : std::move(spare_compact_);
        make_compact_view_geometry(derived().positions(), derived().normals(), c, g);
        compact_ = std::move(g);
        ++counts_.compact;
        return &*compact_;
    }

    /// Frees the curvature caches and the memory kept for refilling them (they are rebuilt on the next request).
    void release_curvature() const {
        areas_.reset();
        curvature_.reset();
        derivatives_.reset();
        spare_areas_ = {};
        spare_curvature_ = {};
        spare_derivatives_ = {};
        scratch_ = {};
    }

    /// How many times each cache was filled: what tests use to see that a second request does not recompute.
    struct CacheCounts {
        std::uint64_t vertex_corners = 0, point_areas = 0, curvature = 0, derivatives = 0, compact = 0;
    };
    const CacheCounts& cache_counts() const { return counts_; }

    /// Increases by one each time the geometry changes: a key for caches kept outside the surface.
    std::uint64_t geometry_version() const { return version_; }

protected:
    /// The curvature caches become stale, but their memory is kept and refilled by the next request: a surface
    /// that moves every frame (an animation) would otherwise allocate and fault in about 150 bytes per face a frame,
    /// which at 1M vertices cost more than the curvature itself (benchmarks/README.md, Keyframes).
    void invalidate_geometry() {
        ++version_;
        bounding_sphere_.reset();
        feature_size_.reset();
        if (areas_) spare_areas_ = std::move(*areas_);
        if (curvature_) spare_curvature_ = std::move(*curvature_);
        if (derivatives_) spare_derivatives_ = std::move(*derivatives_);
        areas_.reset();
        curvature_.reset();
        derivatives_.reset();
        const std::lock_guard<std::mutex> lock(compact_mutex_.m);
        if (compact_) spare_compact_ = std::move(*compact_);
        compact_.reset();
        compact_requests_ = 0;
    }
    /// For a Derived whose triangles change: drops the vertex-corner table too.
    void invalidate_topology() {
        invalidate_geometry();
        corners_.reset();
    }

private:
    const Derived& derived() const { return static_cast<const Derived&>(*this); }
    /// The per-face buffers of the curvature passes, kept once the geometry has changed (a moving surface will
    /// need them again); a surface that never moved frees them after each fill.
    CurvatureScratch* scratch() const { return version_ > 0 ? &scratch_ : nullptr; }

    mutable std::optional<BoundingSphere> bounding_sphere_;
    mutable std::optional<float> feature_size_;
    mutable std::optional<VertexCorners> corners_;
    mutable std::optional<PointAreas> areas_;
    mutable std::optional<PrincipalCurvatures> curvature_;
    mutable std::optional<CurvatureDerivatives> derivatives_;
    // Storage of stale caches, refilled in place (invalidate_geometry).
    mutable PointAreas spare_areas_;
    mutable PrincipalCurvatures spare_curvature_;
    mutable CurvatureDerivatives spare_derivatives_;
    mutable CurvatureScratch scratch_;
    mutable CacheCounts counts_;
    std::uint64_t version_ = 0;
    // still_view_geometry's cache, the requests since the geometry last changed, and its lock (a fresh one for
    // a copy: a mutex is not copyable).
    struct CopyableMutex {
        std::mutex m;
        CopyableMutex() = default;
        CopyableMutex(const CopyableMutex&) {}
        CopyableMutex& operator=(const CopyableMutex&) { return *this; }
    };
    mutable std::optional<CompactViewGeometry> compact_;
    mutable CompactViewGeometry spare_compact_;
    mutable unsigned compact_requests_ = 0;
    mutable CopyableMutex compact_mutex_;
};

}  // namespace zahir
