// The compact copy of the sign pass's inputs (surface/compact_geometry.hpp) and the sign pass that reads it
// (contour/sign_pass.hpp): every vertex's byte is the one the float inputs' exact per-vertex terms give, on real
// meshes, on inputs made to sit at the edge of every band, and on hostile values; the surface's cache policy; and
// the frame path's lines with and without the copy.

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/compact_geometry.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// Raw per-vertex inputs (what a SignPassInput points at) with their compact copy.
struct RawInputs {
    std::vector<Vec3> p, n;
    PrincipalCurvatures curv;
    CurvatureDerivatives deriv;
    CompactViewGeometry compact;

    void resize(std::size_t nv) {
        p.resize(nv), n.resize(nv);
        curv.k1.resize(nv), curv.k2.resize(nv), curv.d1.resize(nv), curv.d2.resize(nv), curv.flags.resize(nv);
        deriv.c.assign(nv, {0.0f, 0.0f, 0.0f, 0.0f});
    }
    void finish() { make_compact_view_geometry(p, n, &curv, compact); }
    SignPassInput input(const Vec3& eye, bool kr) const {
        SignPassInput in{p, n, kr ? &curv : nullptr, kr ? &deriv : nullptr, eye};
        in.compact = &compact;
        return in;
    }
};

/// Each compact loop the CPU runs, over all of [0, n), against exact_sign_byte at every vertex; returns the number
/// of vertices that differ (every loop, summed) and counts the loops run in `loops`.
std::size_t compact_differences(const SignPassInput& in, int& loops) {
    const std::size_t nv = in.positions.size();
    std::size_t differ = 0;
    const auto check = [&](const std::vector<std::uint8_t>& bits) {
        for (std::size_t v = 0; v < nv; ++v) differ += bits[v] != detail::exact_sign_byte(in, v);
    };
    // The dispatching pass (the widest loop, then the tail).
    std::vector<std::uint8_t> bits(nv, 0xee);
    sign_pass(in, bits, 1);
    check(bits);
    ++loops;
#if ZAHIR_HAS_AVX2_PATH
    const bool kr = in.curvature != nullptr;
    if (!detail::compact_applies(in, kr)) return differ;  // the pass reads the floats (checked above)
    // One loop over all of [0, n) (`run` returns where it stopped), the rest from the exact terms.
    const auto check_loop = [&](auto run) {
        std::vector<std::uint8_t> b(nv, 0xee);
        for (std::size_t v = run(b.data()); v < nv; ++v) b[v] = detail::exact_sign_byte(in, v);
        check(b);
        ++loops;
    };
    if (simd::cpu_has_avx2_fma())
        check_loop([&](std::uint8_t* b) {
            return kr ? detail::sign_block_compact8<true>(in, b, 0, nv)
                      : detail::sign_block_compact8<false>(in, b, 0, nv);
        });
    if (simd::cpu_has_avx512())
        check_loop([&](std::uint8_t* b) {
            return kr ? detail::sign_block_compact16<true>(in, b, 0, nv)
                      : detail::sign_block_compact16<false>(in, b, 0, nv);
        });
#endif
    return differ;
}

/// Vertices whose n.v and kr sin^2 theta are made to sit within a random 1e-8 .. 1e-2 of zero (relative) for
/// the eye `eye`: the compact loop's bands (1e-5 relative plus the quantisation) and sign_block8's (1e-4) are
/// crossed at many vertices, from both sides.
RawInputs near_zero_inputs(std::size_t nv, const Vec3& eye, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> box(-1.0f, 1.0f), exponent(-8.0f, -2.0f), unit01(0.0f, 1.0f);
    const auto random_unit = [&] {
        for (;;) {
            const Vec3 v(box(rng), box(rng), box(rng));
            if (glm::length(v) > 0.1f && glm::length(v) < 1.0f) return glm::normalize(v);
        }
    };
    const auto signed_small = [&] { return (unit01(rng) < 0.5f ? -1.0f : 1.0f) * std::pow(10.0f, exponent(rng)); };
    RawInputs r;
    r.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
        r.p[i] = Vec3(box(rng), box(rng), box(rng));
        const Vec3 view = glm::normalize(eye - r.p[i]);
        const Vec3 u = glm::normalize(glm::cross(view, random_unit()));  // tangent to the view
        r.n[i] = glm::normalize(u + signed_small() * view);              // n.v ~ that small number
        const Vec3 d1 = glm::normalize(glm::cross(r.n[i], random_unit()));
        r.curv.d1[i] = d1;
        r.curv.d2[i] = glm::cross(r.n[i], d1);
        const float a = glm::dot(d1, eye - r.p[i]), b = glm::dot(r.curv.d2[i], eye - r.p[i]);
        const float k1 = 0.5f + 3.0f * unit01(rng);
        // k1 a^2 + k2 b^2 = k1 a^2 * (that small number): kr on the edge of its band.
        r.curv.k1[i] = k1;
        r.curv.k2[i] = b * b > 1e-12f ? -k1 * a * a * (1.0f + signed_small()) / (b * b) : -k1;
    }
    r.finish();
    return r;
}

}  // namespace

