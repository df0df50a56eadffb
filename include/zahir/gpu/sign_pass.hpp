#pragma once
// The per-vertex sign pass on the GPU: contour/sign_pass.hpp's sign byte of every vertex (n.v >= 0, n.v > 0 and,
// with curvature, kr sin^2 theta >= 0), from positions, normals and (with curvature) the curvature buffer, four
// vertices' bytes to a 32-bit word (the CPU's byte array as it lies in memory, little-endian), so the buffer read
// back is the CPU's sign bytes, bit for bit.
//
// How the bits are the CPU's. The CPU decides a byte by the exact per-vertex terms (detail::exact_sign_byte:
// vertex_ndotv, or vertex_view_terms and kr_sin2) and, for speed, first by a division-free filter (its 4-wide
// loop: the signs of N = n.d and q = (k1 - k2) A^2 + k2 (L - N^2)) that it trusts only outside a band of a
// relative 1e-4 around zero. This pass does the same: the filter with the 4-wide loop's own float expressions
// (precise, so its values are that loop's, bit for bit), and, for a vertex inside the band (a few per frame),
// the exact terms written as gpu/view_terms_glsl.hpp writes them, whose results are the CPU's floats bit for bit.
// No round trip to the CPU: the band is decided on the GPU.

#include <cstdint>
#include <string>

#include "zahir/contour/sign_pass.hpp"
#include "zahir/gl/compute.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/glsl.hpp"
#include "zahir/gpu/view_terms_glsl.hpp"

namespace zahir::gpu {

/// 32-bit words of a sign buffer for `vertices` (one more word than the bytes need: the CPU's face scan reads
/// detail::sign_padding bytes past the last vertex).
inline std::size_t sign_words(std::size_t vertices) { return vertices / 4 + 1; }

namespace detail {

/// The storage-buffer readers of the per-vertex inputs: position(v), normal(v) and, with curvature,
/// curvature(v) (12 floats a vertex: d1, d2, k1, k2, C; gpu/curvature_buffer.hpp), at the bindings given.
inline std::string vertex_readers(bool curvature, int positions, int normals, int curv) {
    std::string s = "layout(std430, binding = " + std::to_string(positions) +
                    ") readonly buffer Positions { float pos_[]; };\n"
                    "layout(std430, binding = " +
                    std::to_string(normals) + ") readonly buffer Normals { float nrm_[]; };\n" +
                    glsl::packed_vec3_reader("position", "pos_") + glsl::packed_vec3_reader("normal", "nrm_");
    if (curvature)
        s += "layout(std430, binding = " + std::to_string(curv) + R"() readonly buffer Curvature { float curv_[]; };
ZCurvature curvature(uint v) {
    uint i = 12u * v;
    ZCurvature c;
    c.d1 = vec3(curv_[i], curv_[i + 1u], curv_[i + 2u]);
    c.d2 = vec3(curv_[i + 3u], curv_[i + 4u], curv_[i + 5u]);
    c.k1 = curv_[i + 6u];
    c.k2 = curv_[i + 7u];
    c.c = vec4(curv_[i + 8u], curv_[i + 9u], curv_[i + 10u], curv_[i + 11u]);
    return c;
}
)";
    return s;
}

/// Bindings: 0 positions, 1 normals (xyz floats per vertex), 2 sign words, 3 curvature (with curvature).
inline std::string sign_pass_source(bool curvature) {
    using glsl::exact_float;
    const std::string ge = std::to_string(sign_bits::ndotv_nonnegative) + "u",
                      gt = std::to_string(sign_bits::front) + "u",
                      kr = std::to_string(sign_bits::kr_sin2_nonnegative) + "u";
    std::string s = glsl::header() + std::string(glsl::exact_arithmetic) + std::string(glsl::ndotv_exact) +
                    glsl::view_terms() + vertex_readers(curvature, 0, 1, 3) + R"(
layout(std430, binding = 2) writeonly buffer Signs { uint sign_[]; };
uniform int vertices;
uniform vec3 eye;

// exact_sign_byte: the bits of the exact terms.
uint exact_byte(uint v, vec3 p, vec3 n) {
)";
    if (curvature)
        s += R"(    ZTerms t = zahir_view_terms(p, n, curvature(v), eye);
    float nv = t.ndotv;
    uint b = zahir_kr_sin2(t) >= 0.0 ? )" +
             kr + R"( : 0u;
)";
    else s += "    float nv = zahir_ndotv_exact(p, n, eye);\n    uint b = 0u;\n";
    s += "    return b | (nv >= 0.0 ? " + ge + " : 0u) | (nv > 0.0 ? " + gt + R"( : 0u);
}

