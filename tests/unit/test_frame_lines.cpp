// The frame path (contour/extractor.hpp's FrameExtractor, contour/sign_pass.hpp) against the generic one: the
// same polylines for silhouettes, locally visible silhouettes, suggestive contours and highlights on a torus, a
// sphere and Spot, from several eyes; the sign pass against the exact per-vertex signs.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/core/simd.hpp"
#include "zahir/io/load.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

std::vector<LineView> eyes_around(const StaticSurface& s) {
    const auto b = s.bounding_sphere();
    std::vector<LineView> out;
    for (int k = 0; k < 6; ++k) {
        const float a = 0.9f * static_cast<float>(k) + 0.3f;
        const Vec3 dir = glm::normalize(Vec3(std::cos(a), std::sin(a), 0.6f - 0.25f * static_cast<float>(k)));
        out.push_back({b.center + (2.5f + 0.4f * static_cast<float>(k)) * b.radius * dir, {}});
    }
    return out;
}

/// Every family of the frame path against ContourExtractor on the full curvature view terms, for each eye.
/// Returns the number of points compared per family, so the caller can check the comparison is not vacuous.
std::vector<std::size_t> compare_frame_with_generic(const StaticSurface& s) {
    const float fs = s.feature_size();
    const float tol = 1e-6f * s.bounding_sphere().radius;
    const FrameExtractor<> frame(
        {Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs}, SuggestiveHighlight{fs}});
    std::vector<std::size_t> points(4, 0);
    for (const LineView& view : eyes_around(s)) {
        const ViewTerms terms = s.view_terms(view.eye);
        const auto fast = frame.extract(s, view);
        REQUIRE(fast.size() == 4);
        const std::vector<Polyline> generic[4] = {
            ContourExtractor<Silhouette>().extract(s, view, terms),
            ContourExtractor<LocallyVisibleSilhouette>().extract(s, view, terms),
            ContourExtractor<SuggestiveContour>(SuggestiveContour{fs}).extract(s, view, terms),
            ContourExtractor<SuggestiveHighlight>(SuggestiveHighlight{fs}).extract(s, view, terms),
        };
        for (int k = 0; k < 4; ++k) {
            CAPTURE(k);
            test::check_same_lines(fast[static_cast<std::size_t>(k)], generic[k], tol);
            points[static_cast<std::size_t>(k)] += count_points(generic[k]);
        }
        // The single-family path (ContourExtractor without view terms) is the frame path too.
        test::check_same_lines(ContourExtractor<SuggestiveContour>(SuggestiveContour{fs}).extract(s, view), generic[2],
                               tol);
    }
    return points;
}

/// The same lines exactly (every field of every point bitwise equal).
void check_identical_lines(const std::vector<Polyline>& a, const std::vector<Polyline>& b) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].closed == b[i].closed);
        REQUIRE(a[i].points.size() == b[i].points.size());
        for (std::size_t j = 0; j < a[i].points.size(); ++j) {
            const LinePoint &p = a[i].points[j], &q = b[i].points[j];
            CHECK(p.edge == q.edge);
            CHECK(p.face == q.face);
            CHECK(p.position == q.position);
            CHECK(p.normal == q.normal);
            CHECK(p.value == q.value);
            CHECK(p.test == q.test);
            CHECK(p.ndotv == q.ndotv);
            CHECK(p.depth == q.depth);
        }
    }
}

