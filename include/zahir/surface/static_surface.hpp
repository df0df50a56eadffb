#pragma once
// StaticSurface: a triangle mesh with normals, optional corner UVs, materials, flat views; OpenMesh copy on request.

#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "zahir/core/concepts.hpp"
#include "zahir/core/huge_pages.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/surface_base.hpp"

namespace zahir {

class StaticSurface : public SurfaceBase<StaticSurface> {
public:
    /// Builds from a loader's polygons: triangulates, inserts into OpenMesh (counting refused faces), computes
    /// normals. The soup's materials become the table; a soup without materials gets one default material.
    explicit StaticSurface(const mesh::PolygonSoup& soup, NormalWeighting weighting = NormalWeighting::max1999)
        : built_(mesh::build_mesh(soup, weighting == NormalWeighting::max1999)),
          materials_(soup.materials),
          weighting_(weighting) {
        if (materials_.empty()) materials_.emplace_back();
        if (built_.normals.size() == built_.positions.size()) {
            normals_ = std::move(built_.normals);  // made with the neighbours, as update_normals makes them
        } else {
            reserve_huge(normals_, built_.positions.size());
            normals_.resize(built_.positions.size());
            update_normals();
        }
        if (built_.mesh) {
            lazy_ = std::make_shared<Lazy>();
            std::call_once(lazy_->once, [] {});
            lazy_->mesh = std::move(built_.mesh);
            mesh::write_normals(*lazy_->mesh, normals_);
        }
    }

    // The Surface concept.
    std::span<const Vec3> positions() const { return built_.positions; }
    std::span<const Vec3> normals() const { return normals_; }
    std::span<const Triangle> triangles() const { return built_.triangles; }
    // TopologicalSurface.
    std::span<const FaceNeighbors> face_neighbors() const { return built_.neighbors; }
    // MaterialSurface.
    std::span<const Material> materials() const { return materials_; }
    std::span<const Index> face_materials() const { return built_.face_material; }
    // TexturedSurface.
    bool has_uvs() const { return !built_.corner_uvs.empty(); }
    std::span<const Vec2> corner_uvs() const { return built_.corner_uvs; }

    /// What triangulation and OpenMesh did to the file's polygons.
    const mesh::BuildReport& build_report() const { return built_.report; }
    /// The file polygon each triangle came from.
    std::span<const Index> face_polygons() const { return built_.face_polygon; }

    /// The OpenMesh half-edge mesh of triangles(), at the current positions() and normals(), for topology walks.
    /// Made on the first call after construction or set_positions (Zahir's own algorithms never ask for it: they
    /// read the flat arrays); safe to call from several threads.
    const mesh::TriMesh& mesh() const {
        std::call_once(lazy_->once, [this] {
            lazy_->mesh = std::make_shared<mesh::TriMesh>(
                mesh::to_openmesh(built_.positions, normals_, built_.triangles, built_.corner_uvs));
        });
        return *lazy_->mesh;
    }

    /// Replaces every position (a deformation); recomputes normals and drops cached quantities.
    void set_positions(std::span<const Vec3> positions) {
        if (positions.size() != built_.positions.size())
            throw std::invalid_argument("StaticSurface::set_positions: " + std::to_string(positions.size()) +
                                        " positions given for " + std::to_string(built_.positions.size()) +
                                        " vertices");
        std::copy(positions.begin(), positions.end(), built_.positions.begin());
        update_normals();
        lazy_ = std::make_shared<Lazy>();  // a copy of this surface keeps the mesh of its own positions
        invalidate_geometry();
    }

private:
    void update_normals() { compute_vertex_normals(built_.positions, built_.triangles, normals_, weighting_); }

    // The OpenMesh copy, made once; shared by copies of the surface until one of them moves its vertices.
    struct Lazy {
        std::once_flag once;
        std::shared_ptr<mesh::TriMesh> mesh;
    };

    mesh::BuiltMesh built_;
    std::shared_ptr<Lazy> lazy_ = std::make_shared<Lazy>();
    std::vector<Material> materials_;
    std::vector<Vec3> normals_;
    NormalWeighting weighting_;
};

static_assert(Surface<StaticSurface>);
static_assert(TopologicalSurface<StaticSurface>);
static_assert(MaterialSurface<StaticSurface>);
static_assert(TexturedSurface<StaticSurface>);
static_assert(!AnimatedSurface<StaticSurface>);

}  // namespace zahir
