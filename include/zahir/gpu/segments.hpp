#pragma once
// Per-face segments on the GPU, for every family of the frame path: for each crossed face of the scan's list,
// the zero crossings of the family's value on its two crossed edges, placed as contour/chaining.hpp places them
// (from the edge's lower-numbered vertex a towards b, t = clamp(fa / (fa - fb), 0, 1), p = pa + t (pb - pa)), and
// for a family with a test the segment trimmed as contour/split_by_test.hpp trims a line: kept whole when the
// interpolated test keeps both ends, left out when it keeps neither, else cut at the zero of the test (or, under
// TestRule::rtsc, of n.v when the test's sign is the same at both ends) from the kept end. The values, tests and
// n.v at the corners are the CPU frame path's (contour/frame_extractor.hpp's FrameSampler) bit for bit, and so are
// the points (gpu/view_terms_glsl.hpp's rule). Run by an indirect dispatch over the scan's count: no read-back
// between the passes. The kept segments are appended to a list (its count first), in scheduling order.

#include <cstdint>
#include <string>

#include "zahir/contour/functions.hpp"
#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/face_scan.hpp"
#include "zahir/gpu/glsl.hpp"
#include "zahir/gpu/sign_pass.hpp"
#include "zahir/gpu/view_terms_glsl.hpp"

namespace zahir::gpu {

/// One segment as the GPU writes it: its end points, and the crossed edges (lower vertex first) of its face they
/// come from, in the order of the face's crossed edges (edge e runs from corner e to corner e + 1); an end the test
/// cut lies on the segment between the two crossings, its edge still the crossing's.
struct GpuSegment {
    Vec3 p0{0.0f}, p1{0.0f};
};
struct GpuSegmentEdges {
    std::uint32_t a0 = 0, b0 = 0, a1 = 0, b1 = 0;
};
static_assert(sizeof(GpuSegment) == 6 * sizeof(float) && sizeof(GpuSegmentEdges) == 4 * sizeof(std::uint32_t));

/// The kept-segment list's header: the count (what GpuSegmentStrokes draws), then the segments' faces from byte
/// kept_faces_offset.
inline constexpr std::size_t kept_faces_offset = 16;

/// What the segment pass computes for one family: its value (n.v or kr sin^2 theta), its test and the rule.
struct GpuFamilyTerms {
    enum Value { ndotv = 0, kr_sin2 = 1 };
    enum Test { none = 0, test_kr_sin2 = 1, suggestive = 2 };
    int value = ndotv;
    int test = none;
    float test_sign = 1.0f, test_threshold = 0.0f;  // suggestive: sign sin(theta) Dw kr - threshold cos(theta)
    int rule = 0;                                   // 0: TestRule::nonnegative, 1: TestRule::rtsc
};

inline GpuFamilyTerms gpu_family_terms(const Silhouette&) { return {}; }
inline GpuFamilyTerms gpu_family_terms(const LocallyVisibleSilhouette&) {
    return {GpuFamilyTerms::ndotv, GpuFamilyTerms::test_kr_sin2, 1.0f, 0.0f, 0};
}
template <int Sign>
GpuFamilyTerms gpu_family_terms(const SuggestiveLine<Sign>& f) {
    // The threshold as test_at computes it (threshold / fs^2, rounded once on the CPU), passed as its bits.
    return {GpuFamilyTerms::kr_sin2, GpuFamilyTerms::suggestive, static_cast<float>(Sign),
            f.threshold / (f.feature_size * f.feature_size), f.rule == TestRule::rtsc ? 1 : 0};
}

namespace detail {

/// Bindings: 0 positions, 1 normals, 2 triangles, 3 scan counter, 4 crossed faces, 5 masks, 6 points (6 floats a
/// segment), 7 edges (4 uint a segment), 8 the kept list (count, 3 unused words, then a face per segment),
/// 9 curvature (with curvature).
inline std::string segments_source(bool curvature) {
    std::string s = glsl::header() + std::string(glsl::exact_arithmetic) + std::string(glsl::ndotv_exact) +
                    glsl::view_terms() + vertex_readers(curvature, 0, 1, 9) + R"(
layout(std430, binding = 2) readonly buffer Triangles { uint tri_[]; };
layout(std430, binding = 3) readonly buffer Counter { uint count_; };
layout(std430, binding = 4) readonly buffer Faces { uint face_[]; };
layout(std430, binding = 5) readonly buffer Masks { uint mask_[]; };
layout(std430, binding = 6) writeonly buffer Points { float point_[]; };
layout(std430, binding = 7) writeonly buffer Edges { uint edge_[]; };
layout(std430, binding = 8) buffer Kept { uint kept_; uint kept_pad_[3]; uint kept_face_[]; };
uniform vec3 eye;
uniform int value_kind;
uniform int test_kind;
uniform float test_sign;
uniform float test_threshold;
uniform int rule;

struct ZSample { float value; float test; float ndotv; };

// FrameSampler: the family's value, test and n.v at vertex v.
ZSample sample_at(uint v) {
    ZTerms t;
)";
    if (curvature) s += "    t = zahir_view_terms(position(v), normal(v), curvature(v), eye);\n";
    else s += "    t.ndotv = zahir_ndotv_exact(position(v), normal(v), eye);\n    t.kr = 0.0;\n    t.dwkr = 0.0;\n";
    s += R"(    ZSample r;
    r.value = value_kind == 1 ? zahir_kr_sin2(t) : t.ndotv;
    r.test = test_kind == 1 ? zahir_kr_sin2(t) : (test_kind == 2 ? zahir_suggestive_test(t, test_sign, test_threshold) : 0.0);
    r.ndotv = t.ndotv;
    return r;
}

struct ZPoint { vec3 p; float test; float ndotv; uint a; uint b; };

// crossing_on and interpolate_test: the point on edge e of face f, from its lower-numbered vertex.
ZPoint crossing(uint f, uint e) {
    uint a = tri_[3u * f + e], b = tri_[3u * f + (e + 1u) % 3u];
    if (a > b) { uint s = a; a = b; b = s; }
    ZSample sa = sample_at(a), sb = sample_at(b);
    precise float den = sa.value - sb.value;
    float t = zahir_div(sa.value, den);
    t = t < 0.0 ? 0.0 : (1.0 < t ? 1.0 : t);  // std::clamp
    vec3 pa = position(a), pb = position(b);
    ZPoint r;
    precise vec3 p = pa + t * (pb - pa);
    precise float test = sa.test + t * (sb.test - sa.test);
    precise float nv = sa.ndotv + t * (sb.ndotv - sa.ndotv);
    r.p = p;
    r.test = test;
    r.ndotv = nv;
    r.a = a;
    r.b = b;
    return r;
}

// test_keeps.
bool keeps(ZPoint q) {
    if (test_kind == 0) return true;
    return rule == 1 ? (q.test >= 0.0) == (q.ndotv >= 0.0) : q.test >= 0.0;
}

// split_by_test's cut from the kept point k towards the dropped one d.
vec3 cut(ZPoint k, ZPoint d) {
    bool on_ndotv = rule == 1 && (k.test >= 0.0) == (d.test >= 0.0);
    float fa = on_ndotv ? k.ndotv : k.test, fb = on_ndotv ? d.ndotv : d.test;
    precise float den = fa - fb;
    float s = zahir_div(fa, den);
    precise vec3 c = k.p + s * (d.p - k.p);
    return c;
}

void main() {
    uint i = zahir_index();
    if (i >= count_) return;
    uint m = mask_[i];
    uint f = face_[i];
    ZPoint q0 = crossing(f, (m & 1u) != 0u ? 0u : 1u);
    ZPoint q1 = crossing(f, (m & 4u) != 0u ? 2u : 1u);
    bool k0 = keeps(q0), k1 = keeps(q1);
    if (!k0 && !k1) return;
    vec3 p0 = k0 ? q0.p : cut(q1, q0);
    vec3 p1 = k1 ? q1.p : cut(q0, q1);
    uint o = atomicAdd(kept_, 1u);
    point_[6u * o] = p0.x;
    point_[6u * o + 1u] = p0.y;
    point_[6u * o + 2u] = p0.z;
    point_[6u * o + 3u] = p1.x;
    point_[6u * o + 4u] = p1.y;
    point_[6u * o + 5u] = p1.z;
    edge_[4u * o] = q0.a;
    edge_[4u * o + 1u] = q0.b;
    edge_[4u * o + 2u] = q1.a;
    edge_[4u * o + 3u] = q1.b;
    kept_face_[o] = f;
}
)";
    return s;
}

}  // namespace detail