TEST_CASE("Compact sign pass: every vertex's byte is the float inputs' exact byte on a torus, Spot and a bump") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface torus(test::torus(96, 64)), jittered(test::jittered_torus(80, 50));
    const StaticSurface bump(test::gaussian_bump(60, 0.3f, 0.25f));
    int loops = 0;
    for (const StaticSurface* s : {&torus, &jittered, &loaded.surface, &bump}) {
        CompactViewGeometry g;
        make_compact_view_geometry(s->positions(), s->normals(), &s->curvature(), g);
        const auto b = s->bounding_sphere();
        const auto p = s->positions();
        const auto n = s->normals();
        std::vector<Vec3> eyes;
        for (int k = 0; k < 6; ++k) {
            const float a = 0.9f * static_cast<float>(k) + 0.3f;
            const Vec3 dir = glm::normalize(Vec3(std::cos(a), std::sin(a), 0.6f - 0.25f * static_cast<float>(k)));
            eyes.push_back(b.center + (2.5f + 0.4f * static_cast<float>(k)) * b.radius * dir);
        }
        eyes.push_back(p[17]);                                         // on a vertex: |eye - p| = 0 there
        eyes.push_back(p[101] + 2.0f * b.radius * n[101]);             // along a normal: sin theta = 0
        eyes.push_back(p[333] + 1e-3f * b.radius * n[333]);            // almost on the surface
        eyes.push_back(b.center + Vec3(1e4f * b.radius, 0.0f, 0.0f));  // far away
        for (const bool kr : {false, true}) {
            for (const Vec3& eye : eyes) {
                SignPassInput in{p, n, kr ? &s->curvature() : nullptr, kr ? &s->curvature_derivatives() : nullptr, eye};
                in.compact = &g;
                CHECK(compact_differences(in, loops) == 0);
            }
        }
    }
    MESSAGE("compact loops checked: " << loops);
    CHECK(loops >= 80);  // 4 meshes x 10 eyes x 2 with the dispatching pass alone
}

TEST_CASE("Compact sign pass: inputs on the edge of every band give the exact bytes (200k vertices, 5 eyes)") {
    // Made so that n.v and kr sin^2 theta are within 1e-8 .. 1e-2 of zero relative to their scale, both signs:
    // most vertices fall on one side or the other of the compact loop's band, and those the quantisation could
    // flip must be handed to the exact terms. One differing byte fails.
    int loops = 0;
    const Vec3 eyes[] = {Vec3(3.0f, 0.5f, 1.0f), Vec3(0.0f, 0.0f, 1.5f), Vec3(-40.0f, 7.0f, 3.0f),
                         Vec3(0.3f, -0.2f, 0.1f), Vec3(1e3f, 1e3f, -1e3f)};
    std::uint32_t seed = 11;
    for (const Vec3& eye : eyes) {
        const RawInputs r = near_zero_inputs(40000, eye, seed++);
        for (const bool kr : {false, true}) {
            const SignPassInput in = r.input(eye, kr);
            CHECK(compact_differences(in, loops) == 0);
            // sign_block8 and the 4-wide loop on the same inputs (their band is 1e-4).
            SignPassInput plain = in;
            plain.compact = nullptr;
            std::vector<std::uint8_t> bits(r.p.size());
            sign_pass(plain, bits, 1);
            std::size_t differ = 0, kr_positive = 0;
            for (std::size_t v = 0; v < r.p.size(); ++v) {
                differ += bits[v] != detail::exact_sign_byte(plain, v);
                kr_positive += (bits[v] & sign_bits::kr_sin2_nonnegative) != 0;
            }
            CHECK(differ == 0);
            if (kr) CHECK((kr_positive > 10000 && kr_positive < 30000));  // both signs, about evenly
        }
    }
    CHECK(loops >= 10);
}

