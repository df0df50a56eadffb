// Curvature: the per-face solver against exact answers, then whole surfaces whose curvature is known in closed
// form (sphere, torus, ellipsoid, cylinder), robustness on broken input, the cache, and the view terms.

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <random>

#include "support.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/curvature.hpp"
#include "zahir/surface/static_surface.hpp"

namespace {

using namespace zahir;

bool all_finite(const SurfaceCurvature& c) {
    for (std::size_t v = 0; v < c.curvature.size(); ++v) {
        if (!std::isfinite(c.curvature.k1[v]) || !std::isfinite(c.curvature.k2[v])) return false;
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(c.curvature.d1[v][k]) || !std::isfinite(c.curvature.d2[v][k])) return false;
        for (float x : c.derivatives.c[v])
            if (!std::isfinite(x)) return false;
    }
    for (float a : c.areas.vertex)
        if (!std::isfinite(a) || a < 0.0f) return false;
    return true;
}

// Errors against the torus's closed form (R, r): k1 = 1/r (tube), k2 = cos v / (R + r cos v), and the only
// nonzero derivative C122 = D_{d1} k2 = -R sin v / (r rho^2) when d1 points along +dp/dv.
struct TorusErrors {
    double k1_rms = 0, k1_max = 0, k2_rms = 0, c_rms = 0, c_ref_rms = 0, others_rms = 0;
};

TorusErrors torus_errors(const StaticSurface& s, const SurfaceCurvature& c, double R, double r) {
    TorusErrors e;
    const auto p = s.positions();
    const double scale = 1.0 / r;  // the curvature scale k2 errors are measured against (k2 crosses 0)
    for (std::size_t v = 0; v < p.size(); ++v) {
        const double rho0 = std::hypot(p[v].x, p[v].y);
        const double vv = std::atan2(p[v].z, rho0 - R);
        const double u = std::atan2(p[v].y, p[v].x);
        const double rho = R + r * std::cos(vv);
        const double k1 = 1.0 / r, k2 = std::cos(vv) / rho;
        const double d1 = (c.curvature.k1[v] - k1) / k1, d2 = (c.curvature.k2[v] - k2) / scale;
        e.k1_rms += d1 * d1, e.k2_rms += d2 * d2, e.k1_max = std::max(e.k1_max, std::abs(d1));
        const DVec3 dpdv(-std::sin(vv) * std::cos(u), -std::sin(vv) * std::sin(u), std::cos(vv));
        const double sign = glm::dot(DVec3(c.curvature.d1[v]), dpdv) >= 0.0 ? 1.0 : -1.0;
        const double cref = -R * std::sin(vv) / (r * rho * rho);
        const auto& cc = c.derivatives.c[v];
        const double dc = sign * cc[2] - cref;
        e.c_rms += dc * dc, e.c_ref_rms += cref * cref;
        e.others_rms += double(cc[0]) * cc[0] + double(cc[1]) * cc[1] + double(cc[3]) * cc[3];
    }
    const double n = static_cast<double>(p.size());
    e.k1_rms = std::sqrt(e.k1_rms / n), e.k2_rms = std::sqrt(e.k2_rms / n), e.c_rms = std::sqrt(e.c_rms / n);
    e.c_ref_rms = std::sqrt(e.c_ref_rms / n), e.others_rms = std::sqrt(e.others_rms / n);
    return e;
}

}  // namespace

TEST_CASE("Tridiagonal LDL^T solve matches a dense solve on random SPD systems") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    for (int trial = 0; trial < 100; ++trial) {
        Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
        std::array<double, 4> diag{};
        std::array<double, 3> off{};
        for (int i = 0; i < 3; ++i) off[i] = d(rng);
        for (int i = 0; i < 4; ++i) diag[i] = 2.5 + d(rng);  // diagonally dominant, so SPD
        for (int i = 0; i < 4; ++i) m(i, i) = diag[i];
        for (int i = 0; i < 3; ++i) m(i, i + 1) = m(i + 1, i) = off[i];
        const Eigen::Vector4d b(d(rng), d(rng), d(rng), d(rng));
        const Eigen::Vector4d ref = m.ldlt().solve(b);
        std::array<double, 4> x{};
        REQUIRE(detail::solve_tridiagonal_spd<4>(diag, off, {b[0], b[1], b[2], b[3]}, x, 10.0));
        // Condition number < 10 here, so double rounding leaves ~1e-15; 1e-12 is a safe margin.
        for (int i = 0; i < 4; ++i) CHECK(x[i] == doctest::Approx(ref[i]).epsilon(1e-12));
    }
    std::array<double, 3> x{};
    CHECK_FALSE(detail::solve_tridiagonal_spd<3>({1, 1, 0}, {0, 0}, {1, 1, 1}, x, 1.0));  // singular
}

