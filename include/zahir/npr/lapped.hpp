#pragma once
// Lapped textures (Praun, Finkelstein, Hoppe, SIGGRAPH 2000): patches of faces grown from uncovered faces, each
// parameterised over a splotch texture by least squares aligned with a tangent field, until every face is covered
// by some patch's opaque region; then each patch loses the faces a later patch hides. The result is per-patch,
// per-corner texture coordinates. Pieces: lapped_parameterize.hpp (the flattening), lapped_grow.hpp (one patch),
// lapped_seeds.hpp (where the next patches go).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/npr/lapped_grow.hpp"
#include "zahir/npr/lapped_parameterize.hpp"
#include "zahir/npr/lapped_seeds.hpp"
#include "zahir/npr/splotch.hpp"
#include "zahir/npr/tangent_field.hpp"

namespace zahir::npr {

struct LappedOptions {
    std::uint64_t seed = 1;  // the same seed, mesh, field and splotch give the same patches, bit for bit
    // Distortion bound: the singular values of each patch face's map to uv, in units of the field's scale, lie in
    // [1 / max_stretch, max_stretch], and no face is flipped. Praun 2000's own thresholds were not retrieved;
    // 2 (the fact sheet's "within 2x of 1/|T|") is what the tests and pictures use.
    float max_stretch = 2.0f;
    // Least-squares solves per patch: each drops the faces then out of bounds and solves the rest again (they
    // move a little). One solve keeps the faces within bounds as solved: on the shared bunny (70k faces) the
    // same 1.53 draws per face as four, for 40% less work in all, so it is the default.
    int max_rounds = 1;
    // The next seed is the uncovered face nearest to `seed_distance` scales (surface distance over the face
    // graph) from the covered faces, or the farthest one when none is that far; distances are tracked up to
    // `seed_cap` scales. 0.25 puts the new opaque region's edge a little over the covered one's (the default
    // splotch is opaque to a radius of about 0.33 of the texture).
    float seed_distance = 0.25f;
    float seed_cap = 1.0f;
    // Drop from each patch the faces a later patch's opaque region hides (the picture is unchanged; patches
    // are then no longer whole discs). Off keeps every patch as grown.
    bool drop_hidden = true;
    // How far inside the opaque region (in texture widths) a later patch must hold a face to hide it. 0 when
    // the renderer takes alpha from the texture's finest level (LappedRenderer does; a mipmapped alpha would
    // blur the opaque rim over a few texels when the patch is seen small, and then needs about 1/32).
    float hidden_margin = 0.0f;
    // Seeds per batch, grown in parallel: part of the algorithm (another batch size places other patches), not
    // of the machine, so any `threads` gives the same patches. 0 threads: the default count.
    std::size_t batch = 16;
    unsigned threads = 0;
    // Called after each batch with the faces covered so far and the face count (for a progress display).
    std::function<void(std::size_t covered, std::size_t faces)> progress;
};

/// One patch: its faces in growth order (the seed first), and three uv corners per face in the triangle's
/// corner order. The seed point (the seed face's centroid) lies at uv (0.5, 0.5).
struct LappedPatch {
    Index seed_face = invalid_index;
    std::vector<Index> faces;
    std::vector<Vec2> uvs;       // 3 per face of `faces`
    std::vector<Index> covered;  // faces this patch newly covers (its opaque region holds their whole uv image)
};

struct LappedTextures {
    std::vector<LappedPatch> patches;     // in drawing order: later patches are pasted over earlier ones
    std::vector<std::uint32_t> coverage;  // per face: how many patches hold it entirely in their opaque region
    std::size_t degenerate_faces = 0;     // zero-area faces: in no patch, counted as covered (they draw nothing)
    std::size_t forced_seeds = 0;         // seed faces whose uv image the opaque region did not hold (scale too
                                          // small for the faces); each is counted covered so the loop ends