/// A reference chaining written directly on the mesh topology (the walk before the compact per-frame records:
/// neighbour faces from face_neighbors, their vertices from triangles, a visited flag per face), for one family
/// given its per-vertex values, tests (empty: none) and n.v. The library's chaining must give these lines.
std::vector<Polyline> reference_chain(const StaticSurface& s, const LineView& view, LineFamily family,
                                      const std::vector<float>& value, const std::vector<float>& test,
                                      const std::vector<float>& ndotv, bool cull) {
    const auto tri = s.triangles();
    const auto nb = s.face_neighbors();
    const auto pos = s.positions();
    const auto nrm = s.normals();
    const auto mask = [&](std::size_t f) -> int {
        const Triangle& t = tri[f];
        const bool p0 = value[t[0]] >= 0.0f, p1 = value[t[1]] >= 0.0f, p2 = value[t[2]] >= 0.0f;
        if (p0 == p1 && p1 == p2) return 0;
        if (cull && !(ndotv[t[0]] > 0.0f || ndotv[t[1]] > 0.0f || ndotv[t[2]] > 0.0f)) return 0;
        return int(p0 != p1) | int(p1 != p2) << 1 | int(p2 != p0) << 2;
    };
    const auto other = [&](std::size_t f, int e) {
        for (int j = 0; j < 3; ++j)
            if (j != e && (mask(f) >> j & 1)) return j;
        return -1;
    };
    const auto point = [&](std::size_t f, int e) {
        Index a = tri[f][static_cast<std::size_t>(e)], b = tri[f][static_cast<std::size_t>((e + 1) % 3)];
        if (a > b) std::swap(a, b);
        const float t = std::clamp(static_cast<float>(LinearCrossing{}(value[a], value[b])), 0.0f, 1.0f);
        LinePoint p;
        p.edge = {a, b};
        p.t = t;
        p.face = static_cast<Index>(f);
        p.position = pos[a] + t * (pos[b] - pos[a]);
        const Vec3 n = nrm[a] + t * (nrm[b] - nrm[a]);
        p.normal = glm::length(n) > 0.0f ? n / glm::length(n) : nrm[a];
        p.value = value[a] + t * (value[b] - value[a]);
        p.test = test.empty() ? 0.0f : test[a] + t * (test[b] - test[a]);
        p.ndotv = ndotv[a] + t * (ndotv[b] - ndotv[a]);
        p.depth = glm::distance(view.eye, p.position);
        return p;
    };
    std::vector<std::uint8_t> visited(tri.size(), 0);
    const auto walk = [&](std::size_t start, int e, std::vector<LinePoint>& out) {
        std::size_t f = start;
        for (;;) {
            out.push_back(point(f, e));
            const Index g = nb[f][static_cast<std::size_t>(e)];
            if (g == invalid_index || !mask(g)) return false;
            if (g == start) return true;
            if (visited[g]) return false;
            const Index a = tri[f][static_cast<std::size_t>(e)], b = tri[f][static_cast<std::size_t>((e + 1) % 3)];
            int j = 0;
            while (j < 3 &&
                   !((tri[g][static_cast<std::size_t>(j)] == a && tri[g][static_cast<std::size_t>((j + 1) % 3)] == b) ||
                     (tri[g][static_cast<std::size_t>(j)] == b && tri[g][static_cast<std::size_t>((j + 1) % 3)] == a)))
                ++j;
            if (j == 3 || !(mask(g) >> j & 1)) return false;
            visited[g] = 1;
            const int next = other(g, j);
            if (next < 0) return false;
            f = g;
            e = next;
        }
    };
    std::vector<Polyline> lines;
    for (std::size_t f = 0; f < tri.size(); ++f) {
        if (!mask(f) || visited[f]) continue;
        visited[f] = 1;
        const int ea = other(f, -1), eb = other(f, ea);
        Polyline line{family, false, {}};
        if (walk(f, eb, line.points)) {
            line.closed = true;
        } else {
            std::vector<LinePoint> back;
            walk(f, ea, back);
            line.points.insert(line.points.begin(), back.rbegin(), back.rend());
        }
        if (!test.empty()) detail::split_by_test(std::move(line), lines);
        else lines.push_back(std::move(line));
    }
    return lines;
}