TEST_CASE("Face fit returns the exact II on skewed triangles (the LDL^T pitfall)") {
    // n_i = n0 + M p_i with M symmetric in the face plane: the normal differences are exactly M e_j, so the
    // least-squares fit must return M. The buggy LDL^T (entries read before written) is right only when
    // sum(u v) = 0, i.e. for faces isosceles about edge 0; every face here is far from that.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    const Vec3 skewed[][3] = {
        {{0, 0, 0}, {1, 0, 0}, {0.9f, 0.05f, 0}},  // needle-ish, aspect about 20
        {{0, 0, 0}, {3, 0, 0}, {0.2f, 1.0f, 0.3f}},
        {{0.1f, 0.2f, 0.3f}, {-1, 0.5f, 2}, {0.7f, -0.4f, 1.1f}},
        {{-1, 0, 0}, {1, 0, 0}, {0, 0.2f, 0}},  // the fact sheet's obtuse example, edge 0 not its axis
    };
    for (const auto& tri : skewed) {
        const Vec3 nrm = glm::normalize(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
        const Vec3 x = glm::normalize(tri[1] - tri[0]), y = glm::cross(nrm, x);
        const float m11 = d(rng), m12 = d(rng), m22 = d(rng);
        const auto M = [&](const Vec3& p) {
            const float px = glm::dot(p, x), py = glm::dot(p, y);
            return (m11 * px + m12 * py) * x + (m12 * px + m22 * py) * y;
        };
        const Vec3 n0 = nrm;
        const Vec3 n[3] = {n0 + M(tri[0]), n0 + M(tri[1]), n0 + M(tri[2])};
        const detail::FaceTensor ft = detail::fit_face_tensor(tri, n);
        REQUIRE(ft.ok);
        // sum(u v) over the edges, in the face frame: nonzero, so the pitfall would show.
        const Vec3 e[3] = {tri[2] - tri[1], tri[0] - tri[2], tri[1] - tri[0]};
        float suv = 0.0f, suu = 0.0f;
        for (const auto& ej : e)
            suv += glm::dot(ej, ft.t) * glm::dot(ej, ft.b), suu += glm::dot(ej, ft.t) * glm::dot(ej, ft.t);
        CHECK(std::abs(suv) > 0.01f * suu);
        // Expected: M in (t, b).
        const float ee = glm::dot(ft.t, M(ft.t)), ff = glm::dot(ft.t, M(ft.b)), gg = glm::dot(ft.b, M(ft.b));
        // Float inputs (rounding ~6e-8) through a fit whose condition number is at most ~1e3 here: 1e-4 absolute
        // on entries of size ~1 is the float floor with margin, while the pitfall's error is of order 1e-1.
        CHECK(ft.e == doctest::Approx(ee).epsilon(1e-4).scale(1));
        CHECK(ft.f == doctest::Approx(ff).epsilon(1e-4).scale(1));
        CHECK(ft.g == doctest::Approx(gg).epsilon(1e-4).scale(1));
    }
    // Degenerate faces are refused, not fitted to NaN.
    const Vec3 line[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    const Vec3 ns[3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    CHECK_FALSE(detail::fit_face_tensor(line, ns).ok);
    const Vec3 point[3] = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
    CHECK_FALSE(detail::fit_face_tensor(point, ns).ok);
}

#if ZAHIR_HAS_SIMD
TEST_CASE("The four-face float pass returns the exact II on skewed triangles, and refuses a degenerate one") {
    // fit_faces_simd is what compute_principal_curvatures runs; it fits in float where fit_face_tensor uses
    // double. Same construction as above: n_i = n0 + M p_i, so the fit must return M. Five faces: one full
    // block of four and a partial block (the degenerate face) that repeats its face in the unused lanes.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    const Vec3 tris[][3] = {
        {{0, 0, 0}, {1, 0, 0}, {0.9f, 0.05f, 0}},
        {{0, 0, 0}, {3, 0, 0}, {0.2f, 1.0f, 0.3f}},
        {{0.1f, 0.2f, 0.3f}, {-1, 0.5f, 2}, {0.7f, -0.4f, 1.1f}},
        {{-1, 0, 0}, {1, 0, 0}, {0, 0.2f, 0}},
        {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}},  // collinear
    };
    std::vector<Vec3> positions, normals;
    std::vector<Triangle> triangles;
    std::vector<std::array<float, 3>> expected;
    for (const auto& tri : tris) {
        const Vec3 c = glm::cross(tri[1] - tri[0], tri[2] - tri[0]);
        const Vec3 nrm = glm::length(c) > 0.0f ? glm::normalize(c) : Vec3(0, 0, 1);
        const Vec3 x = glm::normalize(tri[1] - tri[0]), y = glm::cross(nrm, x);
        const float m11 = d(rng), m12 = d(rng), m22 = d(rng);
        const auto M = [&](const Vec3& p) {
            const float px = glm::dot(p, x), py = glm::dot(p, y);
            return (m11 * px + m12 * py) * x + (m12 * px + m22 * py) * y;
        };
        const Index base = static_cast<Index>(positions.size());
        for (int j = 0; j < 3; ++j) positions.push_back(tri[j]), normals.push_back(nrm + M(tri[j]));
        triangles.push_back({base, base + 1, base + 2});
        // The face frame is t along edge 0 (p2 - p1): M in that frame.
        const Vec3 t = glm::normalize(tri[2] - tri[1]), b = glm::cross(nrm, t);
        expected.push_back({glm::dot(t, M(t)), glm::dot(t, M(b)), glm::dot(b, M(b))});
    }
    std::vector<detail::FaceTensor> faces(triangles.size());
    std::vector<float> corner(3 * triangles.size());
    detail::fit_faces_simd(positions, normals, triangles, faces.data(), corner.data(), 0, triangles.size());
    for (std::size_t f = 0; f < 4; ++f) {
        CAPTURE(f);
        REQUIRE(faces[f].ok);
        // Float fit (rounding ~6e-8, condition number at most ~1e3 here): 1e-4 absolute, as for the double fit
        // above; the LDL^T pitfall's error is of order 1e-1.
        CHECK(faces[f].e == doctest::Approx(expected[f][0]).epsilon(1e-4).scale(1));
        CHECK(faces[f].f == doctest::Approx(expected[f][1]).epsilon(1e-4).scale(1));
        CHECK(faces[f].g == doctest::Approx(expected[f][2]).epsilon(1e-4).scale(1));
        // The corner areas written beside the fit are corner_areas' exactly (same scalar code).
        const auto a = detail::corner_areas(tris[f][0], tris[f][1], tris[f][2]);
        for (int j = 0; j < 3; ++j) CHECK(corner[3 * f + j] == a[j]);
    }
    CHECK_FALSE(faces[4].ok);
}
#endif

