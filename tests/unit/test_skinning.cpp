// Skeleton, linear blend and dual-quaternion skinning against answers computed by hand (fact sheet sec. 7).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <span>

#include <doctest/doctest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "zahir/surface/skeleton.hpp"
#include "zahir/surface/skinning.hpp"

using namespace zahir;

namespace {

// Built with an -march that has FMA, the compiler may contract the baseline loop's a * b + c as well (and
// differently from the one-vertex loop it is compared with): it then gets the wide loops' normal tolerance.
#ifdef __FMA__
constexpr bool skin_baseline_may_fuse = true;
#else
constexpr bool skin_baseline_may_fuse = false;
#endif

constexpr double pi = std::numbers::pi;

glm::mat4 rotation_about(double radians, Vec3 axis) { return glm::rotate(glm::mat4(1.0f), float(radians), axis); }

/// Float error allowed on unit-sized results: a few float roundings (2^-24 each) through quaternion products,
/// sin/cos and normalisation; 1e-5 is about 100 ulps, far below any skinning mistake (which is O(0.1)).
constexpr double skin_tol = 1e-5;

SkinningArrays one_vertex(Vec3 p, Vec3 n, std::initializer_list<std::pair<std::uint16_t, float>> influences) {
    SkinningArrays a;
    a.px = {p.x}, a.py = {p.y}, a.pz = {p.z}, a.nx = {n.x}, a.ny = {n.y}, a.nz = {n.z};
    a.influences = influences.size();
    for (const auto& [j, w] : influences) a.joints.push_back(j), a.weights.push_back(w);
    return a;
}

template <class M>
std::pair<Vec3, Vec3> skin_one(const SkinningArrays& a, std::span<const glm::mat4> mats) {
    std::vector<typename M::JointData> d;
    M::prepare(mats, d);
    std::vector<Vec3> p(a.num_vertices()), n(a.num_vertices());
    skin_vertices<M>(a, d, p, n, 1);
    return {p[0], n[0]};
}

void check_near(Vec3 a, Vec3 b, double t = skin_tol) {
    CHECK_MESSAGE(glm::length(a - b) < t,
                  "(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")");
}

}  // namespace

TEST_CASE("skeleton: global transforms of a chain, given out of order") {
    // Nodes given child first: 2 -> 0 -> 1 (node 1 is the root). Each translates by (1, 0, 0) and rotates 90 deg about
    // z.
    std::vector<Trs> rest(3);
    for (auto& t : rest) t.translation = Vec3(1, 0, 0), t.rotation = glm::angleAxis(float(pi / 2), Vec3(0, 0, 1));
    const std::vector<Index> parents = {1, invalid_index, 0};
    Skeleton s(parents, rest, {"mid", "root", "tip"}, std::vector<Index>{2, 1}, {glm::mat4(1.0f), glm::mat4(1.0f)});
    REQUIRE(s.num_nodes() == 3);
    for (Index i = 0; i < 3; ++i)
        if (s.parents()[i] != invalid_index) CHECK(s.parents()[i] < i);
    CHECK(s.names()[0] == "root");
    std::vector<glm::mat4> g(3);
    s.global_transforms(s.rest_pose(), g);
    // Root at (1,0,0) facing +y; mid at (1,1,0) facing -x; tip at (0,1,0) facing -y.
    const Index tip = s.node_of_source(2), mid = s.node_of_source(0);
    check_near(Vec3(g[mid][3]), Vec3(1, 1, 0));
    check_near(Vec3(g[tip][3]), Vec3(0, 1, 0));
    check_near(Vec3(g[tip] * glm::vec4(1, 0, 0, 0)), Vec3(0, -1, 0));
    std::vector<glm::mat4> jm(2);
    s.joint_matrices(g, jm);
    check_near(Vec3(jm[0][3]), Vec3(0, 1, 0));  // joint 0 is the tip (identity inverse bind)
}

TEST_CASE("skeleton: a cycle or an out-of-range parent is refused") {
    std::vector<Trs> rest(2);
    CHECK_THROWS_AS(Skeleton(std::vector<Index>{1, 0}, rest, {"a", "b"}, std::vector<Index>{0}, {glm::mat4(1.0f)}),
                    std::invalid_argument);
    CHECK_THROWS_AS(
        Skeleton(std::vector<Index>{invalid_index, 7}, rest, {"a", "b"}, std::vector<Index>{0}, {glm::mat4(1.0f)}),
        std::invalid_argument);
}

