#pragma once
// GpuMesh: a Surface uploaded for drawing: one vertex per face corner (position, normal, uv, and any extra
// per-corner attributes a shading policy reads), grouped by material.

#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/core/bounding_sphere.hpp"
#include "zahir/core/concepts.hpp"
#include "zahir/core/material.hpp"
#include "zahir/gl/resources.hpp"

namespace zahir::render {

/// Attribute locations every surface program declares.
inline constexpr std::uint32_t position_location = 0, normal_location = 1, uv_location = 2;

/// First location free for extra attributes (hatching's chart coordinates use 3 and 4).
inline constexpr std::uint32_t first_extra_location = 3;

/// Per-corner values a shading policy reads beyond position, normal and uv: `components` floats (1-4) for each
/// face corner, in face-corner order (corner 3f + j of face f), at attribute `location`.
struct CornerAttribute {
    std::uint32_t location = first_extra_location;
    int components = 4;
    std::vector<float> values;  // components * 3 * faces
};

/// A run of corners drawn with one material.
struct MaterialRange {
    Index material = 0;
    int first = 0;  // first corner
    int count = 0;  // corners (3 per face)
};

namespace detail {

/// Interleaved corner vertices (3 position, 3 normal, 2 uv floats, then each extra attribute), faces sorted by
/// material: a flat array the template hands the backend, so the loop below is the only per-face work at upload.
template <Surface S>
std::vector<float> corner_vertices(const S& s, std::vector<MaterialRange>& ranges,
                                   std::span<const CornerAttribute> extra = {}) {
    const auto pos = std::span<const Vec3>(s.positions());
    const auto nrm = std::span<const Vec3>(s.normals());
    const auto tri = std::span<const Triangle>(s.triangles());
    std::span<const Index> face_material;
    if constexpr (MaterialSurface<S>) face_material = s.face_materials();
    std::span<const Vec2> uvs;
    if constexpr (TexturedSurface<S>)
        if (s.has_uvs()) uvs = s.corner_uvs();

    std::vector<Index> order(tri.size());
    std::iota(order.begin(), order.end(), Index{0});
    const auto mat = [&](Index f) { return face_material.empty() ? Index{0} : face_material[f]; };
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return mat(a) < mat(b); });

    int stride = 8;
    for (const auto& a : extra) {
        if (a.location < first_extra_location || a.components < 1 || a.components > 4)
            throw std::invalid_argument("GpuMesh: extra attribute at location " + std::to_string(a.location) +
                                        " with " + std::to_string(a.components) +
                                        " components (locations from 3, 1-4 floats)");
        if (a.values.size() != tri.size() * 3 * std::size_t(a.components))
            throw std::invalid_argument("GpuMesh: extra attribute at location " + std::to_string(a.location) + " has " +
                                        std::to_string(a.values.size()) + " values for " +
                                        std::to_string(tri.size() * 3) + " corners");
        stride += a.components;
    }
    std::vector<float> out;
    out.reserve(tri.size() * 3 * std::size_t(stride));
    ranges.clear();
    for (std::size_t k = 0; k < order.size(); ++k) {
        const Index f = order[k];
        if (ranges.empty() || ranges.back().material != mat(f)) ranges.push_back({mat(f), int(k * 3), 0});
        ranges.back().count += 3;
        for (int c = 0; c < 3; ++c) {
            const Vec3 p = pos[tri[f][c]], n = nrm[tri[f][c]];
            const Vec2 uv = uvs.empty() ? Vec2(0.0f) : uvs[std::size_t(f) * 3 + c];
            out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
            for (const auto& a : extra) {
                const auto first = a.values.begin() +
                                   std::ptrdiff_t((std::size_t(f) * 3 + std::size_t(c)) * std::size_t(a.components));
                out.insert(out.end(), first, first + a.components);
            }
        }
    }
    return out;
}

}  // namespace detail

template <gl::GlBackend B>
class GpuMesh {
public:
    /// `extra`: per-corner attributes beyond position, normal and uv (see CornerAttribute).
    template <Surface S>
    GpuMesh(B& backend, const S& surface, std::span<const CornerAttribute> extra = {}) {
        const auto vertices = detail::corner_vertices(surface, ranges_, extra);
        buffer_ = gl::make_buffer(backend, vertices);
        gl::VertexLayout layout{
            buffer_.get(), 8, {{position_location, 3, 0}, {normal_location, 3, 3}, {uv_location, 2, 6}}};
        for (const auto& a : extra) {
            layout.attributes.push_back({a.location, a.components, layout.stride});
            layout.stride += a.components;
            extra_locations_.push_back(a.location);
        }
        extra_.assign(extra.begin(), extra.end());
        stride_ = layout.stride;
        vao_ = gl::make_vertex_array(backend, layout);
        if constexpr (MaterialSurface<S>) {
            const auto m = std::span<const Material>(surface.materials());
            materials_.assign(m.begin(), m.end());
        }
        if (materials_.empty()) materials_.emplace_back();
        if constexpr (TexturedSurface<S>) has_uvs_ = surface.has_uvs();
        if constexpr (requires { surface.bounding_sphere(); }) sphere_ = surface.bounding_sphere();
        else sphere_ = zahir::bounding_sphere(surface.positions());
        corners_ = int(vertices.size() / std::size_t(layout.stride));
    }

    /// Re-uploads positions, normals and UVs of `surface`, which must have the connectivity the mesh was built
    /// from (an animated surface after set_time): the buffer is rewritten in place, the vertex array, material
    /// ranges and textures stay, and so do the extra attributes given at construction (hatching's stroke
    /// coordinates then stay fixed to the surface as it moves). Throws std::invalid_argument when the corner
    /// count differs.
    template <Surface S>
    void update(B& backend, const S& surface) {
        std::vector<MaterialRange> ranges;
        const auto vertices = detail::corner_vertices(surface, ranges, extra_);
        const auto stride = std::size_t(stride_);
        if (vertices.size() != std::size_t(corners_) * stride)
            throw std::invalid_argument("GpuMesh::update: " + std::to_string(vertices.size() / stride) +
                                        " corners for a mesh of " + std::to_string(corners_));
        backend.update_buffer(buffer_.get(), vertices);
        if constexpr (requires { surface.bounding_sphere(); }) sphere_ = surface.bounding_sphere();
        else sphere_ = zahir::bounding_sphere(surface.positions());
    }

    gl::VertexArrayId vertex_array() const { return vao_.get(); }
    std::span<const MaterialRange> ranges() const { return ranges_; }
    std::span<const Material> materials() const { return materials_; }
    bool has_uvs() const { return has_uvs_; }
    const BoundingSphere& bounding_sphere() const { return sphere_; }
    int corners() const { return corners_; }
    /// Locations of the extra attributes uploaded (empty for a plain mesh).
    std::span<const std::uint32_t> extra_locations() const { return extra_locations_; }

private:
    gl::Buffer<B> buffer_;
    gl::VertexArray<B> vao_;
    std::vector<MaterialRange> ranges_;
    std::vector<Material> materials_;
    std::vector<CornerAttribute> extra_;  // kept for update()
    int stride_ = 8;                      // floats per corner
    BoundingSphere sphere_;
    bool has_uvs_ = false;
    int corners_ = 0;
    std::vector<std::uint32_t> extra_locations_;
};

}  // namespace zahir::render
