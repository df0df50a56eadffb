// Curvature line families against known answers: ridges of an elliptic cylinder (and valleys when it is turned
// inside out), none on a sphere, torus or circular cylinder, principal highlights of a cylinder, suggestive
// highlights beside suggestive contours, and the Hermite zero-crossing rule on a known cubic.

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "support.hpp"
#include "zahir/contour/extractor.hpp"
#include "zahir/contour/ridges.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;

namespace {

/// x^2/a^2 + y^2/b^2 = 1 for z in [0, h]: nt vertices round, nz rows, outward CCW (inward when `inside_out`).
/// The vertices sit at angles 2 pi (i + 1/2) / nt, so the ends of the axes (where the curvature a/b^2 or b/a^2 is
/// extremal) fall half-way between two vertices, never on one.
mesh::PolygonSoup elliptic_cylinder(int nt, int nz, double a, double b, double h, bool inside_out = false) {
    mesh::PolygonSoup soup;
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nt; ++i) {
            const double t = 2.0 * std::numbers::pi * (i + 0.5) / nt;
            soup.positions.emplace_back(a * std::cos(t), b * std::sin(t), h * k / (nz - 1));
        }
    const auto id = [&](int i, int k) { return static_cast<Index>(k * nt + (i + nt) % nt); };
    for (int k = 0; k + 1 < nz; ++k)
        for (int i = 0; i < nt; ++i) {
            Index t1[3] = {id(i, k), id(i + 1, k), id(i + 1, k + 1)},
                  t2[3] = {id(i, k), id(i + 1, k + 1), id(i, k + 1)};
            if (inside_out) std::swap(t1[1], t1[2]), std::swap(t2[1], t2[2]);
            soup.add_polygon(t1);
            soup.add_polygon(t2);
        }
    return soup;
}

/// Consecutive points lie on two edges of one face (edges that share a vertex); each point's edge is a mesh edge.
template <class S>
void check_segment_chain(const S& s, const Polyline& line) {
    const auto t = s.triangles();
    const auto is_edge_of = [&](Index f, Index a, Index b) {
        for (int i = 0; i < 3; ++i) {
            const Index x = t[f][i], y = t[f][(i + 1) % 3];
            if ((x == a && y == b) || (x == b && y == a)) return true;
        }
        return false;
    };
    REQUIRE(line.points.size() >= 2);
    const std::size_t n = line.points.size(), pairs = line.closed ? n : n - 1;
    for (const auto& p : line.points) CHECK(is_edge_of(p.face, p.edge[0], p.edge[1]));
    for (std::size_t i = 0; i < pairs; ++i) {
        const auto& a = line.points[i].edge;
        const auto& b = line.points[(i + 1) % n].edge;
        CHECK((a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1]));
    }
}

/// Every segment keeps an end above the threshold (test = q - threshold > 0): RTSC drops only segments whose
/// two ends are both at or below it.
void check_segments_above(const Polyline& line) {
    const std::size_t n = line.points.size(), pairs = line.closed ? n : n - 1;
    for (std::size_t i = 0; i < pairs; ++i) CHECK((line.points[i].test > 0.0f || line.points[(i + 1) % n].test > 0.0f));
}

}  // namespace

static_assert(SegmentFamily<Ridge, StaticSurface> && SegmentFamily<Valley, StaticSurface> &&
              SegmentFamily<PrincipalHighlight, StaticSurface>);
static_assert(!ContourFunction<Ridge, StaticSurface>);
static_assert(FilteredContourFunction<SuggestiveHighlight, StaticSurface> && needs_curvature<SuggestiveHighlight>);

TEST_CASE("Major curvature: the principal curvature of largest magnitude, with its direction and derivative") {
    PrincipalCurvatures c;
    c.k1 = {2.0f, 0.5f};
    c.k2 = {-1.0f, -3.0f};
    c.d1 = {Vec3(1, 0, 0), Vec3(1, 0, 0)};
    c.d2 = {Vec3(0, 1, 0), Vec3(0, 1, 0)};
    CurvatureDerivatives d;
    d.c = {{0.1f, 0.2f, 0.3f, 0.4f}, {0.1f, 0.2f, 0.3f, 0.4f}};
    const MajorCurvature m = major_curvature(c, d);
    CHECK(m.k[0] == 2.0f);
    CHECK(m.other[0] == -1.0f);
    CHECK(m.dir[0] == Vec3(1, 0, 0));
    CHECK(m.dk[0] == 0.1f);  // C111
    CHECK(m.k[1] == -3.0f);
    CHECK(m.other[1] == 0.5f);
    CHECK(m.dir[1] == Vec3(0, 1, 0));
    CHECK(m.dk[1] == 0.4f);  // C222: C(d2, d2, d2)
}