TEST_CASE("Compact sign pass: hostile values are decided from the floats (NaN, zero and long normals, huge k)") {
    RawInputs r = near_zero_inputs(1000, Vec3(2.0f, 1.0f, 0.5f), 5);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    r.p[3] = Vec3(nan, 0.0f, 0.0f);
    r.p[4] = Vec3(inf, 1.0f, 0.0f);
    r.n[5] = Vec3(0.0f);
    r.n[6] = Vec3(2.0f, 0.0f, 0.0f);     // not unit
    r.n[7] = Vec3(1.0004f, 0.0f, 0.0f);  // within 1e-3 of unit length, but a component over 1
    r.curv.k1[8] = 1e30f, r.curv.k2[8] = -1e30f;
    r.curv.k1[9] = nan;
    r.curv.k1[10] = 0.0f, r.curv.k2[10] = 0.0f;  // flat: kr = 0
    r.curv.d1[11] = Vec3(0.0f);
    r.finish();
    const auto& g0 = r.compact.geometry[0];
    CHECK((g0.nx[3] == 0 && g0.ny[3] == 0 && g0.nz[3] == 0));
    CHECK(g0.nx[6] == 0);
    CHECK(r.compact.geometry[0].nx[7] == 0);
    int loops = 0;
    for (const bool kr : {false, true})
        for (const Vec3& eye : {Vec3(2.0f, 1.0f, 0.5f), r.p[20], Vec3(nan, 0.0f, 0.0f), Vec3(0.0f, 0.0f, 1e30f)})
            CHECK(compact_differences(r.input(eye, kr), loops) == 0);
    CHECK(loops >= 8);
    // A finite position near the float range stretches the grid over 1e34 per step, where the float terms
    // themselves overflow (|eye - p|^2): the pass then reads the floats, and agrees with them.
    RawInputs stretched = near_zero_inputs(1000, Vec3(2.0f, 1.0f, 0.5f), 6);
    stretched.p[12] = Vec3(3e38f, -3e38f, 3e38f);
    stretched.finish();
    CHECK_FALSE(detail::compact_applies(stretched.input(Vec3(2.0f, 1.0f, 0.5f), true), true));
    CHECK(compact_differences(stretched.input(Vec3(2.0f, 1.0f, 0.5f), true), loops) == 0);
    // An eye past 1e18 from the model: the same.
    CHECK_FALSE(detail::compact_applies(r.input(Vec3(0.0f, 0.0f, 1e30f), true), true));
    CHECK(detail::compact_applies(r.input(Vec3(0.0f, 0.0f, 1e3f), true), true));
    // No vertices at all, and a single point (a zero extent).
    RawInputs empty;
    empty.finish();
    std::vector<std::uint8_t> none;
    sign_pass(empty.input(Vec3(1.0f), true), none, 1);
    RawInputs one = near_zero_inputs(1, Vec3(1.0f, 2.0f, 3.0f), 9);
    CHECK(one.compact.step > 0.0f);
    CHECK(compact_differences(one.input(Vec3(1.0f, 2.0f, 3.0f), true), loops) == 0);
}

TEST_CASE("Compact geometry: what is stored is within half a step and 0.5 / 32767 of the floats") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface& s = loaded.surface;
    CompactViewGeometry g;
    make_compact_view_geometry(s.positions(), s.normals(), &s.curvature(), g);
    REQUIRE(g.vertices == s.num_vertices());
    REQUIRE(g.geometry.size() == (s.num_vertices() + 15) / 16);
    REQUIRE(g.curvature.size() == g.geometry.size());
    double worst_p = 0.0, worst_n = 0.0, worst_a = 0.0;
    for (std::size_t i = 0; i < s.num_vertices(); ++i) {
        const auto& b = g.geometry[i / 16];
        const auto& c = g.curvature[i / 16];
        const std::size_t j = i % 16;
        const std::int16_t q[3] = {b.px[j], b.py[j], b.pz[j]}, m[3] = {b.nx[j], b.ny[j], b.nz[j]};
        const std::int16_t a[3] = {c.ax[j], c.ay[j], c.az[j]};
        for (int k = 0; k < 3; ++k) {
            const double back = static_cast<double>(g.origin[k]) + q[k] * static_cast<double>(g.step);
            worst_p = std::max(worst_p, std::abs(back - s.positions()[i][k]) / g.step);
            worst_n = std::max(worst_n, std::abs(m[k] / 32767.0 - s.normals()[i][k]) * 32767.0);
            worst_a = std::max(worst_a, std::abs(a[k] / 32767.0 - s.curvature().d1[i][k]) * 32767.0);
        }
        CHECK(c.k1[j] == s.curvature().k1[i]);
        CHECK(c.k2[j] == s.curvature().k2[i]);
    }
    // Half a step (plus the float rounding of the stored origin and step, ~1e-3 steps at most here).
    CHECK(worst_p <= 0.501);
    CHECK(worst_n <= 0.501);
    CHECK(worst_a <= 0.501);
    // The grid spans the model: the step is the largest offset from the box centre over 32766.
    const auto bs = s.bounding_sphere();
    CHECK(g.step <= 2.0f * bs.radius / 32766.0f);
    CHECK(g.step > 0.3f * bs.radius / 32766.0f);
}