TEST_CASE("skinning: one joint at weight 1 is the joint transform (fact sheet: 90 deg about z, t = (1,2,3))") {
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), Vec3(1, 2, 3)) * rotation_about(pi / 2, Vec3(0, 0, 1));
    const auto a = one_vertex(Vec3(1, 0, 0), Vec3(1, 0, 0), {{0, 1.0f}});
    const std::vector<glm::mat4> mats = {m};
    const auto [pl, nl] = skin_one<LinearBlend>(a, mats);
    const auto [pd, nd] = skin_one<DualQuaternion>(a, mats);
    check_near(pl, Vec3(1, 3, 3));
    check_near(pd, Vec3(1, 3, 3));
    check_near(nl, Vec3(0, 1, 0));
    check_near(nd, Vec3(0, 1, 0));
}

TEST_CASE("skinning: LBS and DQS agree for rigid single-joint weights, in every vertex") {
    std::vector<glm::mat4> mats;
    for (int j = 0; j < 5; ++j)
        mats.push_back(glm::translate(glm::mat4(1.0f), Vec3(float(j), float(-2 * j), 0.5f * float(j))) *
                       rotation_about(0.7 * j + 0.3, glm::normalize(Vec3(1.0f, float(j), 2.0f))));
    SkinningArrays a;
    a.influences = 4;
    for (int v = 0; v < 40; ++v) {
        a.px.push_back(std::sin(float(v))), a.py.push_back(std::cos(0.7f * float(v))), a.pz.push_back(0.1f * float(v));
        const Vec3 n = glm::normalize(Vec3(1.0f, float(v % 3), 1.0f));
        a.nx.push_back(n.x), a.ny.push_back(n.y), a.nz.push_back(n.z);
        a.joints.insert(a.joints.end(), {std::uint16_t(v % 5), 0, 0, 0});
        a.weights.insert(a.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    std::vector<LinearBlend::JointData> dl;
    std::vector<DualQuaternion::JointData> dd;
    LinearBlend::prepare(mats, dl);
    DualQuaternion::prepare(mats, dd);
    std::vector<Vec3> pl(40), nl(40), pd(40), nd(40);
    skin_vertices<LinearBlend>(a, dl, pl, nl);
    skin_vertices<DualQuaternion>(a, dd, pd, nd);
    for (int v = 0; v < 40; ++v) {
        check_near(pl[v], pd[v], 1e-4);  // |p| up to ~10: 1e-5 relative
        check_near(nl[v], nd[v]);
    }
}

TEST_CASE("skinning: candy wrapper, twist between two joints (fact sheet sec. 7)") {
    // A ring vertex at x = 0 on a unit tube along x, weights 1/2 and 1/2; bone A identity, bone B twisted by theta.
    for (const double deg : {90.0, 179.0}) {
        CAPTURE(deg);
        const double theta = deg * pi / 180.0;
        const std::vector<glm::mat4> mats = {glm::mat4(1.0f), rotation_about(theta, Vec3(1, 0, 0))};
        const auto a = one_vertex(Vec3(0, 1, 0), Vec3(0, 1, 0), {{0, 0.5f}, {1, 0.5f}});
        const auto [pl, nl] = skin_one<LinearBlend>(a, mats);
        const auto [pd, nd] = skin_one<DualQuaternion>(a, mats);
        const double rl = std::hypot(pl.y, pl.z), rd = std::hypot(pd.y, pd.z);
        // LBS radius |cos(theta / 2)|: 0.70711 at 90 deg, 0.00873 at 179 deg; DQS keeps radius 1.
        CHECK(rl == doctest::Approx(std::abs(std::cos(theta / 2))).epsilon(1e-5));
        CHECK(rd == doctest::Approx(1.0).epsilon(1e-6));
        // DQS rotates the ring by theta / 2.
        CHECK(std::atan2(pd.z, pd.y) == doctest::Approx(theta / 2).epsilon(1e-5));
        CHECK(std::abs(pd.x) < skin_tol);
        CHECK(glm::length(nd) == doctest::Approx(1.0).epsilon(1e-6));
    }
    // At 90 deg the numbers the fact sheet gives.
    const std::vector<glm::mat4> mats = {glm::mat4(1.0f), rotation_about(pi / 2, Vec3(1, 0, 0))};
    const auto a = one_vertex(Vec3(0, 1, 0), Vec3(0, 1, 0), {{0, 0.5f}, {1, 0.5f}});
    CHECK(std::hypot(skin_one<LinearBlend>(a, mats).first.y, skin_one<LinearBlend>(a, mats).first.z) ==
          doctest::Approx(0.70711).epsilon(1e-5));
}

TEST_CASE("skinning: DQS antipodality, q and -q give the same result") {
    const glm::mat4 ma = rotation_about(0.4, Vec3(0, 0, 1));
    const glm::mat4 mb = glm::translate(glm::mat4(1.0f), Vec3(0.2f, 0, 0)) * rotation_about(1.1, Vec3(0, 1, 0));
    std::vector<DualQuaternion::JointData> d = {DualQuaternion::from_matrix(ma), DualQuaternion::from_matrix(mb)};
    const auto a = one_vertex(Vec3(0.3f, 1, -0.5f), Vec3(0, 0, 1), {{0, 0.6f}, {1, 0.4f}});
    std::vector<Vec3> p1(1), n1(1), p2(1), n2(1);
    skin_vertices<DualQuaternion>(a, d, p1, n1);
    for (int i = 0; i < 4; ++i) d[1].q0[i] = -d[1].q0[i], d[1].qe[i] = -d[1].qe[i];
    skin_vertices<DualQuaternion>(a, d, p2, n2);
    check_near(p1[0], p2[0]);
    check_near(n1[0], n2[0]);
    // Without the hemisphere test the flipped blend would be far off: the check above can fail.
    CHECK(glm::length(p1[0] - Vec3(0.3f, 1, -0.5f)) > 0.1f);
}

TEST_CASE("skinning: DQS with scaled joints goes through the linear pre-pass") {
    // One joint scaling by 2 then translating: rigid DQS alone would lose the scale.
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), Vec3(0, 0, 1)) * glm::scale(glm::mat4(1.0f), Vec3(2, 3, 1));
    const auto a = one_vertex(Vec3(1, 1, 1), glm::normalize(Vec3(1, 1, 0)), {{0, 1.0f}});
    const std::vector<glm::mat4> mats = {m};
    const auto [pd, nd] = skin_one<DualQuaternion>(a, mats);
    const auto [pl, nl] = skin_one<LinearBlend>(a, mats);
    check_near(pd, Vec3(2, 3, 2));
    check_near(pl, Vec3(2, 3, 2));
    // Normals by the inverse transpose: (1/2, 1/3, 0) normalised.
    check_near(nd, glm::normalize(Vec3(0.5f, 1.0f / 3.0f, 0)));
    check_near(nl, glm::normalize(Vec3(0.5f, 1.0f / 3.0f, 0)));
}