TEST_CASE("Ridges of an elliptic cylinder: the lines x = +-a, y = 0, and no valleys") {
    const double a = 1.0, b = 0.5, h = 2.0;
    const StaticSurface s(elliptic_cylinder(160, 41, a, b, h));
    const auto& curv = s.curvature();
    const MajorCurvature m = major_curvature(curv, s.curvature_derivatives());
    // No cull (ndotv empty) and threshold 0: the fact sheet's known answer.
    RidgeInput in{s.positions(), s.normals(), s.triangles(),    {}, m.k, m.dk, m.dir, Vec3(0),
                  0.0f,          false,       LineFamily::ridge};
    const auto ridges = extract_ridges(in);
    std::size_t plus = 0, minus = 0, interior = 0;
    double max_y = 0.0, max_x = 0.0;
    for (const auto& line : ridges) {
        check_segment_chain(s, line);
        for (const auto& p : line.points) {
            // The open ends' rows carry one-sided curvature fits: judge the points away from them.
            if (p.position.z < 0.1f || p.position.z > h - 0.1f) continue;
            ++interior;
            (p.position.x > 0 ? plus : minus) += 1;
            max_y = std::max(max_y, std::abs(static_cast<double>(p.position.y)));
            max_x = std::max(max_x, std::abs(std::abs(static_cast<double>(p.position.x)) - a));
        }
    }
    MESSAGE(ridges.size() << " ridge polylines, " << interior << " interior points, max |y| " << max_y
                          << ", max ||x| - a| " << max_x);
    // Two straight lines, each crossing every row's horizontal edge and the diagonal between rows: about
    // 2 * 2 * 36 interior points. Tolerance on where: the mesh is symmetric about y = 0, so the crossing of dk
    // sits at the horizontal edge's middle and the diagonal's middle (y = 0 up to float noise in the fit); x
    // then lies on the chord between the vertices at +-pi/160, inside the ellipse by a (1 - cos(pi/160)) = 1.9e-4.
    // Measured: |y| 1.5e-7, ||x| - a| 1.9e-4.
    CHECK(plus >= 2 * 36);
    CHECK(minus >= 2 * 36);
    CHECK(interior <= 4 * 40);
    CHECK(max_y < 1e-3);
    CHECK(max_x < 1e-3);
    // Valleys need k < 0 on a face: the convex cylinder has none.
    in.valley = true;
    in.family = LineFamily::valley;
    CHECK(extract_ridges(in).empty());
}

TEST_CASE("An elliptic cylinder turned inside out has valleys where it had ridges, and no ridges") {
    const StaticSurface s(elliptic_cylinder(160, 41, 1.0, 0.5, 2.0, true));
    const MajorCurvature m = major_curvature(s.curvature(), s.curvature_derivatives());
    RidgeInput in{s.positions(), s.normals(), s.triangles(),     {}, m.k, m.dk, m.dir, Vec3(0),
                  0.0f,          true,        LineFamily::valley};
    const auto valleys = extract_ridges(in);
    std::size_t interior = 0;
    double max_y = 0.0;
    for (const auto& line : valleys) {
        CHECK(line.family == LineFamily::valley);
        for (const auto& p : line.points) {
            if (p.position.z < 0.1f || p.position.z > 1.9f) continue;
            ++interior;
            max_y = std::max(max_y, std::abs(static_cast<double>(p.position.y)));
        }
    }
    CHECK(interior >= 4 * 36);
    CHECK(max_y < 1e-3);  // as for the ridges above
    in.valley = false;
    CHECK(extract_ridges(in).empty());
}