/// The segment pass's program; run() appends one GpuSegment, one GpuSegmentEdges and a face to `points`, `edges`
/// and `kept` (sized for as many faces as the scan's list can hold; `kept`'s count is reset first) for each crossed
/// face of the scan's list whose segment the family's test keeps (every one without a test).
template <gl::ComputeBackend B>
class GpuSegments {
public:
    explicit GpuSegments(B& b, bool curvature = false)
        : b_(&b),
          curvature_(curvature),
          program_(make_compute_program(b, curvature ? "gpu segments (kr)" : "gpu segments",
                                        detail::segments_source(curvature))) {}

    struct Buffers {
        gl::BufferId positions, normals, triangles, counter, faces, masks;
        gl::BufferId points, edges, kept;
        gl::BufferId curvature{};  // read only with curvature
    };

    void run(const Buffers& in, Vec3 eye, const GpuFamilyTerms& family = {}) {
        const std::uint32_t zero[4] = {};
        write(*b_, in.kept, std::span<const std::uint32_t>(zero));
        const gl::ProgramId p = program_.get();
        b_->set_uniform(p, "eye", eye);
        b_->set_uniform(p, "value_kind", family.value);
        b_->set_uniform(p, "test_kind", family.test);
        b_->set_uniform(p, "test_sign", family.test_sign);
        b_->set_uniform(p, "test_threshold", family.test_threshold);
        b_->set_uniform(p, "rule", family.rule);
        if (curvature_)
            bind_storage(*b_, {in.positions, in.normals, in.triangles, in.counter, in.faces, in.masks, in.points,
                               in.edges, in.kept, in.curvature});
        else
            bind_storage(*b_, {in.positions, in.normals, in.triangles, in.counter, in.faces, in.masks, in.points,
                               in.edges, in.kept});
        b_->dispatch_indirect(p, in.counter, counter_groups_offset);
        b_->memory_barrier(gl::Barrier::storage | gl::Barrier::vertex_attrib | gl::Barrier::buffer_update);
    }

private:
    B* b_;
    bool curvature_;
    gl::Program<B> program_;
};

}  // namespace zahir::gpu