TEST_CASE("project_frame equals the explicit rotate-and-project it folds") {
    std::mt19937 rng(11);
    std::normal_distribution<float> d;
    for (int i = 0; i < 200; ++i) {
        const auto unit = [&] { return glm::normalize(Vec3(d(rng), d(rng), d(rng))); };
        const Vec3 n = unit(), u = glm::normalize(glm::cross(n, unit())), w = glm::cross(n, u);
        Vec3 nf = i == 0 ? -n : unit();  // i = 0: the opposite-normal branch
        const Vec3 t = glm::normalize(glm::cross(nf, unit())), b = glm::cross(nf, t);
        float a1[2], a2[2], b1[2], b2[2];
        detail::basis_change(t, b, u, w, a1, a2);
        detail::project_frame(u, w, n, t, b, nf, b1, b2);
        // Same algebra, different rounding; near-opposite normals divide by 1 + c, so allow 1e-4 absolute.
        for (int k = 0; k < 2; ++k) {
            CHECK(a1[k] == doctest::Approx(b1[k]).epsilon(1e-4).scale(1));
            CHECK(a2[k] == doctest::Approx(b2[k]).epsilon(1e-4).scale(1));
        }
    }
}

TEST_CASE("Parallel Max 1999 normals agree with compute_vertex_normals, also at tiny and huge scales") {
    for (const float scale : {1.0f, 1e-9f, 1e6f}) {
        auto soup = test::jittered_torus(30, 12);
        for (auto& p : soup.positions) p *= scale;
        const StaticSurface s(soup);
        std::vector<Vec3> n(s.num_vertices());
        vertex_normals_max1999(s.positions(), s.triangles(), s.vertex_corners(), n, 2);
        // Float accumulation against compute_vertex_normals' double: a few float ulps of a unit vector.
        for (std::size_t v = 0; v < n.size(); ++v)
            CHECK(glm::dot(n[v], s.normals()[v]) == doctest::Approx(1.0).epsilon(1e-5));
    }
}

TEST_CASE("Corner areas: Voronoi for acute faces, the obtuse split of the fact sheet otherwise") {
    const auto obtuse = detail::corner_areas({0, 0.2f, 0}, {-1, 0, 0}, {1, 0, 0});
    // Exact values 0.148, 0.026, 0.026 (fact sheet 1.1); float rounding only.
    CHECK(obtuse[0] == doctest::Approx(0.148).epsilon(1e-6));
    CHECK(obtuse[1] == doctest::Approx(0.026).epsilon(1e-6));
    CHECK(obtuse[2] == doctest::Approx(0.026).epsilon(1e-6));
    const float s3 = std::sqrt(3.0f);
    const auto eq = detail::corner_areas({0, 0, 0}, {1, 0, 0}, {0.5f, 0.5f * s3, 0});
    for (float a : eq) CHECK(a == doctest::Approx(s3 / 12.0).epsilon(1e-6));  // area / 3 each
    // Acute scalene: the three parts sum to the area.
    const auto sc = detail::corner_areas({0, 0, 0}, {1, 0, 0}, {0.4f, 0.8f, 0});
    CHECK(sc[0] + sc[1] + sc[2] == doctest::Approx(0.4).epsilon(1e-6));
    CHECK(sc[0] != doctest::Approx(sc[1]));
    const auto degenerate = detail::corner_areas({0, 0, 0}, {1, 0, 0}, {2, 0, 0});
    CHECK(degenerate == std::array<float, 3>{0, 0, 0});
}