TEST_CASE("Ridges through the policy: back faces culled, the default threshold in feature-size units") {
    const StaticSurface s(elliptic_cylinder(160, 41, 1.0, 0.5, 2.0));
    // Seen from +x only the x = +a ridge is on front faces.
    const LineView view{Vec3(6, 0, 1), {}};
    const ViewTerms terms = compute_view_terms(s, view);
    const auto front = ContourExtractor<Ridge>(Ridge{s.feature_size(), 0.0f}).extract(s, view, terms);
    REQUIRE(!front.empty());
    for (const auto& line : front)
        for (const auto& p : line.points) CHECK(p.position.x > 0.9f);
    // The ridge's curvature is a/b^2 = 4: a threshold of 4.5 (in 1/fs units: 4.5 fs) removes it, 3.5 keeps it.
    const float fs = s.feature_size();
    CHECK(ContourExtractor<Ridge>(Ridge{fs, 4.5f * fs}).extract(s, view, terms).empty());
    const auto kept = ContourExtractor<Ridge>(Ridge{fs, 3.5f * fs}).extract(s, view, terms);
    CHECK(count_points(kept) > 0);
    for (const auto& line : kept) check_segments_above(line);
}

TEST_CASE("No ridges or valleys on a sphere or a torus with RTSC's default thresholds, and never valleys on a torus") {
    const StaticSurface sphere(test::icosphere(4));
    const LineView view{Vec3(0.5f, 1.0f, 3.0f), {}};
    const ViewTerms st = compute_view_terms(sphere, view);
    CHECK(ContourExtractor<Ridge>(Ridge{sphere.feature_size()}).extract(sphere, view, st).empty());
    CHECK(ContourExtractor<Valley>(Valley{sphere.feature_size()}).extract(sphere, view, st).empty());

    const StaticSurface torus(test::torus(120, 60));
    const ViewTerms tt = compute_view_terms(torus, view);
    CHECK(ContourExtractor<Ridge>(Ridge{torus.feature_size()}).extract(torus, view, tt).empty());
    CHECK(ContourExtractor<Valley>(Valley{torus.feature_size()}).extract(torus, view, tt).empty());
    // The major curvature is the tube's, 1/r = 2.5 > 0 everywhere (|cos v / rho| <= 1/0.6 on the inner
    // equator, where Zahir's k2 = -1.67 is the negative one): no face qualifies as a valley at any threshold.
    CHECK(ContourExtractor<Valley>(Valley{torus.feature_size(), 0.0f}).extract(torus, view, tt).empty());
}

TEST_CASE("A circular cylinder has no ridges: its major curvature is constant") {
    const StaticSurface s(elliptic_cylinder(96, 25, 0.5, 0.5, 1.0));
    const LineView view{Vec3(4, 1, 0.5f), {}};
    const ViewTerms terms = compute_view_terms(s, view);
    CHECK(ContourExtractor<Ridge>(Ridge{s.feature_size()}).extract(s, view, terms).empty());
}

TEST_CASE("Principal highlights of a cylinder seen from (D, 0, z0): the line x = r, y = 0") {
    const double r = 0.5;
    const StaticSurface s(elliptic_cylinder(120, 31, r, r, 1.0));
    const LineView view{Vec3(4, 0, 0.5f), {}};
    const ViewTerms terms = compute_view_terms(s, view);
    const PrincipalHighlight ph{s.feature_size(), 0.0f};
    const auto lines = ContourExtractor<PrincipalHighlight>(ph).extract(s, view, terms);
    REQUIRE(!lines.empty());
    std::size_t interior = 0;
    double max_y = 0.0;
    for (const auto& line : lines) {
        CHECK(line.family == LineFamily::principal_highlight);
        check_segment_chain(s, line);
        for (const auto& p : line.points) {
            if (p.position.z < 0.05f || p.position.z > 0.95f) continue;
            ++interior;
            CHECK(p.position.x > 0.0f);  // the far side, x = -r, is back-facing and culled
            max_y = std::max(max_y, std::abs(static_cast<double>(p.position.y)));
        }
    }
    MESSAGE("principal highlight: " << interior << " interior points, max |y| " << max_y);
    // v.d1 is proportional to -D sin(phi): zero at y = 0, between two vertices by construction (the mesh is
    // symmetric about y = 0, so the crossing is the edges' midpoint up to float noise). Between z = 0.05 and
    // 0.95 lie 27 of the 31 rows (27 horizontal edges) and 26 diagonals between them. Measured |y|: 7e-6.
    CHECK(interior >= 27 + 26);
    CHECK(max_y < 1e-3);
    // The convex cylinder has no valley-like faces.
    CHECK(ContourExtractor<PrincipalHighlight>(PrincipalHighlight{s.feature_size(), 0.0f, false, true})
              .extract(s, view, terms)
              .empty());
    // RTSC's default threshold 0.04 / fs^2 on (k1^2 - k2^2) cos(theta) <= 4: fs is capped at 0.05 of the
    // bounding radius here (0.707), so the threshold is 32 and nothing is drawn.
    CHECK(ContourExtractor<PrincipalHighlight>(PrincipalHighlight{s.feature_size()}).extract(s, view, terms).empty());
}

