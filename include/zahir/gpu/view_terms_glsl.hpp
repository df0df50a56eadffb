#pragma once
// GLSL text for the per-vertex view terms the curvature families read, written so that the GPU gives the CPU's
// float results bit for bit: n.v (contour/view.hpp's vertex_ndotv, or the n.v of surface/curvature/radial.hpp's
// vertex_view_terms), kr, D_w kr, kr sin^2 theta and the suggestive test (contour/functions.hpp).
//
// The rule, operation by operation:
// - every sum, difference and product is a `precise` float in the CPU's order (glm::dot(a, b) is
//   (a.x b.x + a.y b.y) + a.z b.z; C++ evaluates a * b * c as (a * b) * c): GLSL makes these correctly rounded,
//   and `precise` forbids reassociation and contraction into an fma (the CPU builds of this project's presets
//   have no FMA in these functions: x86-64 and x86-64-v2 have none; a -march=native build contracts them and
//   is not bitwise comparable);
// - an argument of zahir_div or zahir_sqrt is a precise variable, never an expression: Mesa does not carry
//   `precise` into a call's arguments, and reassociated 2 tau tau n.v there;
// - a quotient and a square root, which GLSL lets a GPU round loosely (2.5 ulp for a / b), are computed in double
//   and rounded to float: zahir_div(a, b) = float(double(a) / double(b)). That is the correctly rounded float
//   quotient (what the CPU's a / b gives) whenever the double result is within a relative 2^-50 of the exact one:
//   the exact quotient of two floats is never a float midpoint and lies at least a relative 2^-49 from one (a - m b
//   is a non-zero multiple of ulp(m b) ~ 2^-48 a for a 25-bit midpoint m), so it rounds to the same float; the
//   same holds for the root (|x - m^2| >= ulp(m^2) puts sqrt(x) a relative 2^-50 from m). IEEE double division and
//   root (llvmpipe's) are within 2^-53, a reciprocal times the dividend within about 2^-52.
// The one gap: a GPU that flushes float denormals to zero (as many do) differs from the CPU where an intermediate
// falls below 1.2e-38 in magnitude and is not exactly zero (a view direction within 1e-19 of perpendicular to a
// principal direction, say): the sign pass decides such vertices by the same formula and may then differ.

#include <bit>
#include <cstdint>
#include <string>
#include <string_view>

namespace zahir::gpu::glsl {

/// A float constant as GLSL text that is exactly the C++ value (uintBitsToFloat of its bits: no decimal
/// conversion by the shader compiler).
inline std::string exact_float(float x) {
    return "uintBitsToFloat(" + std::to_string(std::bit_cast<std::uint32_t>(x)) + "u)";
}

/// float zahir_div(float, float) and float zahir_sqrt(float): the correctly rounded float results (see above).
inline constexpr std::string_view exact_arithmetic = R"(
float zahir_div(float a, float b) {
    precise double q = double(a) / double(b);
    return float(q);
}
float zahir_sqrt(float x) {
    precise double r = sqrt(double(x));
    return float(r);
}
)";

/// float zahir_ndotv_exact(vec3 p, vec3 n, vec3 eye): vertex_ndotv, bit for bit.
inline constexpr std::string_view ndotv_exact = R"(
float zahir_ndotv_exact(vec3 p, vec3 n, vec3 eye) {
    precise float dx = eye.x - p.x;
    precise float dy = eye.y - p.y;
    precise float dz = eye.z - p.z;
    precise float len2 = (dx * dx + dy * dy) + dz * dz;
    precise float nd = (n.x * dx + n.y * dy) + n.z * dz;
    return len2 > 0.0 ? zahir_div(nd, zahir_sqrt(len2)) : 0.0;
}
)";

/// ZTerms zahir_view_terms(vec3 p, vec3 n, ZCurvature c, vec3 eye): vertex_view_terms' n.v, kr and D_w kr for an
/// eye point, bit for bit; with float zahir_kr_sin2(ZTerms) and zahir_suggestive_test(ZTerms, sign, threshold).
/// ZCurvature holds d1, d2, k1, k2 and C (C111, C112, C122, C222), as the curvature buffer stores them.
inline std::string view_terms() {
    return R"(
struct ZCurvature { vec3 d1; vec3 d2; float k1; float k2; vec4 c; };
struct ZTerms { float ndotv; float kr; float dwkr; };
ZTerms zahir_view_terms(vec3 p, vec3 n, ZCurvature cv, vec3 eye) {
    precise float vx = eye.x - p.x;
    precise float vy = eye.y - p.y;
    precise float vz = eye.z - p.z;
    precise float l2 = (vx * vx + vy * vy) + vz * vz;
    precise float lv = zahir_sqrt(l2);
    if (lv > 0.0) {
        vx = zahir_div(vx, lv);
        vy = zahir_div(vy, lv);
        vz = zahir_div(vz, lv);
    } else {
        vx = n.x;
        vy = n.y;
        vz = n.z;
    }
    ZTerms t;
    precise float ndotv = (n.x * vx + n.y * vy) + n.z * vz;
    t.ndotv = ndotv;
    precise float a = (vx * cv.d1.x + vy * cv.d1.y) + vz * cv.d1.z;
    precise float b = (vx * cv.d2.x + vy * cv.d2.y) + vz * cv.d2.z;
    precise float s2 = a * a + b * b;
    float k1 = cv.k1, k2 = cv.k2;
    if (!(s2 > )" +
           exact_float(1e-12f) +
           R"()) {
        precise float mean = 0.5 * (k1 + k2);
        t.kr = mean;
        t.dwkr = 0.0;
        return t;
    }
    precise float s = zahir_sqrt(s2);
    precise float wa = zahir_div(a, s);
    precise float wb = zahir_div(b, s);
    vec4 c = cv.c;
    precise float cwww = wa * wa * (wa * c.x + 3.0 * wb * c.y) + wb * wb * (3.0 * wa * c.z + wb * c.w);
    precise float tau = (k2 - k1) * wa * wb;
    precise float kr = k1 * wa * wa + k2 * wb * wb;
    t.kr = kr;
    precise float twist = 2.0 * tau * tau * ndotv;
    precise float turn = zahir_div(twist, s);
    precise float dwkr = cwww - turn;
    t.dwkr = dwkr;
    return t;
}
float zahir_kr_sin2(ZTerms t) {
    precise float r = t.kr * (1.0 - t.ndotv * t.ndotv);
    return r;
}
float zahir_suggestive_test(ZTerms t, float sign, float threshold) {
    precise float c2 = 1.0 - t.ndotv * t.ndotv;
    float s = zahir_sqrt(c2 > 0.0 ? c2 : 0.0);
    precise float r = sign * s * t.dwkr - threshold * t.ndotv;
    return r;
}
)";
}

}  // namespace zahir::gpu::glsl