TEST_CASE("Unit and radius-2 icospheres: k1 = k2 = 1/r, derivatives near 0, convex is positive") {
    for (const float r : {1.0f, 2.0f}) {
        const StaticSurface s(test::icosphere(4, r));
        const auto c = compute_curvature(s);
        REQUIRE(all_finite(c));
        double area = 0.0, max_err = 0.0, max_c = 0.0;
        for (std::size_t v = 0; v < s.num_vertices(); ++v) {
            max_err = std::max({max_err, std::abs(c.curvature.k1[v] * r - 1.0), std::abs(c.curvature.k2[v] * r - 1.0)});
            max_c = std::max(max_c, double(c.derivatives.magnitude(v)) * r * r);
            area += c.areas.vertex[v];
        }
        // Max 1999 normals are exact at points on a sphere, so n differences equal p differences / r and the
        // fit is exact up to float rounding of positions and normals (~1e-7 relative over edges ~0.08 r): 1e-4.
        CHECK(max_err < 1e-4);
        // C is fitted to II differences that are rounding noise: 1e-2 in units of 1/r^2 leaves room for the
        // 1/edge-length amplification (edges ~0.08 r).
        CHECK(max_c < 1e-2);
        // Vertex areas sum to the mesh's area, a bit below 4 pi r^2 (chords): within 0.5% at level 4.
        CHECK(area == doctest::Approx(4.0 * std::numbers::pi * r * r).epsilon(5e-3));
    }
    // Turning the faces inside out turns the normals inward: the sign convention flips.
    auto soup = test::icosphere(3, 1.0f);
    mesh::PolygonSoup flipped;
    flipped.positions = soup.positions;
    const StaticSurface outward(soup);
    for (const auto& t : outward.triangles()) {
        const Index rev[3] = {t[0], t[2], t[1]};
        flipped.add_polygon(rev);
    }
    const StaticSurface inward(flipped);
    CHECK(outward.curvature().k1[0] == doctest::Approx(1.0).epsilon(1e-4));
    CHECK(inward.curvature().k1[0] == doctest::Approx(-1.0).epsilon(1e-4));
}

TEST_CASE("sphere_pmp.off: k1 = k2 = 1 within the file's radius spread") {
    if (!test::has_shared_data()) return;
    const auto path = test::shared_data("static/sphere/sphere_pmp.off");
    if (!std::filesystem::exists(path)) return;
    const auto s = io::load_surface(path).surface;
    const auto& c = s.curvature();
    double rms = 0.0;
    for (std::size_t v = 0; v < s.num_vertices(); ++v) {
        const double e1 = c.k1[v] - 1.0, e2 = c.k2[v] - 1.0;
        rms += e1 * e1 + e2 * e2;
    }
    rms = std::sqrt(rms / (2.0 * static_cast<double>(s.num_vertices())));
    // The vertices lie at radius 1 +- 6.5e-4 (data README), which bends the surface on the scale of an edge
    // (~0.03): curvature noise of a few percent is the data's, not the method's. Measured RMS about 0.01.
    CHECK(rms < 0.03);
    // RTSC's feature size on this mesh is 0.0100004 (fact sheet sec. 5): ours samples the same way.
    CHECK(s.feature_size() == doctest::Approx(0.0100004).epsilon(5e-3));
}

TEST_CASE("Regular torus: errors against the closed form, falling under refinement") {
    const double R = 1.0, r = 0.4;
    TorusErrors prev;
    for (const int n : {40, 80, 160}) {
        const StaticSurface s(test::torus(n, 2 * n / 5, R, r));
        const auto c = compute_curvature(s);
        REQUIRE(all_finite(c));
        const auto e = torus_errors(s, c, R, r);
        MESSAGE("torus " << n << "x" << 2 * n / 5 << ": k1 rms " << e.k1_rms << " max " << e.k1_max << ", k2 rms "
                         << e.k2_rms << ", C122 rms " << e.c_rms << " of " << e.c_ref_rms << ", others "
                         << e.others_rms);
        if (n == 160) {
            // Reference figures: k1 RMS relative error 1.1e-4 at 400 x 160 (fact sheet), the method's O(h^2);
            // at 160 x 64 (h 2.5x larger) expect about 6x that, so 1e-3 RMS and 3e-3 max are the bounds.
            CHECK(e.k1_rms < 1e-3);
            CHECK(e.k1_max < 3e-3);
            CHECK(e.k2_rms < 2e-3);
            // The derivative is one order less accurate (it differentiates II estimates): 5% of its RMS.
            CHECK(e.c_rms < 0.05 * e.c_ref_rms);
            CHECK(e.others_rms < 0.05 * e.c_ref_rms);
        }
        if (n > 40) {
            // Second order: halving h should divide the error by about 4; require at least 2.5.
            CHECK(e.k1_rms < prev.k1_rms / 2.5);
            CHECK(e.k2_rms < prev.k2_rms / 2.5);
            CHECK(e.c_rms < prev.c_rms / 1.5);
        }
        prev = e;
    }
}