namespace {

/// kr sin^2 theta on front faces, with no test: the zero set suggestive contours and highlights divide.
struct RadialCurvatureZeros {
    static constexpr LineFamily family = LineFamily::suggestive;
    static constexpr bool cull_back_faces = true;
    template <Surface S>
    void values(const S&, const ViewTerms& terms, std::span<float> out) const {
        for (std::size_t v = 0; v < out.size(); ++v) out[v] = terms.kr[v] * (1.0f - terms.ndotv[v] * terms.ndotv[v]);
    }
};

}  // namespace

TEST_CASE("Suggestive highlights and contours split one zero set of kr by the sign of Dw kr") {
    const StaticSurface s(test::gaussian_bump(121, 0.5f, 0.3f));
    const LineView view{Vec3(2.0f, 0.5f, 2.0f), {}};
    const ViewTerms terms = s.view_terms(view.eye);
    const float fs = s.feature_size();
    const auto sc = ContourExtractor<SuggestiveContour>(SuggestiveContour{fs, 0.0f}).extract(s, view, terms);
    const auto sh = ContourExtractor<SuggestiveHighlight>(SuggestiveHighlight{fs, 0.0f}).extract(s, view, terms);
    const auto all = ContourExtractor<RadialCurvatureZeros>().extract(s, view, terms);
    REQUIRE(!sc.empty());
    REQUIRE(!sh.empty());
    // Every crossed edge of the zero set appears in one of the two families (cut points, where Dw kr = 0,
    // in both), and no point of either has a negative test.
    std::set<std::array<Index, 2>> sc_edges, sh_edges;
    for (const auto& l : sc)
        for (const auto& p : l.points) {
            sc_edges.insert(p.edge);
            CHECK(p.test >= -1e-6f);
        }
    for (const auto& l : sh) {
        CHECK(l.family == LineFamily::suggestive_highlight);
        for (const auto& p : l.points) {
            sh_edges.insert(p.edge);
            CHECK(p.test >= -1e-6f);
        }
    }
    std::size_t covered = 0, total = 0, both = 0;
    for (const auto& l : all)
        for (const auto& p : l.points) {
            ++total;
            const bool in_sc = sc_edges.count(p.edge) > 0, in_sh = sh_edges.count(p.edge) > 0;
            covered += in_sc || in_sh;
            both += in_sc && in_sh;
        }
    CHECK(covered == total);
    // Where an edge is in both, a cut point (made where the test crosses 0) sits on it: one per change of sign.
    CHECK(both <= sc.size() + sh.size() + 4);
    // A convex sphere has no zero of kr: no highlights.
    const StaticSurface sphere(test::icosphere(4));
    CHECK(ContourExtractor<SuggestiveHighlight>(SuggestiveHighlight{sphere.feature_size()})
              .extract(sphere, LineView{Vec3(0, 0, 3), {}}, sphere.view_terms(Vec3(0, 0, 3)))
              .empty());
}

