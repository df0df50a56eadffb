#pragma once
// SkinnedSurface: a bind-pose mesh deformed by a skeleton and a skinning method; at any time it is a Surface.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "zahir/core/concepts.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/surface/animation_clip.hpp"
#include "zahir/surface/morph_targets.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/skeleton.hpp"
#include "zahir/surface/skinning.hpp"
#include "zahir/surface/surface_base.hpp"

namespace zahir {

/// A skinned mesh as a file stores it (glTF: all primitives of the skinned mesh, merged in order): one entry
/// per file vertex, `influences` joint/weight slots per vertex, triangles indexing file vertices.
struct SkinnedMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  // empty when the file has none: computed from the bind-pose mesh
    std::vector<Vec2> uvs;      // empty, or one per vertex
    std::vector<Triangle> triangles;
    std::vector<Index> triangle_material;  // one per triangle, indexing `materials`
    std::vector<Material> materials;
    std::size_t influences = 0;
    std::vector<std::uint32_t> joints;  // vertices x influences, indices into the skeleton's joints
    std::vector<float> weights;         // vertices x influences
    std::vector<MorphTargets> morphs;   // one per morphing mesh node; clips' weight channels index it
};

/// A mesh, the skeleton that drives it and its clips: what a loader returns.
struct SkinnedModel {
    SkinnedMesh mesh;
    Skeleton skeleton;
    std::vector<Clip> clips;
    std::vector<std::string> warnings;
};

/// What weight normalisation found.
struct WeightReport {
    std::size_t renormalised = 0;  // vertices whose weights summed to 1 +- weight_sum_tolerance only after scaling
    std::size_t unweighted = 0;    // vertices with no positive weight: bound to their first joint slot
    std::size_t negative = 0;      // vertices with a negative weight (set to 0)
};

/// Float weights that sum to 1 within this are taken as normalised (they are rescaled anyway, silently): the
/// glTF validator allows 2e-7 per weight, and files quantised to 8 bits are off by up to 4 / 255 / 2 before
/// decoding rules are applied; 1e-3 separates rounding from a file whose weights really do not sum to 1.
inline constexpr float weight_sum_tolerance = 1e-3f;