TEST_CASE("Jittered, randomly triangulated torus: bounded errors") {
    const double R = 1.0, r = 0.4;
    TorusErrors prev;
    for (const int n : {40, 80, 160}) {
        const StaticSurface s(test::jittered_torus(n, 2 * n / 5, R, r));
        const auto c = compute_curvature(s);
        REQUIRE(all_finite(c));
        const auto e = torus_errors(s, c, R, r);
        MESSAGE("jittered torus " << n << ": k1 rms " << e.k1_rms << " max " << e.k1_max << ", k2 rms " << e.k2_rms
                                  << ", C122 rms " << e.c_rms << " of " << e.c_ref_rms);
        // The fact sheet measures about 2% k1 RMS for the fixed method on such meshes (8% with the LDL^T bug);
        // measured here 2.2-2.3% (k1) and 3.6-4.8% (k2, of 1/r) at every size: the irregular triangulation
        // leaves an error that refinement does not remove, so this test bounds it instead of asking it to fall.
        // The cause is the vertex normals, not the fit: Max 1999 normals are only first-order on such meshes
        // (RMS angle 2.2e-2, 1.1e-2, 5.4e-3, 2.7e-3 rad at n = 40..320), and the fit differentiates them over an
        // edge, O(h)/h; with the exact normals the same meshes give k1 RMS 0.69%, 0.30%, 0.14%, 0.08%, falling
        // about linearly. C is noisier still and grows with refinement (it differentiates that error);
        // smoothing over a fixed radius is the remedy: with it the errors do fall (the test after the next).
        CHECK(e.k1_rms < 0.03);
        CHECK(e.k2_rms < 0.06);
        CHECK(e.k1_max < 0.35);
        if (n > 40) CHECK(e.k1_rms < 1.1 * prev.k1_rms);  // does not grow
        prev = e;
    }
}

TEST_CASE("Ellipsoid (1, 0.7, 0.5): k1, k2 from the closed-form mean and Gaussian curvature") {
    const double a = 1.0, b = 0.7, cc = 0.5;
    const StaticSurface s(test::ellipsoid(4, a, b, cc));
    const auto c = compute_curvature(s);
    REQUIRE(all_finite(c));
    double rms1 = 0, rms2 = 0;
    const auto p = s.positions();
    for (std::size_t v = 0; v < p.size(); ++v) {
        const double x = p[v].x, y = p[v].y, z = p[v].z;
        const double q = x * x / std::pow(a, 4) + y * y / std::pow(b, 4) + z * z / std::pow(cc, 4);
        const double abc2 = a * a * b * b * cc * cc;
        const double K = 1.0 / (abc2 * q * q);
        const double H = std::abs(x * x + y * y + z * z - a * a - b * b - cc * cc) / (2.0 * abc2 * std::pow(q, 1.5));
        const double disc = std::sqrt(std::max(0.0, H * H - K));
        const double k1 = H + disc, k2 = H - disc;
        rms1 += std::pow((c.curvature.k1[v] - k1) / k1, 2), rms2 += std::pow((c.curvature.k2[v] - k2) / k2, 2);
    }
    const double np = static_cast<double>(p.size());
    rms1 = std::sqrt(rms1 / np), rms2 = std::sqrt(rms2 / np);
    MESSAGE("ellipsoid: k1 rms rel " << rms1 << ", k2 rms rel " << rms2);
    // A level-4 icosphere stretched by up to 2x: edges ~0.08 with irregular valences (the 12 degree-5 vertices);
    // measured about 1%. 3% bounds it, while a sign or ordering mistake would be of order 100%.
    CHECK(rms1 < 0.03);
    CHECK(rms2 < 0.03);
    // The known point (a, 0, 0): k = (a / c^2, a / b^2) = (4, 2.04); the icosphere has a vertex there.
    for (std::size_t v = 0; v < p.size(); ++v)
        if (std::abs(p[v].x - 1.0f) < 1e-6f) {
            CHECK(c.curvature.k1[v] == doctest::Approx(4.0).epsilon(0.03));
            CHECK(c.curvature.k2[v] == doctest::Approx(1.0 / 0.49).epsilon(0.03));
        }
}

TEST_CASE("Cylinder: k = (1/r, 0), d1 around the axis, C = 0 away from the rims") {
    const double r = 0.5;
    const int nt = 64, nz = 20;
    const StaticSurface s(test::cylinder(nt, nz, r, 1.0));
    const auto c = compute_curvature(s);
    REQUIRE(all_finite(c));
    for (int k = 2; k < nz - 2; ++k)
        for (int i = 0; i < nt; ++i) {
            const std::size_t v = static_cast<std::size_t>(k * nt + i);
            // Max normals on a regular cylinder are exactly radial (symmetry), so II is exact up to float
            // rounding and the chord: the fit sees normal differences of the polygon, 1 - cos(pi/64) ~ 1e-3.
            CHECK(c.curvature.k1[v] == doctest::Approx(1.0 / r).epsilon(2e-3));
            CHECK(std::abs(c.curvature.k2[v]) < 1e-3);
            CHECK(std::abs(c.curvature.d1[v].z) < 1e-3);
            CHECK(c.derivatives.magnitude(v) < 1e-2);
        }
    // Rim vertices are one-sided but finite.
    CHECK(c.curvature.k1[0] > 0.0f);
}