TEST_CASE("skinning: one thread and two threads give identical results") {
    SkinningArrays a;
    a.influences = 2;
    const std::size_t n = 40000;  // above the 16384-per-thread split
    for (std::size_t v = 0; v < n; ++v) {
        a.px.push_back(float(v % 100)), a.py.push_back(float(v / 100)), a.pz.push_back(0.0f);
        a.nx.push_back(0.0f), a.ny.push_back(0.0f), a.nz.push_back(1.0f);
        a.joints.insert(a.joints.end(), {std::uint16_t(v % 3), std::uint16_t((v + 1) % 3)});
        a.weights.insert(a.weights.end(), {0.7f, 0.3f});
    }
    const std::vector<glm::mat4> mats = {glm::mat4(1.0f), rotation_about(0.5, Vec3(0, 0, 1)),
                                         glm::translate(glm::mat4(1.0f), Vec3(1, 2, 3))};
    std::vector<LinearBlend::JointData> d;
    LinearBlend::prepare(mats, d);
    std::vector<Vec3> p1(n), n1(n), p2(n), n2(n);
    skin_vertices<LinearBlend>(a, d, p1, n1, 1);
    skin_vertices<LinearBlend>(a, d, p2, n2, 2);
    CHECK(p1 == p2);
    CHECK(n1 == n2);
}