// sign_block's 4-wide loop for one vertex: its filter's bits where it trusts them, else exact_byte.
uint sign_byte(uint v) {
    vec3 p = position(v), n = normal(v);
    precise float dx = eye.x - p.x;
    precise float dy = eye.y - p.y;
    precise float dz = eye.z - p.z;
    precise float nd = (n.x * dx + n.y * dy) + n.z * dz;
    precise float len2 = (dx * dx + dy * dy) + dz * dz;
    uint b = (nd >= 0.0 ? )" +
         ge + " : 0u) | (nd > 0.0 ? " + gt + R"( : 0u);
    precise float nd2 = nd * nd;
    precise float band = )" +
         exact_float(1e-8f) + R"( * len2;
    bool ok = nd2 > band;
)";
    if (curvature)
        s += R"(    ZCurvature cv = curvature(v);
    precise float a = (cv.d1.x * dx + cv.d1.y * dy) + cv.d1.z * dz;
    float c1 = cv.k1, c2 = cv.k2;
    precise float tangential = len2 - nd * nd;
    precise float q = (c1 - c2) * a * a + c2 * tangential;
    if (q >= 0.0) b |= )" +
             kr + R"(;
    precise float q_band = )" +
             exact_float(1e-4f) + R"( * (abs(c1) + abs(c2)) * len2;
    precise float t_band = )" +
             exact_float(1e-4f) + R"( * len2;
    ok = ok && abs(q) > q_band && tangential > t_band;
)";
    s += R"(    return ok ? b : exact_byte(v, p, n);
}

void main() {
    uint w = zahir_index();
    uint first = 4u * w;
    if (first > uint(vertices)) return;
    uint word = 0u;
    for (uint i = 0u; i < 4u; ++i) {
        uint v = first + i;
        if (v >= uint(vertices)) break;
        word |= sign_byte(v) << (8u * i);
    }
    sign_[w] = word;
}
)";
    return s;
}

}  // namespace detail

/// The sign pass's program; run() fills `signs` (sign_words(vertices) words) for one eye. With `curvature`, the
/// kr bit too, and n.v that of the curvature view terms (the CPU's sign pass given curvature).
template <gl::ComputeBackend B>
class GpuSignPass {
public:
    GpuSignPass(B& b, bool curvature = false)
        : b_(&b),
          curvature_(curvature),
          program_(make_compute_program(b, curvature ? "gpu sign pass (kr)" : "gpu sign pass",
                                        detail::sign_pass_source(curvature))) {}

    /// `curvature`: the curvature buffer (12 floats a vertex), read only by a pass made with curvature.
    void run(gl::BufferId positions, gl::BufferId normals, std::size_t vertices, Vec3 eye, gl::BufferId signs,
             gl::BufferId curvature = {}) {
        b_->set_uniform(program_.get(), "vertices", static_cast<int>(vertices));
        b_->set_uniform(program_.get(), "eye", eye);
        if (curvature_) bind_storage(*b_, {positions, normals, signs, curvature});
        else bind_storage(*b_, {positions, normals, signs});
        dispatch_items(*b_, program_.get(), sign_words(vertices));
        b_->memory_barrier(gl::Barrier::storage | gl::Barrier::buffer_update);
    }

    bool curvature() const { return curvature_; }

private:
    B* b_;
    bool curvature_;
    gl::Program<B> program_;
};

}  // namespace zahir::gpu
