// Lapped textures (Praun 2000): the least-squares parameterisation against its exact answer on flat patches, the
// splotch's cell tests, the tangent fields on shapes whose directions are known, and the whole patch loop:
// coverage of every face, the distortion bound, disc topology and determinism.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "support.hpp"
#include "zahir/io/load.hpp"
#include "zahir/npr/lapped.hpp"
#include "zahir/surface/static_surface.hpp"

namespace {

using namespace zahir;

// A flat n x n grid in z = 0 with spacing h; `jitter` moves interior vertices in the plane (still flat).
mesh::PolygonSoup flat_grid(int n, float h, float jitter = 0.0f) {
    mesh::PolygonSoup soup;
    std::uint64_t s = 7;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            Vec3 p(float(i) * h, float(j) * h, 0.0f);
            if (i > 0 && j > 0 && i < n && j < n)
                p += Vec3(npr::detail::uniform01(s) - 0.5f, npr::detail::uniform01(s) - 0.5f, 0.0f) * jitter * h;
            soup.positions.push_back(p);
        }
    const auto id = [&](int i, int j) { return Index(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                        b[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
            soup.add_polygon(a);
            soup.add_polygon(b);
        }
    return soup;
}

std::vector<Index> all_faces(std::size_t n) {
    std::vector<Index> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = Index(i);
    return f;
}

// The largest |uv - expected| over every corner, expected = R (p - L) / lambda + (0.5, 0.5) with R the rotation
// taking the field's (S, T) to the texture's (u, v).
float flat_error(const StaticSurface& s, const std::vector<Vec2>& uv, const std::vector<Index>& faces, Vec3 seed,
                 float lambda, float angle) {
    const Vec3 t(-std::sin(angle), std::cos(angle), 0.0f), sdir(std::cos(angle), std::sin(angle), 0.0f);
    float worst = 0.0f;
    for (std::size_t k = 0; k < faces.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            const Vec3 d = s.positions()[s.triangles()[faces[k]][c]] - seed;
            const Vec2 expected = Vec2(glm::dot(d, sdir), glm::dot(d, t)) / lambda + Vec2(0.5f);
            worst = std::max(worst, glm::length(uv[3 * k + c] - expected));
        }
    return worst;
}

}  // namespace

TEST_CASE("lapped parameterisation: a flat square patch under a constant field is exact") {
    // Known answer (Praun 2000's energy is zero there): u = (x - x_L) / lambda + 0.5, v = (y - y_L) / lambda + 0.5.
    // Float positions and uvs of size about 2 carry about 1e-7 relative error; 2e-5 allows the solver's
    // accumulation over a few hundred unknowns, far below the 1e-2 a wrong scale or rotation would leave.
    for (const float jitter : {0.0f, 0.6f}) {
        const StaticSurface s(flat_grid(12, 0.1f, jitter));
        const auto faces = all_faces(s.num_faces());
        for (const float angle : {0.0f, 0.7f}) {
            const float lambda = 0.8f;
            std::vector<Vec3> t(faces.size(), Vec3(-std::sin(angle), std::cos(angle), 0.0f) * lambda);
            const Vec3 seed = npr::detail::centroid(s.positions(), s.triangles()[40]);
            const auto uv = npr::parameterize_patch(s.positions(), s.triangles(), faces, t, 40, seed);
            REQUIRE(uv.size() == 3 * faces.size());
            CHECK(flat_error(s, uv, faces, seed, lambda, angle) < 2e-5f);
            // Every face of the exact map has unit stretch in units of the scale (both singular values 1).
            for (std::size_t k = 0; k < faces.size(); ++k) {
                const auto& tri = s.triangles()[k];
                const auto st = npr::face_stretch(s.positions()[tri[0]], s.positions()[tri[1]], s.positions()[tri[2]],
                                                  uv[3 * k], uv[3 * k + 1], uv[3 * k + 2], lambda);
                CHECK(st.sigma_min == doctest::Approx(1.0).epsilon(1e-3));
                CHECK(st.sigma_max == doctest::Approx(1.0).epsilon(1e-3));
                CHECK(st.det > 0.0f);
            }
        }
    }
}

TEST_CASE("lapped parameterisation: a faceted cylinder patch unrolls exactly") {
    // A faceted cylinder is developable: with the field along its rulings, each strip unrolls flat, so v is z
    // and u is the polygon's arc length, exactly (a curved but developable known answer).
    const StaticSurface s(test::cylinder(24, 8, 0.5, 1.0));
    std::vector<Index> faces;
    for (std::size_t f = 0; f < s.num_faces(); ++f) {
        const Vec3 c = npr::detail::centroid(s.positions(), s.triangles()[f]);
        if (std::atan2(c.y, c.x) > -1.0f && std::atan2(c.y, c.x) < 1.0f) faces.push_back(Index(f));
    }
    std::vector<Vec3> t(faces.size(), Vec3(0.0f, 0.0f, 1.0f));  // along the axis: straight lines, flattened exactly
    const Vec3 seed = npr::detail::centroid(s.positions(), s.triangles()[faces[0]]);
    const auto uv = npr::parameterize_patch(s.positions(), s.triangles(), faces, t, 0, seed);
    // v follows z exactly (the rulings are straight and the field is their direction) ...
    float v_error = 0.0f;
    for (std::size_t k = 0; k < faces.size(); ++k)
        for (int c = 0; c < 3; ++c)
            v_error = std::max(
                v_error, std::abs(uv[3 * k + c].y - (s.positions()[s.triangles()[faces[k]][c]].z - seed.z) - 0.5f));
    CHECK(v_error < 1e-4f);
    // ... and u advances by the polygon's side along each circle.
    const auto& p = s.positions();
    const auto& tri = s.triangles()[faces[0]];
    const float du = std::abs(uv[1].x - uv[0].x), dx = glm::length(p[tri[1]] - p[tri[0]]);
    CHECK(du == doctest::Approx(dx).epsilon(1e-3));
}

TEST_CASE("splotch cells: touches and covers on the default mask") {
    Image img(64, 64);
    for (auto& b : img.rgba) b = 255;
    npr::apply_splotch_mask(img);
    const npr::Splotch sp(img, "mask", 32);
    REQUIRE(sp.resolution() == 32);
    // The centre is opaque, a corner of the unit square is empty.
    CHECK(sp.opaque(16, 16));
    CHECK_FALSE(sp.support(0, 0));
    const npr::UvTriangle centre{Vec2(0.45f, 0.45f), Vec2(0.55f, 0.45f), Vec2(0.5f, 0.55f)};
    const npr::UvTriangle corner{Vec2(0.0f, 0.0f), Vec2(0.05f, 0.0f), Vec2(0.0f, 0.05f)};
    const npr::UvTriangle rim{Vec2(0.5f, 0.5f), Vec2(0.98f, 0.5f), Vec2(0.5f, 0.52f)};  // from the core to the edge
    const npr::UvTriangle outside{Vec2(1.5f, 1.5f), Vec2(1.6f, 1.5f), Vec2(1.5f, 1.6f)};
    CHECK(sp.covers(centre));
    CHECK(sp.touches(centre));
    CHECK_FALSE(sp.covers(corner));
    CHECK_FALSE(sp.touches(corner));
    CHECK(sp.touches(rim));
    CHECK_FALSE(sp.covers(rim));
    CHECK_FALSE(sp.touches(outside));
    CHECK_FALSE(sp.covers(outside));
    // A thin sliver crossing an empty corner cell diagonally without entering the next one: the edge-normal
    // axes separate the cells its box spans but it does not cross.
    const npr::UvTriangle sliver{Vec2(0.5f, 0.5f), Vec2(0.51f, 0.5f), Vec2(0.99f, 0.99f)};
    CHECK(sp.touches(sliver));
    CHECK_FALSE(sp.covers(sliver));
}

TEST_CASE("splotch: a texture with nothing opaque is refused with its name") {
    Image img(16, 16);  // all zero: transparent
    CHECK_THROWS_WITH_AS(npr::Splotch(img, "leaf.png"), doctest::Contains("leaf.png"), LoadError);
    CHECK_THROWS_AS(npr::Splotch(Image{}, "empty.png"), LoadError);
    CHECK(npr::fully_opaque(npr::example_texture(32)) == false);
}

TEST_CASE("tangent fields: axis field is tangent and unit, principal field follows a cylinder's axis") {
    const StaticSurface sphere(test::icosphere(3));
    const auto f = npr::axis_field(sphere.positions(), sphere.triangles(), Vec3(0, 1, 0), 0.5f);
    for (std::size_t k = 0; k < sphere.num_faces(); ++k) {
        const auto fr = npr::detail::face_frame(sphere.positions(), sphere.triangles()[k]);
        CHECK(std::abs(glm::dot(f.up[k], fr.n)) < 1e-5f);
        CHECK(glm::length(f.up[k]) == doctest::Approx(1.0).epsilon(1e-5));
        CHECK(f.scale[k] == 0.5f);
    }
    // On a cylinder about z, k2 = 0 along z: the minimum-curvature field is the axis, on every face (|cos| >
    // 0.99, about 8 degrees, allows the per-vertex fit's error at the open rims).
    const StaticSurface cyl(test::cylinder(32, 12, 0.5, 1.0));
    const auto pf = npr::principal_direction_field(cyl, {});
    for (std::size_t k = 0; k < cyl.num_faces(); ++k) CHECK(std::abs(pf.up[k].z) > 0.99f);
    // Combing gives neighbours one sign: every up points to +z (the preferred +y is perpendicular, so the root's
    // sign decides, and all follow it).
    int positive = 0;
    for (const Vec3& u : pf.up) positive += u.z > 0.0f;
    CHECK((positive == 0 || positive == int(cyl.num_faces())));
    npr::PrincipalFieldOptions around;
    around.follow = npr::PrincipalDirection::maximum;
    const auto af = npr::principal_direction_field(cyl, around);
    for (std::size_t k = 0; k < cyl.num_faces(); ++k) CHECK(std::abs(af.up[k].z) < 0.15f);
    CHECK_THROWS_AS(npr::axis_field(sphere.positions(), sphere.triangles(), Vec3(0, 1, 0), 0.0f),
                    std::invalid_argument);
}

TEST_CASE("tangent fields: one user constraint on a flat grid reaches every face unchanged") {
    const StaticSurface s(flat_grid(8, 0.1f));
    const Vec3 d = glm::normalize(Vec3(1.0f, 2.0f, 0.0f));
    const std::pair<Index, Vec3> c[] = {{Index(10), d}};
    const auto f = npr::interpolate_field(s.positions(), s.triangles(), s.face_neighbors(), c, 0.3f);
    // A flat grid carries a direction without change; float atan2/cos/sin round trips stay within 1e-5.
    for (const Vec3& u : f.up) CHECK(glm::length(u - d) < 1e-5f);
}

namespace {

struct SphereCase {
    StaticSurface surface{test::icosphere(4)};  // 5120 faces
    npr::TangentField field = npr::axis_field(surface.positions(), surface.triangles(), Vec3(0, 1, 0), 0.5f);
    npr::Splotch splotch{npr::example_texture(128), "example"};
};

// V - E + F of a set of faces, and whether it is edge-connected.
std::pair<long, bool> euler_and_connected(const StaticSurface& s, const std::vector<Index>& faces) {
    std::set<Index> verts;
    std::set<std::pair<Index, Index>> edges;
    for (Index f : faces)
        for (int i = 0; i < 3; ++i) {
            const Index a = s.triangles()[f][i], b = s.triangles()[f][(i + 1) % 3];
            verts.insert(a);
            edges.insert(std::minmax(a, b));
        }
    std::set<Index> in(faces.begin(), faces.end()), seen{faces[0]};
    std::vector<Index> stack{faces[0]};
    while (!stack.empty()) {
        const Index f = stack.back();
        stack.pop_back();
        for (Index g : s.face_neighbors()[f])
            if (g != invalid_index && in.count(g) && seen.insert(g).second) stack.push_back(g);
    }
    return {long(verts.size()) - long(edges.size()) + long(faces.size()), seen.size() == faces.size()};
}

}  // namespace

TEST_CASE("lapped textures: every face is covered, within the distortion bound, by disc patches") {
    const SphereCase c;
    npr::LappedOptions o;
    o.drop_hidden = false;  // every patch as grown (a disc); dropping hidden faces is tested below
    o.max_rounds = 4;       // solved again after out-of-bounds faces go, keeping what reaches the seed: a disc
    const auto lapped = npr::lapped_textures(c.surface, c.field, c.splotch, o);
    REQUIRE(!lapped.patches.empty());
    CHECK(lapped.degenerate_faces == 0);
    CHECK(lapped.forced_seeds == 0);
    // Coverage, recomputed from the output: some patch holds each face's whole uv image in its opaque region.
    std::vector<int> covered(c.surface.num_faces(), 0);
    for (const auto& p : lapped.patches) {
        REQUIRE(p.uvs.size() == 3 * p.faces.size());
        CHECK(p.faces.front() == p.seed_face);
        for (std::size_t k = 0; k < p.faces.size(); ++k) {
            const npr::UvTriangle uv{p.uvs[3 * k], p.uvs[3 * k + 1], p.uvs[3 * k + 2]};
            if (c.splotch.covers(uv)) covered[p.faces[k]] = 1;
            const auto& t = c.surface.triangles()[p.faces[k]];
            const auto st =
                npr::face_stretch(c.surface.positions()[t[0]], c.surface.positions()[t[1]], c.surface.positions()[t[2]],
                                  uv[0], uv[1], uv[2], c.field.scale[p.faces[k]]);
            CHECK_MESSAGE(st.within(o.max_stretch), "patch face " << p.faces[k] << " sigma " << st.sigma_min << ".."
                                                                  << st.sigma_max << " det " << st.det);
        }
        // Each patch is a topological disc: connected, Euler characteristic 1.
        const auto [chi, connected] = euler_and_connected(c.surface, p.faces);
        CHECK(chi == 1);
        CHECK(connected);
    }
    for (std::size_t f = 0; f < covered.size(); ++f) CHECK_MESSAGE(covered[f] == 1, "face " << f << " uncovered");
    // The seed point sits at the splotch's centre: the seed face's uv centroid is (0.5, 0.5).
    const auto& p0 = lapped.patches.front();
    const Vec2 centroid = (p0.uvs[0] + p0.uvs[1] + p0.uvs[2]) / 3.0f;
    CHECK(glm::length(centroid - Vec2(0.5f)) < 1e-5f);
    // Overlap of the whole patches: a sphere of 5120 faces needs well over one draw per face but nowhere near
    // one patch per face (this splotch, with its feathered rim and the conservative cell test of coverage, gives
    // about 6 before hidden faces are dropped): 1.2..8 brackets a sane overlap.
    const double draws = double(lapped.patch_faces()) / double(c.surface.num_faces());
    MESSAGE(lapped.patches.size() << " patches, " << draws << " draws per face");
    CHECK(draws > 1.2);
    CHECK(draws < 8.0);
    CHECK(lapped.patches.size() < c.surface.num_faces() / 10);
}

TEST_CASE("lapped textures: a tighter bound still holds, with smaller patches") {
    const SphereCase c;
    npr::LappedOptions tight;
    tight.max_stretch = 1.25f;
    const auto a = npr::lapped_textures(c.surface, c.field, c.splotch, tight);
    const auto b = npr::lapped_textures(c.surface, c.field, c.splotch, {});
    for (const auto& p : a.patches)
        for (std::size_t k = 0; k < p.faces.size(); ++k) {
            const auto& t = c.surface.triangles()[p.faces[k]];
            CHECK(npr::face_stretch(c.surface.positions()[t[0]], c.surface.positions()[t[1]],
                                    c.surface.positions()[t[2]], p.uvs[3 * k], p.uvs[3 * k + 1], p.uvs[3 * k + 2], 0.5f)
                      .within(1.25f));
        }
    for (Index n : a.coverage) CHECK(n > 0);
    CHECK(a.patches.size() >= b.patches.size());
}

TEST_CASE("lapped textures: the same seed gives the same patches, another seed others") {
    const SphereCase c;
    npr::LappedOptions o;
    o.seed = 42;
    const auto a = npr::lapped_textures(c.surface, c.field, c.splotch, o);
    const auto b = npr::lapped_textures(c.surface, c.field, c.splotch, o);
    REQUIRE(a.patches.size() == b.patches.size());
    for (std::size_t k = 0; k < a.patches.size(); ++k) {
        CHECK(a.patches[k].faces == b.patches[k].faces);
        CHECK(a.patches[k].uvs == b.patches[k].uvs);  // bit for bit
    }
    // Patches of a batch are grown on several threads; the thread count changes nothing, bit for bit.
    for (const unsigned threads : {1u, 3u}) {
        npr::LappedOptions t = o;
        t.threads = threads;
        const auto e = npr::lapped_textures(c.surface, c.field, c.splotch, t);
        REQUIRE(e.patches.size() == a.patches.size());
        for (std::size_t k = 0; k < a.patches.size(); ++k) {
            CHECK(e.patches[k].faces == a.patches[k].faces);
            CHECK(e.patches[k].uvs == a.patches[k].uvs);
        }
    }
    o.seed = 43;
    const auto d = npr::lapped_textures(c.surface, c.field, c.splotch, o);
    CHECK(d.patches.front().seed_face != a.patches.front().seed_face);
}

TEST_CASE("lapped textures: the patch mesh carries per-patch corner uvs") {
    const SphereCase c;
    const auto lapped = npr::lapped_textures(c.surface, c.field, c.splotch, {});
    const npr::LappedSurface ls(c.surface, lapped);
    CHECK(ls.triangles().size() == lapped.patch_faces());
    CHECK(ls.corner_uvs().size() == 3 * lapped.patch_faces());
    CHECK(ls.positions().size() == c.surface.num_vertices());
    // Face k of the patch mesh is its source face, with its patch's uvs.
    const std::size_t k = lapped.patches[0].faces.size() + 1;  // second face of the second patch
    CHECK(ls.face_patches()[k] == 1);
    CHECK(ls.source_faces()[k] == lapped.patches[1].faces[1]);
    CHECK(ls.triangles()[k] == c.surface.triangles()[lapped.patches[1].faces[1]]);
    CHECK(ls.corner_uvs()[3 * k] == lapped.patches[1].uvs[3]);
}

TEST_CASE("lapped textures: wrong input is refused") {
    const SphereCase c;
    npr::TangentField short_field = c.field;
    short_field.up.pop_back();
    short_field.scale.pop_back();
    CHECK_THROWS_AS(npr::lapped_textures(c.surface, short_field, c.splotch, {}), std::invalid_argument);
    npr::LappedOptions bad;
    bad.max_stretch = 1.0f;
    CHECK_THROWS_AS(npr::lapped_textures(c.surface, c.field, c.splotch, bad), std::invalid_argument);
    npr::LappedOptions no_batch;
    no_batch.batch = 0;
    CHECK_THROWS_AS(npr::lapped_textures(c.surface, c.field, c.splotch, no_batch), std::invalid_argument);
}

TEST_CASE("lapped textures: progress reports rising coverage, ending with every face") {
    const SphereCase c;
    npr::LappedOptions o;
    std::vector<std::size_t> seen;
    o.progress = [&](std::size_t covered, std::size_t faces) {
        CHECK(faces == c.surface.num_faces());
        seen.push_back(covered);
    };
    const auto lapped = npr::lapped_textures(c.surface, c.field, c.splotch, o);
    REQUIRE(seen.size() > 1);
    CHECK(std::is_sorted(seen.begin(), seen.end()));
    CHECK(seen.back() == c.surface.num_faces());
    CHECK(seen.size() <= lapped.patches.size());  // once per batch, not per face
}

TEST_CASE("lapped textures: dropping hidden faces keeps every face drawn where it shows, and covered") {
    // The same patches (dropping runs after placement): a face leaves patch k only if a later patch's opaque
    // region holds it, and each face stays covered by the patches still drawing it.
    const SphereCase c;
    npr::LappedOptions whole;
    whole.drop_hidden = false;
    const auto a = npr::lapped_textures(c.surface, c.field, c.splotch, whole);
    const auto b = npr::lapped_textures(c.surface, c.field, c.splotch, {});
    REQUIRE(a.patches.size() == b.patches.size());
    std::vector<std::size_t> last(c.surface.num_faces(), 0);
    std::vector<int> covered(c.surface.num_faces(), 0);
    for (std::size_t k = 0; k < a.patches.size(); ++k)
        for (std::size_t i = 0; i < a.patches[k].faces.size(); ++i) {
            const auto& u = a.patches[k].uvs;
            if (c.splotch.covers({u[3 * i], u[3 * i + 1], u[3 * i + 2]})) last[a.patches[k].faces[i]] = k;
        }
    std::size_t dropped = 0;
    for (std::size_t k = 0; k < a.patches.size(); ++k) {
        const auto& pa = a.patches[k];
        const auto& pb = b.patches[k];
        std::size_t j = 0;
        for (std::size_t i = 0; i < pa.faces.size(); ++i) {
            const Index f = pa.faces[i];
            if (j < pb.faces.size() && pb.faces[j] == f) {
                CHECK(pb.uvs[3 * j] == pa.uvs[3 * i]);  // a kept face keeps its uvs, bit for bit
                const auto& u = pb.uvs;
                if (c.splotch.covers({u[3 * j], u[3 * j + 1], u[3 * j + 2]})) covered[f] = 1;
                ++j;
            } else {
                CHECK_MESSAGE(last[f] > k, "face " << f << " dropped from patch " << k << " with no later cover");
                ++dropped;
            }
        }
        CHECK(j == pb.faces.size());  // the kept faces are a subsequence, in growth order
    }
    for (std::size_t f = 0; f < covered.size(); ++f) CHECK_MESSAGE(covered[f] == 1, "face " << f << " uncovered");
    for (Index n : b.coverage) CHECK(n > 0);
    const double before = double(a.patch_faces()) / double(c.surface.num_faces());
    const double after = double(b.patch_faces()) / double(c.surface.num_faces());
    MESSAGE("draws per face " << before << " whole, " << after << " with hidden faces dropped");
    CHECK(dropped > 0);
    CHECK(after < before);
    // A margin (for a renderer whose alpha is mipmapped) hides less: more faces stay drawn.
    npr::LappedOptions margin;
    margin.hidden_margin = 1.0f / 32.0f;
    const auto m = npr::lapped_textures(c.surface, c.field, c.splotch, margin);
    CHECK(m.patch_faces() > b.patch_faces());
    CHECK(m.patch_faces() < a.patch_faces());
}

namespace {

// The tool's defaults (examples/zahir/lapped.hpp): the smoothed least-curvature field, 20 smoothing steps, a
// texture width of 0.4 x the bounding sphere's radius, the built-in 256^2 splotch.
npr::LappedTextures lapped_as_the_tool_does(const StaticSurface& s) {
    npr::PrincipalFieldOptions p;
    p.scale = 0.4f * s.bounding_sphere().radius;
    p.smoothing_iterations = 20;
    const auto field = npr::principal_direction_field(s, p);
    return npr::lapped_textures(s, field, npr::Splotch(npr::example_texture(), "example"), {});
}

}  // namespace

TEST_CASE("lapped textures: at most 2.5 draws per face on the shared bunny and armadillo, every face covered") {
    // Issue 19's goal (Praun 2000 reports 1.6 on a 15k-face bunny); before hidden faces were dropped these were
    // 6.6 (bunny, 7k faces) and 18.2 (armadillo, 86k).
    if (!test::has_shared_data()) {
        MESSAGE("../shared/data is absent: skipped");
        return;
    }
    std::vector<std::string> files{"static/bunny/bunny_libigl.off"};
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
    // 70k and 86k faces: in the optimised build only (each takes minutes in Debug and under ASan).
    files.push_back("static/bunny/bunny_pmp.off");
    files.push_back("static/armadillo/armadillo_libigl.obj");
#endif
    for (const auto& name : files) {
        CAPTURE(name);
        const auto loaded = io::load_surface(test::shared_data(name));
        const auto lapped = lapped_as_the_tool_does(loaded.surface);
        const double draws = double(lapped.patch_faces()) / double(loaded.surface.num_faces());
        MESSAGE(name << ": " << lapped.patches.size() << " patches, " << draws << " draws per face");
        CHECK(draws <= 2.5);
        std::size_t uncovered = 0;
        for (Index n : lapped.coverage) uncovered += n == 0;
        CHECK(uncovered == 0);
    }
}