/// The frame path's silhouettes and suggestive contours against reference_chain on the full view terms, for
/// each eye; returns the points compared.
std::size_t compare_with_reference(const StaticSurface& s) {
    const float fs = s.feature_size();
    const SuggestiveContour sc{fs};
    // The reference walks the whole zero set and trims after: compare with the chaining that does the same (the
    // skip of faces the test drops whole gives the same segments, possibly walked from the other end: see
    // test_dropped_faces.cpp).
    FrameExtractor<> frame({Silhouette{}, sc});
    frame.skip_dropped_faces(false);
    std::size_t points = 0;
    for (const LineView& view : eyes_around(s)) {
        const ViewTerms terms = s.view_terms(view.eye);
        std::vector<float> value(terms.ndotv.size()), test(terms.ndotv.size());
        sc.values(s, terms, std::span<float>(value));
        sc.tests(s, terms, std::span<float>(test));
        const auto fast = frame.extract(s, view);
        const auto sil = reference_chain(s, view, LineFamily::silhouette, terms.ndotv, {}, terms.ndotv, false);
        const auto sug = reference_chain(s, view, LineFamily::suggestive, value, test, terms.ndotv, true);
        check_identical_lines(fast[0], sil);
        check_identical_lines(fast[1], sug);
        points += count_points(sil) + count_points(sug);
    }
    return points;
}

/// The soup with its vertices and polygons in a random order (a fixed seed): no locality for the chaining to use.
mesh::PolygonSoup shuffled(const mesh::PolygonSoup& in, unsigned seed) {
    std::mt19937 rng(seed);
    const std::size_t nv = in.positions.size(), np = in.num_polygons();
    std::vector<Index> vperm(nv), fperm(np);
    std::iota(vperm.begin(), vperm.end(), Index{0});
    std::iota(fperm.begin(), fperm.end(), Index{0});
    std::shuffle(vperm.begin(), vperm.end(), rng);
    std::shuffle(fperm.begin(), fperm.end(), rng);
    mesh::PolygonSoup out;
    out.positions.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) out.positions[vperm[v]] = in.positions[v];
    for (const Index f : fperm) {
        for (Index c = in.offsets[f]; c < in.offsets[f + 1]; ++c)
            out.corner_vertex.push_back(vperm[in.corner_vertex[c]]);
        out.offsets.push_back(static_cast<Index>(out.corner_vertex.size()));
    }
    return out;
}

/// The soup without every `step`-th polygon: holes, so lines end at boundary edges.
mesh::PolygonSoup with_holes(const mesh::PolygonSoup& in, std::size_t step) {
    mesh::PolygonSoup out;
    out.positions = in.positions;
    for (std::size_t f = 0; f < in.num_polygons(); ++f) {
        if (f % step == 0) continue;
        for (Index c = in.offsets[f]; c < in.offsets[f + 1]; ++c) out.corner_vertex.push_back(in.corner_vertex[c]);
        out.offsets.push_back(static_cast<Index>(out.corner_vertex.size()));
    }
    return out;
}

}  // namespace

TEST_CASE("Frame path: the same lines as the generic path on a torus, every family, six eyes") {
    const StaticSurface s(test::torus(96, 64));
    const auto points = compare_frame_with_generic(s);
    // A torus has silhouettes from every eye and suggestive contours on its inner, saddle-shaped part.
    CHECK(points[0] > 500);
    CHECK(points[1] > 200);
    CHECK(points[2] > 50);
}

TEST_CASE("Frame path: the same lines as the generic path on a sphere (silhouettes only, no suggestive lines)") {
    const StaticSurface s(test::icosphere(4));
    const auto points = compare_frame_with_generic(s);
    CHECK(points[0] > 500);
    CHECK(points[2] == 0);  // kr > 0 everywhere on a sphere
}

TEST_CASE("Frame path: the same lines as the generic path on Spot") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const auto points = compare_frame_with_generic(loaded.surface);
    CHECK(points[0] > 300);
    CHECK(points[2] > 50);
    CHECK(points[3] > 20);
}