TEST_CASE("Surface cache: the compact copy is made at the second request and dropped when the geometry changes") {
    StaticSurface s(test::torus(40, 30));
    CHECK(s.still_view_geometry(true) == nullptr);  // a first frame: nothing made
    const CompactViewGeometry* g = s.still_view_geometry(true);
    REQUIRE(g != nullptr);
    const float step = g->step;
    CHECK(g->has_curvature());
    CHECK(g->vertices == s.num_vertices());
    CHECK(s.still_view_geometry(true) == g);
    CHECK(s.still_view_geometry(false) == g);  // one with curvature serves a pass without it
    CHECK(s.cache_counts().compact == 1);
    // A new shape: the copy is stale, and is made again only at the second request.
    std::vector<Vec3> moved(s.positions().begin(), s.positions().end());
    for (Vec3& p : moved) p *= 1.5f;
    s.set_positions(moved);
    CHECK(s.still_view_geometry(false) == nullptr);
    const CompactViewGeometry* h = s.still_view_geometry(false);
    REQUIRE(h != nullptr);
    CHECK_FALSE(h->has_curvature());
    CHECK(s.cache_counts().compact == 2);
    CHECK(h->step == doctest::Approx(1.5 * step).epsilon(1e-5));  // made from the new positions
    // Asked with curvature now: remade with it.
    const CompactViewGeometry* k = s.still_view_geometry(true);
    REQUIRE(k != nullptr);
    CHECK(k->has_curvature());
    CHECK(s.cache_counts().compact == 3);
}

TEST_CASE("Frame path: the lines from the compact copy are those of the float inputs, bit for bit") {
    // The first frame of a surface reads the floats, later ones the copy; a fresh surface per frame never
    // makes one. The lines must be identical.
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface torus(test::torus(96, 64));
    std::size_t points = 0;
    for (const StaticSurface* s : {&torus, &loaded.surface}) {
        const float fs = s->feature_size();
        const FrameExtractor<> frame(
            {Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs}, SuggestiveHighlight{fs}});
        (void)s->still_view_geometry(true);
        REQUIRE(s->still_view_geometry(true) != nullptr);  // from now on every frame reads the copy
        const StaticSurface fresh = *s;                    // copies keep the cache: drop it by a "new" geometry
        const auto b = s->bounding_sphere();
        for (int k = 0; k < 5; ++k) {
            const float a = 1.1f * static_cast<float>(k);
            const LineView view{b.center + 3.0f * b.radius * glm::normalize(Vec3(std::cos(a), std::sin(a), 0.4f)), {}};
            StaticSurface plain(fresh);
            plain.set_positions(std::vector<Vec3>(s->positions().begin(), s->positions().end()));
            const auto made = plain.cache_counts().compact;
            const auto from_copy = frame.extract(*s, view);
            const auto from_floats = frame.extract(plain, view);
            CHECK(plain.cache_counts().compact == made);  // its one frame read the floats
            REQUIRE(from_copy.size() == from_floats.size());
            for (std::size_t f = 0; f < from_copy.size(); ++f) {
                REQUIRE(from_copy[f].size() == from_floats[f].size());
                for (std::size_t i = 0; i < from_copy[f].size(); ++i) {
                    REQUIRE(from_copy[f][i].points.size() == from_floats[f][i].points.size());
                    CHECK(from_copy[f][i].closed == from_floats[f][i].closed);
                    for (std::size_t j = 0; j < from_copy[f][i].points.size(); ++j) {
                        const LinePoint &p = from_copy[f][i].points[j], &q = from_floats[f][i].points[j];
                        CHECK(p.edge == q.edge);
                        CHECK(p.face == q.face);
                        CHECK(p.position == q.position);
                        CHECK(p.value == q.value);
                        CHECK(p.test == q.test);
                    }
                    points += from_copy[f][i].points.size();
                }
            }
        }
    }
    CHECK(points > 3000);
}