/// Clamps negative weights to 0, rescales each vertex's weights to sum to 1, and sorts its slots largest weight
/// first (unused slots: weight 0, joint 0). Reports the vertices that needed more than rounding.
inline WeightReport normalize_weights(std::size_t influences, std::span<std::uint32_t> joints,
                                      std::span<float> weights) {
    WeightReport report;
    if (influences == 0) return report;
    const std::size_t n = weights.size() / influences;
    std::vector<std::pair<float, std::uint32_t>> slot(influences);
    for (std::size_t v = 0; v < n; ++v) {
        float* w = weights.data() + v * influences;
        std::uint32_t* j = joints.data() + v * influences;
        double sum = 0.0;
        bool negative = false;
        for (std::size_t k = 0; k < influences; ++k) {
            if (!(w[k] >= 0.0f) || !std::isfinite(w[k])) negative = true, w[k] = 0.0f;
            sum += w[k];
        }
        report.negative += negative;
        if (!(sum > 0.0)) {
            ++report.unweighted;
            w[0] = 1.0f;
            sum = 1.0;
        } else if (std::abs(sum - 1.0) > weight_sum_tolerance) {
            ++report.renormalised;
        }
        for (std::size_t k = 0; k < influences; ++k) slot[k] = {static_cast<float>(w[k] / sum), j[k]};
        std::stable_sort(slot.begin(), slot.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        for (std::size_t k = 0; k < influences; ++k) {
            w[k] = slot[k].first;
            j[k] = slot[k].first > 0.0f ? slot[k].second : 0;
        }
    }
    return report;
}

/// How file vertices become surface vertices.
enum class Welding {
    none,   // one surface vertex per file vertex, in file order (what `zahir pose` writes)
    exact,  // file vertices with bit-identical bind position, joints and weights become one vertex, so the mesh is
            // connected across UV and normal seams (what contours and chaining need) and deforms identically
};

/// A Surface (and TopologicalSurface, MaterialSurface, TexturedSurface, AnimatedSurface) whose positions and
/// normals are the bind-pose mesh deformed by `Method` (LinearBlend or DualQuaternion) for the current pose.
/// `set_time(t)` samples the selected clip, poses the skeleton, skins every vertex, and invalidates the cached
/// quantities of SurfaceBase, so curvature, contours and renderers see the deformed mesh.
///
/// Normals: with Welding::exact a surface vertex's bind normal is the normalised sum of the file normals of the
/// vertices merged into it (so a flat-shaded file gets smooth normals on its welded mesh), or, when the file has
/// no normals, computed from the bind-pose mesh (surface/normals.hpp). Those bind normals are then skinned.
///
/// Morph targets (SkinnedMesh::morphs): each frame, before skinning, the bind pose becomes p0 + sum_i w_i d_i for
/// the current weights (a node's defaults, overwritten by the weights the selected clip animates, or those given to
/// set_morph_weights), normals likewise and renormalised (recomputed from the morphed mesh when the file has no
/// normals). Vertices weld only where their position deltas are bit-identical too. Where every weight is 0 the
/// bind pose is the file's own, bit for bit.
template <SkinningMethod Method = LinearBlend>
class SkinnedSurface : public SurfaceBase<SkinnedSurface<Method>> {
public:
    explicit SkinnedSurface(SkinnedModel model, Welding welding = Welding::exact)
        : skeleton_(std::move(model.skeleton)), clips_(std::move(model.clips)) {
        const SkinnedMesh& m = model.mesh;
        const std::size_t nf = m.positions.size(), K = m.influences;
        if (m.joints.size() != nf * K || m.weights.size() != nf * K)
            throw std::invalid_argument("SkinnedSurface: joints/weights are not vertices x influences");
        if (skeleton_.num_joints() == 0 || skeleton_.num_joints() > 65536)
            throw std::invalid_argument("SkinnedSurface: the skeleton has " + std::to_string(skeleton_.num_joints()) +
                                        " joints (1 to 65536 supported)");

        std::vector<Index> morph_of_file(nf, invalid_index);  // vertices of different sets never weld
        for (std::size_t i = 0; i < m.morphs.size(); ++i) {
            m.morphs[i].validate(nf);
            for (std::size_t v = m.morphs[i].first; v < m.morphs[i].first + m.morphs[i].vertices; ++v) {
                if (morph_of_file[v] != invalid_index)
                    throw std::invalid_argument("SkinnedSurface: file vertex " + std::to_string(v) +
                                                " belongs to two morph target sets");
                morph_of_file[v] = static_cast<Index>(i);
            }
        }
        // Welding: surface vertex of each file vertex.
        vertex_of_file_.resize(nf);
        if (welding == Welding::none) {
            std::iota(vertex_of_file_.begin(), vertex_of_file_.end(), Index{0});
            file_of_vertex_ = vertex_of_file_;
        } else {
            std::unordered_map<std::string, Index> first;
            std::string key;
            for (std::size_t v = 0; v < nf; ++v) {
                Vec3 p = m.positions[v];
                for (int c = 0; c < 3; ++c)
                    if (p[c] == 0.0f) p[c] = 0.0f;  // -0 == +0
                key.assign(reinterpret_cast<const char*>(&p), sizeof p);
                key.append(reinterpret_cast<const char*>(m.joints.data() + v * K), K * sizeof(std::uint32_t));
                key.append(reinterpret_cast<const char*>(m.weights.data() + v * K), K * sizeof(float));
                if (const Index set = morph_of_file[v]; set != invalid_index) {
                    const MorphTargets& mt = m.morphs[set];
                    key.append(reinterpret_cast<const char*>(&set), sizeof set);
                    for (std::size_t t = 0; t < mt.targets; ++t) {
                        Vec3 d = mt.positions[t * mt.vertices + v - mt.first];
                        for (int c = 0; c < 3; ++c)
                            if (d[c] == 0.0f) d[c] = 0.0f;
                        key.append(reinterpret_cast<const char*>(&d), sizeof d);
                    }
                }
                const auto [it, inserted] = first.try_emplace(key, static_cast<Index>(file_of_vertex_.size()));
                if (inserted) file_of_vertex_.push_back(static_cast<Index>(v));
                vertex_of_file_[v] = it->second;
            }
        }
        const std::size_t nv = file_of_vertex_.size();

        // Topology through the OpenMesh adapter: corner UVs keep the file vertex's coordinates across seams.
        mesh::PolygonSoup soup;
        soup.positions.resize(nv);
        for (std::size_t s = 0; s < nv; ++s) soup.positions[s] = m.positions[file_of_vertex_[s]];
        soup.uvs = m.uvs;
        soup.materials = m.materials;
        if (soup.materials.empty()) soup.materials.emplace_back();
        for (std::size_t f = 0; f < m.triangles.size(); ++f) {
            const Triangle& t = m.triangles[f];
            const Index corners[3] = {vertex_of_file_.at(t[0]), vertex_of_file_.at(t[1]), vertex_of_file_.at(t[2])};
            soup.add_polygon(corners);
            if (!m.uvs.empty()) soup.corner_uv.insert(soup.corner_uv.end(), t.begin(), t.end());
            soup.polygon_material.push_back(f < m.triangle_material.size() ? m.triangle_material[f] : 0);
        }
        built_ = mesh::build_mesh(soup);
        materials_ = std::move(soup.materials);
        neighbors_ = built_.neighbors;

        // Bind normals.
        std::vector<Vec3> bind_normals(nv, Vec3(0.0f));
        if (m.normals.size() == nf) {
            std::vector<DVec3> sum(nv, DVec3(0.0));
            for (std::size_t v = 0; v < nf; ++v) sum[vertex_of_file_[v]] += DVec3(m.normals[v]);
            for (std::size_t s = 0; s < nv; ++s)
                bind_normals[s] = detail::unit_or_placeholder(float(sum[s].x), float(sum[s].y), float(sum[s].z));
        } else {
            compute_vertex_normals(built_.positions, built_.triangles, bind_normals);
        }

        // The hot loop's arrays.
        arrays_.influences = K;
        for (auto* a : {&arrays_.px, &arrays_.py, &arrays_.pz, &arrays_.nx, &arrays_.ny, &arrays_.nz}) a->resize(nv);
        arrays_.joints.resize(nv * K);
        arrays_.weights.resize(nv * K);
        for (std::size_t s = 0; s < nv; ++s) {
            const Index f = file_of_vertex_[s];
            arrays_.px[s] = m.positions[f].x, arrays_.py[s] = m.positions[f].y, arrays_.pz[s] = m.positions[f].z;
            arrays_.nx[s] = bind_normals[s].x, arrays_.ny[s] = bind_normals[s].y, arrays_.nz[s] = bind_normals[s].z;
            for (std::size_t k = 0; k < K; ++k) {
                arrays_.joints[s * K + k] = static_cast<std::uint16_t>(m.joints[f * K + k]);
                arrays_.weights[s * K + k] = m.weights[f * K + k];
            }
        }
        arrays_.validate(skeleton_.num_joints());
        morph_ =
            MorphedBind(m.morphs, vertex_of_file_,
                        m.normals.size() == nf ? std::span<const Vec3>(m.normals) : std::span<const Vec3>(), arrays_);
        arrays_.morph_targets = morph_.num_targets();
        for (std::size_t i = 0; i < m.joints.size(); ++i)
            if (m.joints[i] >= skeleton_.num_joints())
                throw std::invalid_argument("SkinnedSurface: joint index " + std::to_string(m.joints[i]) +
                                            " out of range");

        bind_positions_ = built_.positions;
        bind_normals_ = bind_normals;
        positions_ = bind_positions_;
        normals_ = bind_normals_;
        pose_.assign(skeleton_.rest_pose().begin(), skeleton_.rest_pose().end());
        globals_.resize(skeleton_.num_nodes());
        joint_matrices_.resize(skeleton_.num_joints());
    }

    // Surface, TopologicalSurface, MaterialSurface, TexturedSurface.
    std::span<const Vec3> positions() const { return positions_; }
    std::span<const Vec3> normals() const { return normals_; }
    std::span<const Triangle> triangles() const { return built_.triangles; }
    std::span<const FaceNeighbors> face_neighbors() const { return neighbors_; }
    std::span<const Material> materials() const { return materials_; }
    std::span<const Index> face_materials() const { return built_.face_material; }
    bool has_uvs() const { return !built_.corner_uvs.empty(); }
    std::span<const Vec2> corner_uvs() const { return built_.corner_uvs; }

    // AnimatedSurface: the selected clip at time t (seconds).
    void set_time(double t) {
        time_ = t;
        pose_.assign(skeleton_.rest_pose().begin(), skeleton_.rest_pose().end());
        morph_.reset_weights();
        if (clip_ < clips_.size()) {
            clips_[clip_].apply(t, pose_, playback_);
            clips_[clip_].apply_weights(t, morph_.weight_slots(), playback_);
        }
        morph_.apply(arrays_, built_.triangles);
        skin_pose();
    }
    double time() const { return time_; }

    /// Selects the clip that set_time samples (by index, or by name: false when no clip has it).
    void select_clip(std::size_t index) {
        if (index >= clips_.size())
            throw std::out_of_range("SkinnedSurface: clip " + std::to_string(index) + " of " +
                                    std::to_string(clips_.size()));
        clip_ = index;
    }
    bool select_clip(std::string_view name) {
        for (std::size_t i = 0; i < clips_.size(); ++i)
            if (clips_[i].name == name) return clip_ = i, true;
        return false;
    }
    std::size_t selected_clip() const { return clip_; }
    std::span<const Clip> clips() const { return clips_; }
    void set_playback(Playback p) { playback_ = p; }

    /// Poses the skeleton with one local transform per node and skins the mesh.
    void set_pose(std::span<const Trs> local) {
        if (local.size() != skeleton_.num_nodes())
            throw std::invalid_argument("SkinnedSurface::set_pose: " + std::to_string(local.size()) +
                                        " transforms for " + std::to_string(skeleton_.num_nodes()) + " nodes");
        pose_.assign(local.begin(), local.end());
        skin_pose();
    }
    /// Joint matrices given directly (one per joint), e.g. by a caller that animates joints itself.
    void set_joint_matrices(std::span<const glm::mat4> mats) {
        if (mats.size() != skeleton_.num_joints())
            throw std::invalid_argument("SkinnedSurface::set_joint_matrices: wrong count");
        joint_matrices_.assign(mats.begin(), mats.end());
        skin_joint_matrices();
    }
    /// Morph targets: one set per morphing mesh node (SkinnedMesh::morphs, in order), each with its current weights.
    std::size_t num_morph_sets() const { return morph_.num_sets(); }
    std::span<const float> morph_weights(std::size_t set) const { return morph_.weights(set); }
    /// Sets one node's weights (one per target, finite) and deforms the mesh again with the current joint
    /// matrices; the next set_time() starts again from the defaults and the clip's weights.
    void set_morph_weights(std::size_t set, std::span<const float> weights) {
        morph_.set_weights(set, weights);
        morph_.apply(arrays_, built_.triangles);
        skin_joint_matrices();
    }
    /// The bind-pose mesh exactly as the file gives it (no arithmetic on the positions, no morph targets).
    void set_bind_pose() {
        positions_ = bind_positions_;
        normals_ = bind_normals_;
        this->invalidate_geometry();
    }

    const Skeleton& skeleton() const { return skeleton_; }
    std::span<const glm::mat4> joint_matrices() const { return joint_matrices_; }
    /// The bind pose and influences the skinning loop reads (for a skinner of one's own, e.g. the GPU's): with
    /// morph targets, the morphed bind pose of the current weights, which changes from frame to frame
    /// (SkinningArrays::morph_targets says so).
    const SkinningArrays& skinning_arrays() const { return arrays_; }
    /// For each surface vertex, the first file vertex merged into it; for each file vertex, its surface vertex.
    std::span<const Index> file_of_vertex() const { return file_of_vertex_; }
    std::span<const Index> vertex_of_file() const { return vertex_of_file_; }
    const mesh::BuildReport& build_report() const { return built_.report; }
    /// Threads used by the skinning loop (0: all hardware threads).
    void set_threads(unsigned threads) { threads_ = threads; }

private:
    void skin_pose() {
        skeleton_.global_transforms(pose_, globals_);
        skeleton_.joint_matrices(globals_, joint_matrices_);
        skin_joint_matrices();
    }
    void skin_joint_matrices() {
        Method::prepare(joint_matrices_, joint_data_);
        skin_vertices<Method>(arrays_, joint_data_, positions_, normals_, threads_);
        this->invalidate_geometry();
    }

    Skeleton skeleton_;
    std::vector<Clip> clips_;
    std::size_t clip_ = 0;
    Playback playback_ = Playback::loop;
    double time_ = 0.0;
    unsigned threads_ = 0;
    [[no_unique_address]] Method method_{};  // stateless policy; its type picks the loop at compile time

    mesh::BuiltMesh built_;
    std::vector<Material> materials_;
    std::vector<FaceNeighbors> neighbors_;
    std::vector<Index> vertex_of_file_, file_of_vertex_;
    SkinningArrays arrays_;  // with morph targets, the bind pose of the current weights
    MorphedBind morph_;
    std::vector<Vec3> bind_positions_, bind_normals_;
    std::vector<Vec3> positions_, normals_;
    std::vector<Trs> pose_;
    std::vector<glm::mat4> globals_, joint_matrices_;
    std::vector<typename Method::JointData> joint_data_;
};

static_assert(Surface<SkinnedSurface<LinearBlend>>);
static_assert(TopologicalSurface<SkinnedSurface<LinearBlend>>);
static_assert(MaterialSurface<SkinnedSurface<DualQuaternion>>);
static_assert(TexturedSurface<SkinnedSurface<DualQuaternion>>);
static_assert(AnimatedSurface<SkinnedSurface<LinearBlend>>);
static_assert(AnimatedSurface<SkinnedSurface<DualQuaternion>>);

}  // namespace zahir
