// gpu/view_terms_glsl.hpp's GLSL against the CPU's functions at every vertex, for eyes around a torus and at the
// awkward places (the eye on a vertex, on a vertex's normal, inside): n.v (vertex_ndotv and the curvature view
// terms'), kr, D_w kr, kr sin^2 theta and the suggestive test, bit for bit. These are what the sign pass's
// near-zero vertices and the curvature families' segments are computed from on the GPU, here at every vertex.

#include <bit>
#include <cstring>
#include <vector>

#include <doctest/doctest.h>

#include "../unit/support.hpp"
#include "gl_support.hpp"
#include "zahir/gpu/buffers.hpp"
#include "zahir/gpu/curvature_buffer.hpp"
#include "zahir/gpu/sign_pass.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// Per vertex: vertex_ndotv, then the curvature terms' n.v, kr, D_w kr, kr sin^2 theta and the suggestive test.
constexpr std::size_t terms_out = 6;

std::string view_terms_probe() {
    return gpu::glsl::header() + std::string(gpu::glsl::exact_arithmetic) + std::string(gpu::glsl::ndotv_exact) +
           gpu::glsl::view_terms() + gpu::detail::vertex_readers(true, 0, 1, 3) + R"(
layout(std430, binding = 2) writeonly buffer Out { float out_[]; };
uniform int vertices;
uniform vec3 eye;
uniform float threshold;
void main() {
    uint v = zahir_index();
    if (v >= uint(vertices)) return;
    ZTerms t = zahir_view_terms(position(v), normal(v), curvature(v), eye);
    out_[6u * v] = zahir_ndotv_exact(position(v), normal(v), eye);
    out_[6u * v + 1u] = t.ndotv;
    out_[6u * v + 2u] = t.kr;
    out_[6u * v + 3u] = t.dwkr;
    out_[6u * v + 4u] = zahir_kr_sin2(t);
    out_[6u * v + 5u] = zahir_suggestive_test(t, 1.0, threshold);
}
)";
}

}  // namespace

TEST_CASE_FIXTURE(test::GlTest, "gpu view terms: n.v, kr, Dw kr and the tests are the CPU's bit for bit") {
    const StaticSurface s(test::torus(40, 30));
    const auto p = s.positions();
    const auto n = s.normals();
    const auto& curv = s.curvature();
    const auto& deriv = s.curvature_derivatives();
    const std::size_t nv = p.size();
    auto positions = gpu::make_storage(b, p), normals = gpu::make_storage(b, n);
    const std::vector<float> packed = gpu::pack_curvature(curv, deriv, nv);
    auto curvature = gpu::make_storage(b, std::span<const float>(packed));
    auto out = gpu::make_storage(b, terms_out * nv * sizeof(float));
    auto probe = gpu::make_compute_program(b, "view terms probe", view_terms_probe());
    const float threshold = 0.01f / (s.feature_size() * s.feature_size());
    std::vector<Vec3> eyes;
    for (int k = 0; k < 8; ++k) {
        const float a = 0.785f * float(k);
        eyes.emplace_back(3.0f * std::cos(a), 1.5f * std::sin(1.3f * a), 3.0f * std::sin(a));
    }
    eyes.push_back(p[17]);                   // on a vertex: |eye - p| = 0 there
    eyes.push_back(p[101] + 2.0f * n[101]);  // along a normal: sin theta = 0
    eyes.push_back(p[333] - 0.5f * n[333]);  // inside
    std::size_t differ = 0, checked = 0;
    for (const Vec3& eye : eyes) {
        b.set_uniform(probe.get(), "vertices", static_cast<int>(nv));
        b.set_uniform(probe.get(), "eye", eye);
        b.set_uniform(probe.get(), "threshold", threshold);
        gpu::bind_storage(b, {positions.get(), normals.get(), out.get(), curvature.get()});
        gpu::dispatch_items(b, probe.get(), nv);
        b.memory_barrier(gl::Barrier::buffer_update);
        const auto got = gpu::read<float>(b, out.get(), terms_out * nv);
        const SuggestiveContour sc{s.feature_size()};
        for (std::size_t v = 0; v < nv; ++v) {
            const VertexViewTerms t = vertex_view_terms(v, p, n, curv, deriv, eye);
            const float want[terms_out] = {vertex_ndotv(p[v], n[v], eye), t.ndotv,      t.kr, t.dwkr,
                                           zahir::detail::kr_sin2(t),     sc.test_at(t)};
            for (std::size_t j = 0; j < terms_out; ++j) {
                ++checked;
                // Bits, so that -0 and 0 count as the same only where the CPU's are the same.
                if (std::bit_cast<std::uint32_t>(got[terms_out * v + j]) != std::bit_cast<std::uint32_t>(want[j])) {
                    if (differ < 5)
                        MESSAGE("vertex " << v << " term " << j << ": GPU " << got[terms_out * v + j] << ", CPU "
                                          << want[j]);
                    ++differ;
                }
            }
        }
    }
    MESSAGE(checked << " terms compared");
    CHECK(differ == 0);
}
