#pragma once
// SurfaceBase: the CRTP root of Zahir's surfaces. It derives cached quantities (bounding sphere, feature size)
// from the primitives the Derived class provides, recomputing them only after the geometry changed.

#include <cstdint>
#include <optional>

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/concepts.hpp"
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

    /// Feature size in model units, cached: the median edge length (see surface/feature_size.hpp).
    float feature_size() const {
        if (!feature_size_) feature_size_ = median_edge_length(derived());
        return *feature_size_;
    }

    /// Increases by one each time the geometry changes: a key for caches kept outside the surface.
    std::uint64_t geometry_version() const { return version_; }

protected:
    void invalidate_geometry() {
        ++version_;
        bounding_sphere_.reset();
        feature_size_.reset();
    }

private:
    const Derived& derived() const { return static_cast<const Derived&>(*this); }

    mutable std::optional<BoundingSphere> bounding_sphere_;
    mutable std::optional<float> feature_size_;
    std::uint64_t version_ = 0;
};

}  // namespace zahir