namespace {

/// Random skins for the loop comparisons: `joints` joint matrices (rotations and translations; joint 3 also
/// scales by (1, 2, -0.5), a mirror), and SkinningArrays of n vertices with K sorted, normalised weights.
struct RandomSkin {
    std::vector<glm::mat4> mats, rigid;
    SkinningArrays a;
};

RandomSkin random_skin(std::size_t joints, std::size_t K, std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    RandomSkin r;
    for (std::size_t j = 0; j < joints; ++j)
        r.mats.push_back(glm::translate(glm::mat4(1.0f), Vec3(u(rng), u(rng), u(rng))) *
                         rotation_about(3.0 * u(rng), glm::normalize(Vec3(u(rng), u(rng), 1.0f))) *
                         (j == 3 ? glm::scale(glm::mat4(1.0f), Vec3(1, 2, -0.5f)) : glm::mat4(1.0f)));
    r.rigid = r.mats;
    r.rigid[3] = glm::mat4(1.0f);
    SkinningArrays& a = r.a;
    a.influences = K;
    for (std::size_t v = 0; v < n; ++v) {
        a.px.push_back(u(rng)), a.py.push_back(u(rng)), a.pz.push_back(u(rng));
        const Vec3 nn = glm::normalize(Vec3(u(rng), u(rng), 2.0f));
        a.nx.push_back(nn.x), a.ny.push_back(nn.y), a.nz.push_back(nn.z);
        std::vector<float> w(K);
        float sum = 0.0f;
        for (float& x : w) sum += x = u(rng) + 1.1f;
        std::sort(w.begin(), w.end(), std::greater<>());
        for (std::size_t k = 0; k < K; ++k)
            a.weights.push_back(w[k] / sum), a.joints.push_back(static_cast<std::uint16_t>(rng() % joints));
    }
    return r;
}

/// Negates every third joint's dual quaternion: the same transforms (q and -q), so that the hemisphere test has
/// choices to make.
void flip_some(std::vector<DualQuaternion::JointData>& d) {
    for (std::size_t j = 0; j < d.size(); j += 3)
        for (int i = 0; i < 4; ++i) d[j].q0[i] = -d[j].q0[i], d[j].qe[i] = -d[j].qe[i];
}

/// Runs M::skin on `path` over consecutive ranges and skin_scalar over the same ranges, into outputs at the
/// given offsets (in floats) inside padded buffers, and checks that they agree within (tp, tn).
template <class M>
void compare_with_scalar(const SkinningArrays& a, const std::vector<typename M::JointData>& d, SkinPath path,
                         std::span<const std::size_t> cuts, std::size_t pos_offset, std::size_t nrm_offset, double tp,
                         double tn) {
    const std::size_t n = a.num_vertices();
    // One buffer of floats holds both outputs, from a 64-byte boundary, positions at pos_offset floats and normals
    // a multiple of 64 B further plus nrm_offset: so the two agree modulo 64 B exactly when the offsets agree
    // modulo 16 floats, whatever the allocator returns, and can start 4 B off a Vec3 boundary (alignof(Vec3) is 4).
    const std::size_t region = (3 * n + 16 + 15) / 16 * 16;  // floats per output, a multiple of 64 B
    std::vector<float> buf(2 * region + 16, 9.0f);
    float* base = buf.data() + (16 - reinterpret_cast<std::uintptr_t>(buf.data()) % 64 / 4) % 16;
    const std::span<float> pb(base, region), nb(base + region, region);
    Vec3* p1 = reinterpret_cast<Vec3*>(pb.data() + pos_offset);
    Vec3* n1 = reinterpret_cast<Vec3*>(nb.data() + nrm_offset);
    std::vector<Vec3> p2(n, Vec3(7.0f)), n2(n, Vec3(7.0f));
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        M::skin(a, d, cuts[c], cuts[c + 1], p1, n1, path);
        M::skin_scalar(a, d, cuts[c], cuts[c + 1], p2.data(), n2.data());
    }
    double ep = 0.0, en = 0.0;
    for (std::size_t v = 0; v < n; ++v)
        ep = std::max(ep, double(glm::length(p1[v] - p2[v]))), en = std::max(en, double(glm::length(n1[v] - n2[v])));
    CHECK(ep < tp);
    CHECK(en < tn);
    // Nothing written outside the outputs (the padded buffers still hold 9 there).
    CHECK(std::all_of(pb.begin(), pb.begin() + std::ptrdiff_t(pos_offset), [](float x) { return x == 9.0f; }));
    CHECK(std::all_of(pb.begin() + std::ptrdiff_t(pos_offset + 3 * n), pb.end(), [](float x) { return x == 9.0f; }));
    CHECK(std::all_of(nb.begin(), nb.begin() + std::ptrdiff_t(nrm_offset), [](float x) { return x == 9.0f; }));
    CHECK(std::all_of(nb.begin() + std::ptrdiff_t(nrm_offset + 3 * n), nb.end(), [](float x) { return x == 9.0f; }));
}

}  // namespace

