#pragma once
// One lapped-texture patch from its seed face (Praun 2000, sec. 4.1-4.2): growth across edges in order of
// distance from the seed point while the patch stays a disc within the distortion bound and over the splotch,
// then the least-squares flattening, dropping faces out of bounds and solving again. A pure function of the seed
// (and the mesh, field and splotch): patches of one batch are grown on several threads, each with its own
// scratch, and come out the same whatever the thread count.

#include <cstddef>
#include <cstdint>
#include <queue>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/types.hpp"
#include "zahir/npr/lapped_parameterize.hpp"
#include "zahir/npr/splotch.hpp"
#include "zahir/npr/tangent_field.hpp"

namespace zahir::npr::detail {

inline Vec3 centroid(std::span<const Vec3> p, const Triangle& t) { return (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0f; }

/// What growth reads: the mesh, its field, the splotch and the bounds. Shared, read only, by every thread.
struct GrowInput {
    std::span<const Vec3> positions;
    std::span<const Triangle> triangles;
    std::span<const FaceNeighbors> neighbors;
    const TangentField& field;
    const Splotch& splotch;
    std::span<const std::uint8_t> usable;  // per face: non-degenerate with a finite, non-zero field vector
    float max_stretch = 2.0f;
    int max_rounds = 4;
    float max_reach = 0.75f;  // growth stops this many seed scales from the seed point (path over centroids)
};

/// One thread's scratch, reused across patches: per-face and per-vertex marks stamped with a patch number, so
/// nothing is cleared between patches (O(patch) work, not O(mesh)).
struct GrowState {
    std::vector<std::uint32_t> face_mark, vert_mark, keep_mark;
    std::vector<Vec2> vert_uv;
    std::vector<float> face_sign;  // +1 or -1: the field's sign this patch uses on the face
    std::vector<Index> local_of;   // parameterize_patch's scratch
    std::uint32_t stamp = 0, keep_stamp = 0;

    GrowState(std::size_t faces, std::size_t vertices)
        : face_mark(faces, 0),
          vert_mark(vertices, 0),
          keep_mark(faces, 0),
          vert_uv(vertices, Vec2(0.0f)),
          face_sign(faces, 1.0f),
          local_of(vertices, invalid_index) {}
};

struct Candidate {
    float dist;
    Index face, parent;
    bool operator>(const Candidate& o) const { return dist != o.dist ? dist > o.dist : face > o.face; }
};

/// A grown and flattened patch: faces in growth order (the seed first), three uvs per face.
struct GrownPatch {
    std::vector<Index> faces;
    std::vector<Vec2> uvs;
};

/// Field-aligned local map of face f with sign s: phi(X) = (X . S, X . T) / scale^2, S = T x n.
inline Vec2 local_map(const GrowInput& in, Index f, float sign, const Vec3& x) {
    const Vec3 t = in.field.t(f) * sign;
    const Vec3 n = face_frame(in.positions, in.triangles[f]).n;
    const Vec3 s = glm::cross(t, n);
    return Vec2(glm::dot(x, s), glm::dot(x, t)) / glm::dot(t, t);
}

/// Growth (sec. 4.1): faces across shared edges in order of distance from the seed point, each only if the
/// patch stays a topological disc, the face's provisional uv image (its new vertex placed by the face's own
/// field-aligned map) is not flipped, its stretch is within the bound, and it overlaps the splotch.
inline std::vector<Index> grow_faces(const GrowInput& in, Index seed, GrowState& st) {
    const std::uint32_t stamp = ++st.stamp;
    const Vec3 seed_point = centroid(in.positions, in.triangles[seed]);
    const float reach = in.max_reach * in.field.scale[seed];
    std::vector<Index> faces;
    std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
    const auto add_face = [&](Index f, float dist) {
        st.face_mark[f] = stamp;
        faces.push_back(f);
        const Vec3 c = centroid(in.positions, in.triangles[f]);
        for (Index g : in.neighbors[f])
            if (g != invalid_index && in.usable[g] && st.face_mark[g] != stamp)
                queue.push({dist + glm::length(centroid(in.positions, in.triangles[g]) - c), g, f});
    };
    st.face_sign[seed] = 1.0f;
    for (Index v : in.triangles[seed]) {
        st.vert_mark[v] = stamp;
        st.vert_uv[v] = Vec2(0.5f) + local_map(in, seed, 1.0f, in.positions[v] - seed_point);
    }
    add_face(seed, 0.0f);
    while (!queue.empty()) {
        const Candidate c = queue.top();
        queue.pop();
        const Index g = c.face;
        if (st.face_mark[g] == stamp) continue;
        if (c.dist > reach) break;  // the queue is in distance order: nothing nearer is left
        const Triangle& tri = in.triangles[g];
        // Disc test: across one shared edge the opposite vertex must be new; two shared edges close a notch;
        // three would close the surface.
        int shared = 0, shared_edge = -1;
        for (int i = 0; i < 3; ++i) {
            const Index h = in.neighbors[g][i];
            if (h != invalid_index && st.face_mark[h] == stamp) ++shared, shared_edge = i;
        }
        if (shared == 3 || shared == 0) continue;
        if (shared == 1 && st.vert_mark[tri[(shared_edge + 2) % 3]] == stamp) continue;
        // Keep the field's sign continuous from the face it was reached from.
        const float sign =
            glm::dot(in.field.up[g], in.field.up[c.parent]) * st.face_sign[c.parent] < 0.0f ? -1.0f : 1.0f;
        UvTriangle uv;
        for (int i = 0; i < 3; ++i) {
            const Index v = tri[i];
            if (st.vert_mark[v] == stamp) {
                uv[i] = st.vert_uv[v];
                continue;
            }
            // The new vertex, from each placed corner through the face's own map, averaged.
            Vec2 sum(0.0f);
            int count = 0;
            for (int j = 0; j < 3; ++j)
                if (st.vert_mark[tri[j]] == stamp)
                    sum += st.vert_uv[tri[j]] + local_map(in, g, sign, in.positions[v] - in.positions[tri[j]]), ++count;
            uv[i] = sum / float(count);
        }
        const auto stretch = face_stretch(in.positions[tri[0]], in.positions[tri[1]], in.positions[tri[2]], uv[0],
                                          uv[1], uv[2], in.field.scale[g]);
        if (!stretch.within(in.max_stretch) || !in.splotch.touches(uv)) continue;
        st.face_sign[g] = sign;
        for (int i = 0; i < 3; ++i)
            if (st.vert_mark[tri[i]] != stamp) st.vert_mark[tri[i]] = stamp, st.vert_uv[tri[i]] = uv[i];
        add_face(g, c.dist);
    }
    return faces;
}

/// Faces left out of a patch while all their corners are in it (a hole: the disc test turns away a face whose
/// three edges are all shared, and the bounds can drop a face whose neighbours stay) are added with the corners'
/// uvs as solved, when those keep them within the bounds. Without this, each hole was covered later by a patch
/// of its own. The added faces follow the others (drawing order does not matter inside a patch).
inline void fill_holes(const GrowInput& in, GrowState& st, GrownPatch& p) {
    const std::uint32_t stamp = ++st.stamp;
    for (std::size_t k = 0; k < p.faces.size(); ++k) {
        st.face_mark[p.faces[k]] = stamp;
        for (int c = 0; c < 3; ++c) {
            const Index v = in.triangles[p.faces[k]][c];
            st.vert_mark[v] = stamp;
            st.vert_uv[v] = p.uvs[3 * k + c];
        }
    }
    const std::size_t n = p.faces.size();
    for (std::size_t k = 0; k < n; ++k)
        for (Index g : in.neighbors[p.faces[k]]) {
            if (g == invalid_index || !in.usable[g] || st.face_mark[g] == stamp) continue;
            const Triangle& tri = in.triangles[g];
            if (st.vert_mark[tri[0]] != stamp || st.vert_mark[tri[1]] != stamp || st.vert_mark[tri[2]] != stamp)
                continue;
            const UvTriangle uv{st.vert_uv[tri[0]], st.vert_uv[tri[1]], st.vert_uv[tri[2]]};
            st.face_mark[g] = stamp;  // looked at once, whatever the answer
            if (!face_stretch(in.positions[tri[0]], in.positions[tri[1]], in.positions[tri[2]], uv[0], uv[1], uv[2],
                              in.field.scale[g])
                     .within(in.max_stretch) ||
                !in.splotch.touches(uv))
                continue;
            p.faces.push_back(g);
            p.uvs.insert(p.uvs.end(), uv.begin(), uv.end());
        }
}

/// The whole patch of `seed`: growth, then least squares (sec. 4.2), dropping what breaks the bound (with what
/// only it connected to the seed) and solving again, up to max_rounds.
inline GrownPatch grow_patch(const GrowInput& in, Index seed, GrowState& st) {
    const Vec3 seed_point = centroid(in.positions, in.triangles[seed]);
    GrownPatch out;
    std::vector<Index>& faces = out.faces;
    std::vector<Vec2>& uvs = out.uvs;
    faces = grow_faces(in, seed, st);
    std::vector<Vec3> t;
    for (int round = 0;; ++round) {
        t.clear();
        for (Index f : faces) t.push_back(in.field.t(f) * st.face_sign[f]);
        uvs = parameterize_patch(in.positions, in.triangles, faces, t, 0, seed_point, st.local_of);
        std::vector<std::uint8_t> ok(faces.size());
        bool all_ok = true;
        for (std::size_t k = 0; k < faces.size(); ++k) {
            const Triangle& tri = in.triangles[faces[k]];
            const UvTriangle uv{uvs[3 * k], uvs[3 * k + 1], uvs[3 * k + 2]};
            ok[k] = face_stretch(in.positions[tri[0]], in.positions[tri[1]], in.positions[tri[2]], uv[0], uv[1], uv[2],
                                 in.field.scale[faces[k]])
                        .within(in.max_stretch) &&
                    in.splotch.touches(uv);
            all_ok = all_ok && ok[k];
        }
        if (all_ok) break;
        if (round + 1 >= in.max_rounds || !ok[0]) {
            // Give up on refining: keep only the faces within bounds now (all drawn with these uvs), or the
            // seed alone with its own exact map.
            std::vector<Index> kept;
            std::vector<Vec2> kept_uv;
            for (std::size_t k = 0; k < faces.size(); ++k)
                if (ok[k])
                    kept.push_back(faces[k]), kept_uv.insert(kept_uv.end(), uvs.begin() + std::ptrdiff_t(3 * k),
                                                             uvs.begin() + std::ptrdiff_t(3 * k + 3));
            if (!ok[0]) {
                kept = {seed};
                kept_uv.clear();
                for (Index v : in.triangles[seed])
                    kept_uv.push_back(Vec2(0.5f) + local_map(in, seed, 1.0f, in.positions[v] - seed_point));
            }
            faces.swap(kept);
            uvs.swap(kept_uv);
            break;
        }
        // The faces still within bounds and edge-connected to the seed through them.
        const std::uint32_t ks = ++st.keep_stamp;
        for (std::size_t k = 0; k < faces.size(); ++k)
            if (ok[k]) st.keep_mark[faces[k]] = ks;
        std::vector<Index> kept{seed};
        const std::uint32_t reach = ++st.keep_stamp;
        st.keep_mark[seed] = reach;
        for (std::size_t head = 0; head < kept.size(); ++head)
            for (Index h : in.neighbors[kept[head]])
                if (h != invalid_index && st.keep_mark[h] == ks) st.keep_mark[h] = reach, kept.push_back(h);
        // Keep growth order (the seed first) for drawing.
        std::vector<Index> ordered;
        for (Index f : faces)
            if (st.keep_mark[f] == reach) ordered.push_back(f);
        faces.swap(ordered);
    }
    fill_holes(in, st, out);
    return out;
}

}  // namespace zahir::npr::detail