TEST_CASE("Hermite crossing: the exact zero of a cubic from its end values and slopes") {
    // f(t) = (t - 0.3)(t + 1)(t - 3) has one zero in [0, 1], at 0.3; the linear rule puts it at
    // f(0) / (f(0) - f(1)) = 0.9 / 3.7 = 0.243.
    const auto f = [](double t) { return (t - 0.3) * (t + 1.0) * (t - 3.0); };
    const auto df = [](double t) { return (t + 1.0) * (t - 3.0) + (t - 0.3) * (t - 3.0) + (t - 0.3) * (t + 1.0); };
    const HermiteCrossing hermite;
    const float t = hermite(float(f(0)), float(f(1)), float(df(0)), float(df(1)));
    CHECK(std::abs(t - 0.3f) < 1e-6f);  // float inputs: a few ulps
    const float linear = LinearCrossing{}(float(f(0)), float(f(1)));
    CHECK(std::abs(linear - 0.3f) > 0.05f);
    // A cubic with three sign changes in [0, 1] (zeros 0.2, 0.5, 0.8): the answer is one of them.
    const auto g = [](double x) { return (x - 0.2) * (x - 0.5) * (x - 0.8); };
    const auto dg = [](double x) { return (x - 0.5) * (x - 0.8) + (x - 0.2) * (x - 0.8) + (x - 0.2) * (x - 0.5); };
    const float u = hermite(float(g(0)), float(g(1)), float(dg(0)), float(dg(1)));
    CHECK(std::min({std::abs(u - 0.2f), std::abs(u - 0.5f), std::abs(u - 0.8f)}) < 1e-6f);
    // A linear function: Hermite and linear agree.
    CHECK(std::abs(hermite(0.25f, -0.75f, -1.0f, -1.0f) - 0.25f) < 1e-7f);
    CHECK(hermite(0.0f, -1.0f, 3.0f, 3.0f) == 0.0f);
}

TEST_CASE("Hermite crossing on a sphere's silhouette: on the zero set, as close to the contour plane as linear") {
    const StaticSurface s(test::icosphere(4));
    const LineView view{Vec3(0, 0, 3), {}};
    const auto lin = ContourExtractor<Silhouette>().extract(s, view);
    const auto her = ContourExtractor<Silhouette, HermiteCrossing>().extract(s, view);
    REQUIRE(lin.size() == 1);
    REQUIRE(her.size() == 1);
    REQUIRE(lin[0].points.size() == her[0].points.size());  // the same crossed edges
    double lin_err = 0.0, her_err = 0.0;
    for (std::size_t i = 0; i < lin[0].points.size(); ++i) {
        CHECK(lin[0].points[i].edge == her[0].points[i].edge);
        lin_err += std::abs(lin[0].points[i].position.z - 1.0 / 3.0);
        her_err += std::abs(her[0].points[i].position.z - 1.0 / 3.0);
    }
    lin_err /= double(lin[0].points.size());
    her_err /= double(her[0].points.size());
    MESSAGE("mean distance from the contour plane z = 1/3: linear " << lin_err << ", Hermite " << her_err);
    CHECK(her_err < 1.5 * lin_err);
}

TEST_CASE("Zero-set extraction returns the same polylines with one thread and with two") {
    // 180k faces: above parallel_for's serial cut (32768), so the sign pass and face scan really split.
    const StaticSurface s(test::torus(300, 300));
    const LineView view{Vec3(2.5f, 1.0f, 1.5f), {}};
    const ViewTerms terms = s.view_terms(view.eye);
    std::vector<Polyline> by[2];
    for (unsigned threads : {1u, 2u}) {
        set_default_threads(threads);
        auto lines = ContourExtractor<Silhouette>().extract(s, view, terms);
        auto sc = ContourExtractor<SuggestiveContour>(SuggestiveContour{s.feature_size()}).extract(s, view, terms);
        lines.insert(lines.end(), sc.begin(), sc.end());
        by[threads - 1] = std::move(lines);
    }
    set_default_threads(0);
    REQUIRE(by[0].size() == by[1].size());
    REQUIRE(!by[0].empty());
    for (std::size_t k = 0; k < by[0].size(); ++k) {
        REQUIRE(by[0][k].points.size() == by[1][k].points.size());
        CHECK(by[0][k].closed == by[1][k].closed);
        for (std::size_t i = 0; i < by[0][k].points.size(); ++i)
            CHECK(by[0][k].points[i].position == by[1][k].points[i].position);  // bit for bit
    }
}