TEST_CASE("skinning: every loop (baseline, AVX2 and AVX-512, plain and streaming stores) matches the one-vertex loop") {
    // skin() runs blocks of 4 (baseline), 8 (AVX2 + FMA) or 16 (AVX-512, LBS only) vertices, with padded copies
    // for partial blocks at the end of a range, and with streaming stores in groups of 16 vertices from the first
    // vertex where both outputs are 64-byte aligned; skin_scalar() is the baseline loop's arithmetic one vertex at
    // a time. Ranges start and end off the 8- and 16-vertex grids, as thread blocks do (the 63-vertex range holds
    // three whole 16-vertex blocks and a partial one, and at least one streamed group wherever the alignment
    // falls), and the outputs start at several offsets, in step and out of step (then streaming falls back to
    // plain stores). Tolerances:
    // - baseline loop: the same IEEE operations in the same order, so equal up to the compiler's freedom to
    //   contract a * b + c into one FMA in one loop and not the other (only with -march that has FMA, where the
    //   AVX2 loop's tolerances apply: normals seen 7.5e-6 off with -march=native); otherwise 2e-6 on values of
    //   size ~3, a few float ulps;
    // - AVX2 loop: FMA rounds once where the scalar loop rounds twice, and the blend sums in another association,
    //   so positions differ by a few ulps (seen up to 7e-7; allowed 2e-6), and normals by more where the blended
    //   3 x 3 is nearly singular (a mirrored joint blended with proper ones: its cofactor amplifies rounding; seen
    //   up to 4.2e-6 of a unit normal; allowed 2e-5);
    // - AVX-512 loop: the AVX2 loop's operations in the same order (checked bitwise in the next test), so the
    //   AVX2 tolerances.
    // Both are far below a wrong lane, slot, sign or joint (errors of order 1).
    const bool avx2 = isa_available(Isa::avx2);
    if (!avx2) MESSAGE("this CPU has no AVX2 + FMA: the AVX2 loop falls back to the baseline loop here");
    if (!isa_available(Isa::avx512))
        MESSAGE("this CPU has no AVX-512: the AVX-512 request runs the " << (avx2 ? "AVX2" : "baseline")
                                                                         << " loop here");
    const std::size_t n = 100;
    const std::vector<std::size_t> cuts = {0, 5, 6, 17, 80, 100};
    for (const std::size_t joints : {7u, 70u}) {  // 70: above DualQuaternion::table_joints (dot per influence)
        for (const std::size_t K : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
            const RandomSkin r = random_skin(joints, K, n, unsigned(3 + K + joints));
            std::vector<LinearBlend::JointData> dl;
            std::vector<DualQuaternion::JointData> dd, dr;
            LinearBlend::prepare(r.mats, dl);
            DualQuaternion::prepare(r.mats, dd);   // the scale/shear pre-pass
            DualQuaternion::prepare(r.rigid, dr);  // the rigid loop
            flip_some(dd), flip_some(dr);
            for (const SkinIsa isa : {SkinIsa::scalar, SkinIsa::avx2, SkinIsa::avx512})
                for (const SkinStores stores : {SkinStores::plain, SkinStores::streaming})
                    for (const auto& [po, no] :
                         {std::pair<std::size_t, std::size_t>{0, 0}, {1, 1}, {2, 2}, {3, 3}, {0, 1}, {2, 0}}) {
                        CAPTURE(joints);
                        CAPTURE(K);
                        CAPTURE(int(isa));
                        CAPTURE(int(stores));
                        CAPTURE(po);
                        CAPTURE(no);
                        const bool wide = runnable_isa(isa) != SkinIsa::scalar || skin_baseline_may_fuse;
                        const double tp = 2e-6, tn = wide ? 2e-5 : 2e-6;
                        compare_with_scalar<LinearBlend>(r.a, dl, {isa, stores}, cuts, po, no, tp, tn);
                        compare_with_scalar<DualQuaternion>(r.a, dd, {isa, stores}, cuts, po, no, tp, tn);
                        compare_with_scalar<DualQuaternion>(r.a, dr, {isa, stores}, cuts, po, no, tp, tn);
                    }
        }
    }
}