    std::size_t patch_faces() const {
        std::size_t n = 0;
        for (const auto& p : patches) n += p.faces.size();
        return n;
    }
};

namespace detail {

/// Patches are pasted in order, later over earlier, and a face's uv image inside a patch's opaque region hides
/// everything drawn under it there: so patch k need not draw face f when a later patch covers f (k before
/// last_cover[f]) hidden_margin inside the opaque region. Dropping those faces leaves the picture as it was
/// (with the alpha as covers() reads it: the finest level, bilinear) and is most of the cut in draws per face.
/// Coverage is recounted over what is still drawn (at least 1).
/// The uv triangle with every edge moved out by `margin` (about its incentre), so that covers() of it means the
/// triangle lies at least `margin` inside the opaque region.
inline UvTriangle widened(const UvTriangle& t, float margin) {
    const float a = glm::length(t[1] - t[2]), b = glm::length(t[2] - t[0]), c = glm::length(t[0] - t[1]);
    const float perimeter = a + b + c;
    const Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0];
    const float area = 0.5f * std::abs(e1.x * e2.y - e1.y * e2.x);
    if (!(margin > 0.0f) || !(perimeter > 0.0f) || !(area > 0.0f)) return t;
    const Vec2 incentre = (a * t[0] + b * t[1] + c * t[2]) / perimeter;
    const float inradius = 2.0f * area / perimeter, k = (inradius + margin) / inradius;
    return {incentre + (t[0] - incentre) * k, incentre + (t[1] - incentre) * k, incentre + (t[2] - incentre) * k};
}

inline void drop_hidden_faces(LappedTextures& out, std::span<const Index> last_cover, const Splotch& splotch) {
    std::fill(out.coverage.begin(), out.coverage.end(), 0u);
    for (std::size_t k = 0; k < out.patches.size(); ++k) {
        auto& p = out.patches[k];
        std::size_t kept = 0;
        for (std::size_t i = 0; i < p.faces.size(); ++i) {
            const Index f = p.faces[i];
            if (last_cover[f] != invalid_index && last_cover[f] > Index(k)) continue;
            p.faces[kept] = f;
            for (int c = 0; c < 3; ++c) p.uvs[3 * kept + c] = p.uvs[3 * i + c];
            const UvTriangle uv{p.uvs[3 * kept], p.uvs[3 * kept + 1], p.uvs[3 * kept + 2]};
            if (splotch.covers(uv) || last_cover[f] == Index(k)) ++out.coverage[f];
            ++kept;
        }
        p.faces.resize(kept);
        p.uvs.resize(3 * kept);
    }
}

}  // namespace detail

/// Praun 2000, sec. 4: repeat { pick an uncovered face; grow a patch from it; parameterise it; mark what its
/// opaque region covers } until every face is covered (lapped_grow.hpp grows one patch). Seeds come in batches
/// (lapped_seeds.hpp: at `seed_distance` from the covered region, spaced so a batch's patches cannot meet);
/// a batch's patches are grown on `threads` threads and applied in batch order, so the result is the same for
/// any thread count. Uses `neighbors` (from the OpenMesh adapter) for adjacency.
inline LappedTextures lapped_textures(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                      std::span<const FaceNeighbors> neighbors, const TangentField& field,
                                      const Splotch& splotch, const LappedOptions& o = {}) {
    const std::size_t nf = triangles.size();
    if (field.size() != nf || field.scale.size() != nf || neighbors.size() != nf)
        throw std::invalid_argument("lapped_textures: the field has " + std::to_string(field.size()) +
                                    " directions for " + std::to_string(nf) + " faces");
    if (!(o.max_stretch > 1.0f)) throw std::invalid_argument("lapped_textures: max_stretch must be above 1");
    if (splotch.resolution() == 0) throw std::invalid_argument("lapped_textures: empty splotch");
    if (o.batch == 0) throw std::invalid_argument("lapped_textures: batch must be at least 1");

    LappedTextures out;
    out.coverage.assign(nf, 0);
    std::vector<std::uint8_t> usable(nf, 0);
    std::size_t covered_faces = 0;
    for (std::size_t f = 0; f < nf; ++f) {
        const auto fr = detail::face_frame(positions, triangles[f]);
        const Vec3 t = field.t(f);
        usable[f] = fr.valid && std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z) && glm::length(t) > 0.0f;
        if (!usable[f]) ++out.degenerate_faces, out.coverage[f] = 1, ++covered_faces;
    }

    // A random order of all faces (Fisher-Yates on splitmix64) breaks ties between seeds.
    std::vector<Index> order(nf);
    std::iota(order.begin(), order.end(), Index{0});
    std::uint64_t rng = o.seed;
    for (std::size_t i = nf; i > 1; --i) std::swap(order[i - 1], order[detail::splitmix(rng) % i]);

    std::vector<Vec3> centroids(nf);
    for (std::size_t f = 0; f < nf; ++f) centroids[f] = detail::centroid(positions, triangles[f]);
    detail::SeedQueue seeds(centroids, field.scale, neighbors, usable, order, o.seed_cap);
    std::vector<Index> last_cover(nf, invalid_index);  // per face: the last patch whose opaque region holds it

    const detail::GrowInput in{positions, triangles, neighbors, field, splotch, usable, o.max_stretch, o.max_rounds};
    std::mutex scratch_mutex;  // guards the free list of per-thread scratch only; results do not depend on it
    std::vector<std::unique_ptr<detail::GrowState>> scratch;
    const auto take_scratch = [&] {
        std::lock_guard lock(scratch_mutex);
        if (scratch.empty()) return std::make_unique<detail::GrowState>(nf, positions.size());
        auto s = std::move(scratch.back());
        scratch.pop_back();
        return s;
    };
    const auto give_scratch = [&](std::unique_ptr<detail::GrowState> s) {
        std::lock_guard lock(scratch_mutex);
        scratch.push_back(std::move(s));
    };

    std::vector<detail::GrownPatch> grown;
    while (!seeds.empty()) {
        const std::vector<Index> batch = seeds.batch(o.seed_distance, o.batch, 2.0f * o.max_stretch, 64 * o.batch);
        grown.assign(batch.size(), {});
        parallel_for(
            batch.size(), o.threads,
            [&](std::size_t begin, std::size_t end) {
                auto st = take_scratch();
                for (std::size_t i = begin; i < end; ++i) grown[i] = detail::grow_patch(in, batch[i], *st);
                give_scratch(std::move(st));
            },
            2);
        for (std::size_t i = 0; i < batch.size(); ++i) {
            const Index seed = batch[i];
            if (!seeds.contains(seed)) continue;  // covered by an earlier patch of this batch
            LappedPatch patch;
            patch.seed_face = seed;
            patch.faces = std::move(grown[i].faces);
            patch.uvs = std::move(grown[i].uvs);
            // Coverage (sec. 4.3): faces whose whole uv image is in the opaque region.
            const Index patch_index = Index(out.patches.size());
            for (std::size_t k = 0; k < patch.faces.size(); ++k) {
                const UvTriangle uv{patch.uvs[3 * k], patch.uvs[3 * k + 1], patch.uvs[3 * k + 2]};
                if (splotch.covers(uv)) {
                    if (splotch.covers(detail::widened(uv, o.hidden_margin))) last_cover[patch.faces[k]] = patch_index;
                    if (out.coverage[patch.faces[k]]++ == 0) patch.covered.push_back(patch.faces[k]);
                }
            }
            if (out.coverage[seed] == 0) {
                ++out.forced_seeds;
                out.coverage[seed] = 1;
                last_cover[seed] = patch_index;
                patch.covered.push_back(seed);
            }
            covered_faces += patch.covered.size();
            seeds.cover(patch.covered);
            out.patches.push_back(std::move(patch));
        }
        if (o.progress) o.progress(covered_faces, nf);
    }
    if (o.drop_hidden) detail::drop_hidden_faces(out, last_cover, splotch);
    return out;
}