TEST_CASE("Hemisphere with a boundary: finite everywhere, interior close to 1") {
    if (!test::has_shared_data()) return;
    const auto path = test::shared_data("static/sphere/hemisphere_pmp.off");
    if (!std::filesystem::exists(path)) return;
    const auto s = io::load_surface(path).surface;
    const auto c = compute_curvature(s);
    CHECK(all_finite(c));
    int near_one = 0;
    for (std::size_t v = 0; v < s.num_vertices(); ++v)
        if (std::abs(c.curvature.k1[v] - 1.0f) < 0.05f && std::abs(c.curvature.k2[v] - 1.0f) < 0.05f) ++near_one;
    // The 120 boundary vertices see one side only; the rest (~94%) are within 5% of 1.
    CHECK(near_one > static_cast<int>(0.85 * static_cast<double>(s.num_vertices())));
}

TEST_CASE("Degenerate, needle and isolated: finite values and documented flags") {
    mesh::PolygonSoup soup = test::icosphere(2, 1.0f);
    const Index n0 = static_cast<Index>(soup.positions.size());
    // A zero-area face (three collinear points), a repeated-position face, a needle, and an isolated vertex.
    soup.positions.push_back({3, 0, 0});
    soup.positions.push_back({4, 0, 0});
    soup.positions.push_back({5, 0, 0});
    soup.positions.push_back({3, 3, 3});
    soup.positions.push_back({3, 3, 3});
    soup.positions.push_back({3, 4, 3});
    soup.positions.push_back({6, 0, 0});
    soup.positions.push_back({7, 0, 0});
    soup.positions.push_back({6.5f, 1e-6f, 0});
    soup.positions.push_back({9, 9, 9});  // isolated
    const Index a[3] = {n0, n0 + 1, n0 + 2}, b[3] = {n0 + 3, n0 + 4, n0 + 5}, nd[3] = {n0 + 6, n0 + 7, n0 + 8};
    soup.add_polygon(a);
    soup.add_polygon(b);
    soup.add_polygon(nd);
    const StaticSurface s(soup);
    REQUIRE(s.num_vertices() == n0 + 10u);
    const auto c = compute_curvature(s);
    CHECK(all_finite(c));
    CHECK((c.curvature.flags[n0 + 9] & curvature_no_area) != 0);
    CHECK(c.curvature.k1[n0 + 9] == 0.0f);
    CHECK((c.curvature.flags[n0] & curvature_no_area) != 0);
    CHECK(c.curvature.flags[0] == curvature_ok);
    // The sphere part is unaffected.
    CHECK(c.curvature.k1[0] == doctest::Approx(1.0).epsilon(1e-3));
    // Directions stay unit and tangent even where the values are placeholders.
    CHECK(glm::length(c.curvature.d1[n0 + 9]) == doctest::Approx(1.0).epsilon(1e-6));
}

TEST_CASE("Results are identical for 1 and 2 threads") {
    const StaticSurface s(test::jittered_torus(60, 24));
    CurvatureOptions one, two;
    one.threads = 1, two.threads = 2;
    const auto a = compute_curvature(s, one), b = compute_curvature(s, two);
    CHECK(a.curvature.k1 == b.curvature.k1);
    CHECK(a.curvature.k2 == b.curvature.k2);
    CHECK(a.areas.vertex == b.areas.vertex);
    bool same = true;
    for (std::size_t v = 0; v < s.num_vertices(); ++v) same = same && a.derivatives.c[v] == b.derivatives.c[v];
    CHECK(same);
}

TEST_CASE("The curvature cache fills once and follows set_positions") {
    StaticSurface s(test::torus(40, 16));
    const auto& c1 = s.curvature();
    const auto& d1 = s.curvature_derivatives();
    (void)d1;
    const float k_before = c1.k1[0];
    const auto& c2 = s.curvature();
    s.curvature_derivatives();
    s.feature_size();
    CHECK(&c1 == &c2);
    CHECK(s.cache_counts().curvature == 1);
    CHECK(s.cache_counts().derivatives == 1);
    CHECK(s.cache_counts().point_areas == 1);

    std::vector<Vec3> scaled(s.positions().begin(), s.positions().end());
    for (auto& p : scaled) p *= 2.0f;
    s.set_positions(scaled);
    CHECK(s.cache_counts().curvature == 1);  // nothing recomputed until asked
    CHECK(s.curvature().k1[0] == doctest::Approx(0.5 * k_before).epsilon(1e-5));
    CHECK(s.cache_counts().curvature == 2);
    CHECK(s.cache_counts().point_areas == 2);
    CHECK(s.cache_counts().vertex_corners == 1);  // topology did not change
    s.release_curvature();
    s.curvature();
    CHECK(s.cache_counts().curvature == 3);
}