TEST_CASE("skinning: the AVX-512 LBS loop gives bitwise the AVX2 loop's results") {
    // The same FMA chains in the same order (blend slot by slot from w_0 M_0, transform, cofactor, determinant,
    // |m|^2, correctly rounded sqrt and division); only the sign of a mirrored blend goes on 1 / |m| instead of
    // on m, and a sign flip is exact. So equality is exact, at every influence count, on both joint counts,
    // over ranges off the 16-vertex grid (partial blocks through the padded copy).
    if (!isa_available(Isa::avx512) || !isa_available(Isa::avx2)) {
        MESSAGE("this CPU lacks AVX-512 or AVX2: nothing to compare (the test above checks the loops that exist)");
        return;
    }
    REQUIRE(runnable_isa(SkinIsa::avx512) == SkinIsa::avx512);  // both loops really run, no fallback
    const std::size_t n = 100;
    const std::vector<std::size_t> cuts = {0, 5, 6, 17, 80, 100};
    for (const std::size_t joints : {7u, 70u})
        for (const std::size_t K : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
            CAPTURE(joints);
            CAPTURE(K);
            const RandomSkin r = random_skin(joints, K, n, unsigned(5 + K + joints));
            std::vector<LinearBlend::JointData> d;
            LinearBlend::prepare(r.mats, d);
            std::vector<Vec3> p1(n), n1(n), p2(n), n2(n);
            for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
                LinearBlend::skin(r.a, d, cuts[c], cuts[c + 1], p1.data(), n1.data(),
                                  {SkinIsa::avx2, SkinStores::plain});
                LinearBlend::skin(r.a, d, cuts[c], cuts[c + 1], p2.data(), n2.data(),
                                  {SkinIsa::avx512, SkinStores::plain});
            }
            CHECK(p1 == p2);
            CHECK(n1 == n2);
        }
}

TEST_CASE("skinning: a large mesh gives identical results on one and two threads, on every path") {
    // Each thread finds its own aligned start for streaming and its own partial blocks: the split must not change
    // any bit, and the result must agree with the one-vertex loop (tolerances of the test above). skin() itself
    // takes default_skin_path(): the widest loop the CPU has (AVX-512, AVX2 + FMA, baseline), plain stores.
    CHECK(default_skin_path().isa == (isa_available(Isa::avx512) ? SkinIsa::avx512
                                      : isa_available(Isa::avx2) ? SkinIsa::avx2
                                                                 : SkinIsa::scalar));
    CHECK(default_skin_path().stores == SkinStores::plain);
    const std::size_t n = 200003;
    const RandomSkin r = random_skin(50, 4, n, 11);
    const auto run = [&](auto method, SkinPath path) {
        using M = decltype(method);
        CAPTURE(int(path.isa));
        CAPTURE(int(path.stores));
        std::vector<typename M::JointData> d;
        M::prepare(r.rigid, d);
        std::vector<Vec3> p1(n), n1(n), p2(n), n2(n), p3(n), n3(n);
        skin_vertices<M>(r.a, d, p1, n1, 1, path);
        skin_vertices<M>(r.a, d, p2, n2, 2, path);
        CHECK(p1 == p2);
        CHECK(n1 == n2);
        M::skin_scalar(r.a, d, 0, n, p3.data(), n3.data());
        double ep = 0.0, en = 0.0;
        for (std::size_t v = 0; v < n; ++v)
            ep = std::max(ep, double(glm::length(p1[v] - p3[v]))),
            en = std::max(en, double(glm::length(n1[v] - n3[v])));
        CHECK(ep < 2e-6);
        CHECK(en < (runnable_isa(path.isa) != SkinIsa::scalar || skin_baseline_may_fuse ? 2e-5 : 2e-6));
    };
    for (const SkinIsa isa : {SkinIsa::scalar, SkinIsa::avx2, SkinIsa::avx512})
        for (const SkinStores stores : {SkinStores::plain, SkinStores::streaming}) {
            run(LinearBlend{}, {isa, stores});
            run(DualQuaternion{}, {isa, stores});
        }
}