/// lapped_textures on any surface with face adjacency.
template <TopologicalSurface S>
LappedTextures lapped_textures(const S& s, const TangentField& field, const Splotch& splotch,
                               const LappedOptions& o = {}) {
    return lapped_textures(s.positions(), s.triangles(), s.face_neighbors(), field, splotch, o);
}

/// The patches as one mesh: every patch face once per patch, in drawing order, with that patch's corner uvs
/// (the per-patch, per-corner texture coordinates as a TexturedSurface, for write_obj and the renderer).
class LappedSurface {
public:
    template <Surface S>
    LappedSurface(const S& s, const LappedTextures& lapped) {
        const auto p = std::span<const Vec3>(s.positions());
        const auto n = std::span<const Vec3>(s.normals());
        const auto t = std::span<const Triangle>(s.triangles());
        positions_.assign(p.begin(), p.end());
        normals_.assign(n.begin(), n.end());
        for (std::size_t k = 0; k < lapped.patches.size(); ++k) {
            const auto& patch = lapped.patches[k];
            for (std::size_t i = 0; i < patch.faces.size(); ++i) {
                triangles_.push_back(t[patch.faces[i]]);
                face_patch_.push_back(Index(k));
                source_face_.push_back(patch.faces[i]);
            }
            uvs_.insert(uvs_.end(), patch.uvs.begin(), patch.uvs.end());
        }
    }
    std::span<const Vec3> positions() const { return positions_; }
    std::span<const Vec3> normals() const { return normals_; }
    std::span<const Triangle> triangles() const { return triangles_; }
    bool has_uvs() const { return true; }
    std::span<const Vec2> corner_uvs() const { return uvs_; }
    /// For each face here, its patch and its face in the source surface.
    std::span<const Index> face_patches() const { return face_patch_; }
    std::span<const Index> source_faces() const { return source_face_; }

private:
    std::vector<Vec3> positions_, normals_;
    std::vector<Triangle> triangles_;
    std::vector<Vec2> uvs_;
    std::vector<Index> face_patch_, source_face_;
};

static_assert(TexturedSurface<LappedSurface>);

}  // namespace zahir::npr