TEST_CASE("Smoothing keeps a sphere's answer and reduces a jittered torus's error") {
    const StaticSurface sphere(test::icosphere(3, 1.0f));
    CurvatureOptions smooth;
    smooth.smoothing_sigma = 2.0f * median_edge_length(sphere);
    const auto cs = compute_curvature(sphere, smooth);
    CHECK(all_finite(cs));
    for (std::size_t v = 0; v < sphere.num_vertices(); ++v) {
        CHECK(cs.curvature.k1[v] == doctest::Approx(1.0).epsilon(1e-4));  // an average of exact values
        CHECK(cs.curvature.k2[v] == doctest::Approx(1.0).epsilon(1e-4));
    }
    const StaticSurface t(test::jittered_torus(80, 32));
    const auto raw = torus_errors(t, compute_curvature(t), 1.0, 0.4);
    CurvatureOptions o;
    o.smoothing_sigma = median_edge_length(t);
    const auto sm = torus_errors(t, compute_curvature(t, o), 1.0, 0.4);
    MESSAGE("jittered torus k1 rms: raw " << raw.k1_rms << ", smoothed " << sm.k1_rms);
    CHECK(sm.k1_rms < raw.k1_rms);
    CHECK(sm.c_rms < raw.c_rms);
}

TEST_CASE("View terms: sphere kr = 1/r, torus seen along its axis kr = 1/r") {
    const StaticSurface sphere(test::icosphere(3, 1.0f));
    const auto vt = sphere.view_terms(Vec3(0, 0, 3));
    for (std::size_t v = 0; v < sphere.num_vertices(); ++v) {
        CHECK(vt.kr[v] == doctest::Approx(1.0).epsilon(1e-4));  // umbilic: every direction
        // tau_r = 0 on an umbilic, and C is noise (< 1e-2, see the icosphere test).
        CHECK(std::abs(vt.dwkr[v]) < 1e-2);
        const Vec3 p = sphere.positions()[v];
        CHECK(vt.ndotv[v] == doctest::Approx(glm::dot(p, glm::normalize(Vec3(0, 0, 3) - p))).epsilon(1e-4));
    }
    const StaticSurface torus(test::torus(160, 64));
    const auto tt = torus.view_terms(Vec3(0, 0, 5));
    double max_err = 0.0;
    for (std::size_t v = 0; v < torus.num_vertices(); ++v) {
        const float s2 = 1.0f - tt.ndotv[v] * tt.ndotv[v];
        if (s2 < 1e-4f) continue;  // w ill-conditioned where v is along the normal
        max_err = std::max(max_err, std::abs(tt.kr[v] - 2.5) / 2.5);
    }
    // v lies in the meridian plane, so w is the tube direction d1 and kr = k1 = 1/r: k1's error bound (3e-3),
    // plus the small tilt of the estimated d1 out of that plane.
    CHECK(max_err < 5e-3);
}

TEST_CASE("Dw kr on a torus matches a finite difference of the closed-form kr along w") {
    const double R = 1.0, r = 0.4;
    const DVec3 eye(2.0, -1.5, 2.5);
    // Closed-form kr at (u, v) for the fixed eye: w = tangent projection of normalize(eye - p),
    // kr = (1/r) (w.e_v)^2 + (cos v / rho) (w.e_u)^2 with e_v the tube direction.
    struct Local {
        DVec3 p, n, eu, ev;
        double rho;
    };
    const auto local = [&](double u, double v) {
        Local l;
        l.rho = R + r * std::cos(v);
        l.p = DVec3(l.rho * std::cos(u), l.rho * std::sin(u), r * std::sin(v));
        l.n = DVec3(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
        l.eu = DVec3(-std::sin(u), std::cos(u), 0.0);
        l.ev = DVec3(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v));
        return l;
    };
    const auto w_at = [&](const Local& l) {
        const DVec3 view = glm::normalize(eye - l.p);
        return glm::normalize(view - glm::dot(l.n, view) * l.n);
    };
    const auto kr_at = [&](double u, double v) {
        const Local l = local(u, v);
        const DVec3 w = w_at(l);
        return glm::dot(w, l.ev) * glm::dot(w, l.ev) / r + std::cos(v) / l.rho * glm::dot(w, l.eu) * glm::dot(w, l.eu);
    };
    const StaticSurface s(test::torus(160, 64, R, r));
    const auto vt = s.view_terms(Vec3(eye));
    double err2 = 0.0, ref2 = 0.0;
    int used = 0;
    for (std::size_t i = 0; i < s.num_vertices(); ++i) {
        const int iu = static_cast<int>(i) / 64, iv = static_cast<int>(i) % 64;
        const double u = 2.0 * std::numbers::pi * iu / 160, v = 2.0 * std::numbers::pi * iv / 64;
        const Local l = local(u, v);
        const double c = glm::dot(l.n, glm::normalize(eye - l.p));
        // Away from the contour (cot theta blows up) and from views along the normal (w undefined).
        if (std::abs(c) < 0.3 || std::abs(c) > 0.95) continue;
        const DVec3 w = w_at(l);
        const double h = 1e-4;  // a step along w on the surface: du = h w.e_u / rho, dv = h w.e_v / r
        const double du = h * glm::dot(w, l.eu) / l.rho, dv = h * glm::dot(w, l.ev) / r;
        const double ref = (kr_at(u + du, v + dv) - kr_at(u - du, v - dv)) / (2.0 * h);
        err2 += std::pow(vt.dwkr[i] - ref, 2), ref2 += ref * ref, ++used;
    }
    const double rel = std::sqrt(err2 / ref2);
    MESSAGE("Dw kr: " << used << " vertices, RMS error / RMS value " << rel);
    REQUIRE(used > 1000);
    // Measured 0.24%: C is 0.4% accurate at this size (the regular torus test), the finite difference O(h^2)
    // ~ 1e-8. 1% leaves room for that and is far below a sign or factor-of-2 mistake in either term (>= 30%).
    CHECK(rel < 0.01);
}