TEST_CASE("skinning: DQS with all-zero weights leaves a vertex at its bind pose on every loop") {
    // n = |b0|^2 = 0: the blend is taken as the identity rather than divided by zero.
    const std::vector<glm::mat4> mats = {glm::translate(glm::mat4(1.0f), Vec3(1, 2, 3))};
    std::vector<DualQuaternion::JointData> d;
    DualQuaternion::prepare(mats, d);
    SkinningArrays a = one_vertex(Vec3(0.5f, -1, 2), Vec3(0, 1, 0), {{0, 0.0f}, {0, 0.0f}});
    for (const SkinIsa isa : {SkinIsa::scalar, SkinIsa::avx2, SkinIsa::avx512}) {
        Vec3 p, nn;
        DualQuaternion::skin(a, d, 0, 1, &p, &nn, {isa, SkinStores::plain});
        CHECK(p == Vec3(0.5f, -1, 2));
        CHECK(nn == Vec3(0, 1, 0));
    }
}

// The least a skinning method may offer (per-joint data and a vertex loop): SkinnedSurface compiles and works
// with it, so the surface relies on nothing else of LinearBlend or DualQuaternion.
#include "zahir/surface/skinned_surface.hpp"

namespace {

struct TranslateOnlyArchetype {
    struct JointData {
        Vec3 t;
    };
    static void prepare(std::span<const glm::mat4> mats, std::vector<JointData>& out) {
        out.clear();
        for (const auto& m : mats) out.push_back({Vec3(m[3])});
    }
    static void skin(const SkinningArrays& in, std::span<const JointData> d, std::size_t b, std::size_t e, Vec3* p,
                     Vec3* n) {
        for (std::size_t v = b; v < e; ++v) {
            Vec3 t(0.0f);
            for (std::size_t k = 0; k < in.influences; ++k)
                t += in.weights[v * in.influences + k] * d[in.joints[v * in.influences + k]].t;
            p[v] = Vec3(in.px[v], in.py[v], in.pz[v]) + t;
            n[v] = Vec3(in.nx[v], in.ny[v], in.nz[v]);
        }
    }
};
static_assert(SkinningMethod<TranslateOnlyArchetype>);

/// Two triangles sharing an edge, stored non-indexed (6 file vertices); file vertex 5 sits where vertex 2 is
/// but is bound to another joint, so welding must keep it apart.
SkinnedModel two_triangles() {
    SkinnedModel m;
    m.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
    m.mesh.influences = 1;
    m.mesh.joints = {0, 0, 0, 0, 0, 1};
    m.mesh.weights = {1, 1, 1, 1, 1, 1};
    std::vector<Trs> rest(2);
    m.skeleton = Skeleton(std::vector<Index>{invalid_index, 0}, rest, {"a", "b"}, std::vector<Index>{0, 1},
                          {glm::mat4(1.0f), glm::mat4(1.0f)});
    return m;
}

}  // namespace

TEST_CASE("skinned surface: welding merges only vertices with identical position and skin") {
    SkinnedSurface<TranslateOnlyArchetype> s(two_triangles(), Welding::exact);
    CHECK(s.num_vertices() == 5);  // 1 and 3 merge; 2 and 5 do not (different joints)
    CHECK(s.vertex_of_file()[3] == s.vertex_of_file()[1]);
    CHECK(s.vertex_of_file()[5] != s.vertex_of_file()[2]);
    CHECK(s.face_neighbors()[0][1] == invalid_index);  // edge 1-2 is not shared: 5 is apart from 2
    const std::vector<glm::mat4> mats = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), Vec3(0, 0, 1))};
    s.set_joint_matrices(mats);
    CHECK(s.positions()[s.vertex_of_file()[5]] == Vec3(0, 1, 1));
    CHECK(s.positions()[s.vertex_of_file()[2]] == Vec3(0, 1, 0));
    SkinnedSurface<TranslateOnlyArchetype> raw(two_triangles(), Welding::none);
    CHECK(raw.num_vertices() == 6);
    CHECK(raw.face_neighbors()[0][0] == invalid_index);
}