TEST_CASE("Frame path: the lines of a direct walk over the mesh topology (torus, Spot)") {
    // The chaining gathers crossed faces into compact records first; the lines must be exactly those of the plain
    // walk from face to face (same start faces, order, points: bitwise, the same expressions).
    CHECK(compare_with_reference(StaticSurface(test::torus(96, 64))) > 1000);
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    CHECK(compare_with_reference(loaded.surface) > 500);
}

TEST_CASE("Frame path: a randomly ordered mesh gives the lines of the direct walk and of the generic path") {
    // Vertices and faces shuffled: neighbouring faces are far apart in the face list (the record search cannot
    // start near its answer) and the corners' vertex numbers are random (the radix sort does all the work).
    const StaticSurface s(shuffled(test::torus(96, 64), 7));
    CHECK(compare_with_reference(s) > 1000);
    const auto points = compare_frame_with_generic(s);
    CHECK(points[0] > 500);
    CHECK(points[2] > 50);
}

TEST_CASE("Frame path: a torus with holes (open lines ending at boundaries) gives the lines of the direct walk") {
    // Every 7th quad removed: crossed edges on a hole's rim have one face, so chains stop there (open lines).
    const StaticSurface s(with_holes(test::torus(96, 64), 7));
    CHECK(compare_with_reference(s) > 1000);
    std::size_t open = 0;
    const FrameExtractor<> frame({Silhouette{}});
    for (const LineView& view : eyes_around(s)) {
        const auto lines = frame.extract(s, view);
        for (const auto& l : lines[0]) open += !l.closed;
    }
    CHECK(open > 10);
}

TEST_CASE("Frame path: two threads give exactly the lines of one thread") {
    const auto loaded = io::load_surface(test::bundled_data("spot/spot_triangulated.obj"));
    const StaticSurface torus(test::torus(96, 64));
    for (const StaticSurface* s : {&torus, &loaded.surface}) {
        const float fs = s->feature_size();
        const std::vector<FrameFamily> families{Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs},
                                                SuggestiveHighlight{fs}};
        FrameExtractor<> one(families), two(families);
        one.threads(1);
        two.threads(2);
        std::size_t points = 0;
        for (const LineView& view : eyes_around(*s)) {
            const auto a = one.extract(*s, view), b = two.extract(*s, view);
            REQUIRE(a.size() == 4);
            REQUIRE(b.size() == 4);
            for (std::size_t k = 0; k < 4; ++k) {
                check_identical_lines(a[k], b[k]);
                points += count_points(a[k]);
            }
        }
        CHECK(points > 1000);
    }
}

TEST_CASE("Frame path without curvature: silhouettes equal those from compute_view_terms") {
    const StaticSurface s(test::torus(80, 50));
    const FrameExtractor<> frame({Silhouette{}});
    for (const LineView& view : eyes_around(s)) {
        const auto generic = ContourExtractor<Silhouette>().extract(s, view, compute_view_terms(s, view));
        const auto fast = frame.extract(s, view);
        test::check_same_lines(fast[0], generic, 1e-6f * s.bounding_sphere().radius);
        test::check_same_lines(ContourExtractor<Silhouette>().extract(s, view), generic,
                               1e-6f * s.bounding_sphere().radius);
        CHECK(count_points(generic) > 100);
    }
    // Without curvature the surface's curvature caches are never filled.
    CHECK(s.cache_counts().curvature == 0);
}