TEST_CASE("Cores take non-manifold flat arrays: an edge shared by three faces") {
    // OpenMesh refuses such faces, but the cores run on any triangle array.
    const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0.2f}, {0.5f, 0, 1}};
    const std::vector<Triangle> t = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    const auto vc = build_vertex_corners(p.size(), t);
    std::vector<Vec3> n(p.size());
    vertex_normals_max1999(p, t, vc, n);
    PointAreas areas;
    compute_point_areas(p, t, vc, areas);
    PrincipalCurvatures curv;
    compute_principal_curvatures(p, n, t, vc, areas, curv);
    CurvatureDerivatives deriv;
    compute_curvature_derivatives(p, n, t, vc, areas, curv, deriv);
    for (std::size_t v = 0; v < p.size(); ++v) {
        CHECK(std::isfinite(curv.k1[v]));
        CHECK(std::isfinite(curv.k2[v]));
        CHECK(curv.k1[v] >= curv.k2[v]);
        for (float x : deriv.c[v]) CHECK(std::isfinite(x));
    }
}

TEST_CASE("compute_curvature uses only the Surface concept") {
    struct Minimal {  // exactly the three accessors
        std::span<const Vec3> p, n;
        std::span<const Triangle> t;
        std::span<const Vec3> positions() const { return p; }
        std::span<const Vec3> normals() const { return n; }
        std::span<const Triangle> triangles() const { return t; }
    };
    static_assert(Surface<Minimal>);
    const StaticSurface s(test::icosphere(2, 1.0f));
    const Minimal m{s.positions(), s.normals(), s.triangles()};
    const auto c = compute_curvature(m);
    CHECK(c.curvature.k1 == s.curvature().k1);
}

TEST_CASE("Feature size is RTSC's, from curvature, and deterministic") {
    const StaticSurface s(test::icosphere(3, 2.0f));
    // |k| = 0.5 everywhere: 0.01 / 0.5 = 0.02, below the cap 0.05 * 2 = 0.1.
    CHECK(s.feature_size() == doctest::Approx(0.02).epsilon(1e-3));
    const StaticSurface again(test::icosphere(3, 2.0f));
    CHECK(again.feature_size() == s.feature_size());
}

TEST_CASE("Jittered torus smoothed over a fixed radius: the errors fall under refinement") {
    // The raw estimate on this mesh has an error that refinement does not remove (above: first-order normals,
    // differentiated over an edge). Smoothing over a radius fixed on the surface (sigma = 0.04, a tenth of the
    // tube radius) averages that error over ever more vertices as h falls, while its own bias (of order
    // sigma^2 k'') stays below it: measured k1 RMS 2.3%, 1.6%, 0.68% (and 0.42% at n = 320), k2 4.6%, 2.0%,
    // 0.83%, C122 17%, 7.7%, 3.7% of its RMS. Each halving of h must cut every error by at least 20% (measured
    // 31-60%), and at n = 160 k1 and k2 must be under 1% and 1.2%.
    const double R = 1.0, r = 0.4;
    TorusErrors prev;
    for (const int n : {40, 80, 160}) {
        const StaticSurface t(test::jittered_torus(n, 2 * n / 5, R, r));
        CurvatureOptions o;
        o.smoothing_sigma = 0.04f;
        const auto e = torus_errors(t, compute_curvature(t, o), R, r);
        MESSAGE("jittered torus " << n << ", sigma 0.04: k1 rms " << e.k1_rms << ", k2 rms " << e.k2_rms
                                  << ", C122 rms " << e.c_rms << " of " << e.c_ref_rms);
        if (n > 40) {
            CHECK(e.k1_rms < 0.8 * prev.k1_rms);
            CHECK(e.k2_rms < 0.8 * prev.k2_rms);
            CHECK(e.c_rms < 0.8 * prev.c_rms);
        }
        if (n == 160) {
            CHECK(e.k1_rms < 0.01);
            CHECK(e.k2_rms < 0.012);
        }
        prev = e;
    }
}