TEST_CASE("Sign pass: every vertex's byte is the one the exact per-vertex terms give, 8- and 4-wide") {
    // The vector pass decides from N = n.(eye - p) and (k1 - k2)(d1.(eye - p))^2 + k2(|eye - p|^2 - N^2) and hands
    // near-zero cases to the exact terms: no vertex may differ, including one the eye is placed on (n.v = 0 there,
    // and |eye - p| = 0) and eyes along a vertex normal (sin theta = 0).
    const StaticSurface s(test::torus(40, 30));
    const auto& curv = s.curvature();
    const auto& deriv = s.curvature_derivatives();
    const auto p = s.positions();
    const auto n = s.normals();
    std::vector<LineView> views = eyes_around(s);
    views.push_back({p[17], {}});
    views.push_back({p[101] + 2.0f * n[101], {}});
    views.push_back({p[333] - 0.5f * n[333], {}});
    for (const bool kr : {false, true}) {
        for (const LineView& view : views) {
            const SignPassInput in{p, n, kr ? &curv : nullptr, kr ? &deriv : nullptr, view.eye};
            std::vector<std::uint8_t> bits(p.size());
            sign_pass(in, bits, 1);
            // The 4-wide loop too, which the pass leaves to the last vertices where the CPU has AVX2.
            std::vector<std::uint8_t> bits4(p.size());
            if (kr) detail::sign_block<true>(in, bits4.data(), 0, p.size(), false);
            else detail::sign_block<false>(in, bits4.data(), 0, p.size(), false);
            std::size_t differ = 0, differ4 = 0, kr_positive = 0, front = 0;
            for (std::size_t v = 0; v < p.size(); ++v) {
                differ += bits[v] != detail::exact_sign_byte(in, v);
                differ4 += bits4[v] != detail::exact_sign_byte(in, v);
                kr_positive += (bits[v] & sign_bits::kr_sin2_nonnegative) != 0;
                front += (bits[v] & sign_bits::front) != 0;
            }
            CHECK(differ == 0);
            CHECK(differ4 == 0);
            CHECK(front > 0);
            CHECK(front < p.size());
            if (kr) CHECK((kr_positive > 0 && kr_positive < p.size()));  // the torus has both signs of kr
        }
    }
}

#if ZAHIR_HAS_SIMD
TEST_CASE("simd::load_xyz4 reads what store_xyz4 writes") {
    float a[12];
    for (int i = 0; i < 12; ++i) a[i] = static_cast<float>(i);
    simd::F4 x, y, z;
    simd::load_xyz4(a, x, y, z);
    for (int k = 0; k < 4; ++k) {
        CHECK(x[k] == static_cast<float>(3 * k));
        CHECK(y[k] == static_cast<float>(3 * k + 1));
        CHECK(z[k] == static_cast<float>(3 * k + 2));
    }
    float b[12] = {};
    simd::store_xyz4(b, x, y, z);
    for (int i = 0; i < 12; ++i) CHECK(b[i] == a[i]);
    CHECK(simd::any(simd::I4{0, 0, -1, 0}));
    CHECK(!simd::any(simd::I4{}));
    CHECK(simd::abs(simd::F4{-1.5f, 2.0f, -0.0f, 0.0f})[0] == 1.5f);
}
#endif

TEST_CASE("radix_sort_high: a stable sort on the high 32 bits for every key width from 1 to 32 bits") {
    // The chaining numbers vertices and pairs edges with it; any misplaced key would change the lines, but the
    // widths a test mesh reaches are few, so every width is checked here against std::stable_sort.
    std::mt19937_64 rng(3);
    std::vector<std::uint64_t> keys, tmp;
    for (int bits = 1; bits <= 32; ++bits) {
        for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{3000}}) {
            keys.resize(n);
            const std::uint64_t top = bits == 32 ? 0xffffffffu : (std::uint64_t{1} << bits) - 1;
            for (std::size_t i = 0; i < n; ++i) keys[i] = (rng() & top) << 32 | static_cast<std::uint32_t>(i);
            std::vector<std::uint64_t> expected = keys;
            std::stable_sort(expected.begin(), expected.end(),
                             [](std::uint64_t a, std::uint64_t b) { return (a >> 32) < (b >> 32); });
            detail::radix_sort_high(keys, tmp, bits);
            CAPTURE(bits);
            CAPTURE(n);
            CHECK(keys == expected);
        }
    }
}
