// The face scan (contour/extractor.hpp's detail::scan_faces): every loop (scalar, AVX2, AVX-512 where the CPU
// has them) gives exactly the crossed faces, corners and masks of a face-by-face reference, on random sign bytes
// over random triangle lists and on a real torus frame.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "support.hpp"
#include "zahir/contour/frame_extractor.hpp"
#include "zahir/surface/static_surface.hpp"

using namespace zahir;
using detail::CrossedFaces;
using detail::ScanIsa;  // core/arch/isa.hpp's Isa

namespace {

constexpr ScanIsa all_isas[] = {ScanIsa::scalar, ScanIsa::avx2, ScanIsa::avx512};

/// The crossed faces straight from the definition, face by face and family by family (not through face_mask):
/// corner i is positive when its byte has the family's bit; edge (i, i+1) is crossed when its two corners
/// differ; a culling family drops the faces with no corner in front.
std::vector<CrossedFaces> reference(const std::vector<Triangle>& tri, const std::uint8_t* sign,
                                    const std::vector<SignSelect>& families) {
    std::vector<CrossedFaces> out(families.size());
    for (std::size_t f = 0; f < tri.size(); ++f) {
        for (std::size_t k = 0; k < families.size(); ++k) {
            bool p[3], front = false;
            for (int i = 0; i < 3; ++i) {
                p[i] = (sign[tri[f][static_cast<std::size_t>(i)]] & families[k].positive) != 0;
                front = front || (sign[tri[f][static_cast<std::size_t>(i)]] & sign_bits::front) != 0;
            }
            unsigned m = 0;
            for (int i = 0; i < 3; ++i)
                if (p[i] != p[(i + 1) % 3]) m |= 1u << i;
            if (m == 0 || (families[k].cull_back_faces && !front)) continue;
            out[k].push_back(static_cast<Index>(f), tri[f], static_cast<std::uint8_t>(m));
        }
    }
    return out;
}

/// scan_faces with loop `isa` on `threads` threads; checks that it ran the loop it was asked for when the CPU
/// has it (a silent fall back to a narrower loop fails here).
std::vector<CrossedFaces> scan(const std::vector<Triangle>& tri, const std::uint8_t* sign,
                               const std::vector<SignSelect>& families, ScanIsa isa, unsigned threads = 1) {
    std::vector<CrossedFaces> out(families.size());
    std::vector<CrossedFaces*> ptr;
    for (auto& c : out) ptr.push_back(&c);
    const ScanIsa ran = detail::scan_faces(tri, sign, families, ptr, threads, isa);
    CHECK(ran == runnable_isa(isa));
    if (isa_available(isa)) CHECK(ran == isa);
    return out;
}

void check_same(const std::vector<CrossedFaces>& a, const std::vector<CrossedFaces>& b) {
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(a[k].faces == b[k].faces);
        CHECK(a[k].corners == b[k].corners);
        CHECK(a[k].masks == b[k].masks);
    }
}

std::size_t total(const std::vector<CrossedFaces>& c) {
    std::size_t n = 0;
    for (const auto& x : c) n += x.size();
    return n;
}

/// Random faces over `nv` vertices: a quarter of them with a repeated corner (and some all three the same), and
/// the last vertex used by the last face and here and there (its 4-byte load is the one that reaches the padding).
std::vector<Triangle> random_faces(std::size_t nf, Index nv, std::mt19937& rng) {
    std::uniform_int_distribution<Index> vertex(0, nv - 1);
    std::uniform_int_distribution<int> kind(0, 15);
    std::vector<Triangle> tri(nf);
    for (auto& t : tri) {
        t = {vertex(rng), vertex(rng), vertex(rng)};
        const int c = kind(rng);
        if (c < 2) t[1] = t[0];
        else if (c < 3) t[2] = t[1];
        else if (c < 4) t[0] = t[2];
        else if (c < 5) t = {t[0], t[0], t[0]};
        else if (c < 6) t[static_cast<std::size_t>(c % 3)] = nv - 1;
    }
    if (nf > 0) tri.back() = {nv - 1, 0, nv - 1};
    return tri;
}

}  // namespace

TEST_CASE("Face scan: which loops run here") {
    // The test cases below compare every loop; this one says which of them this CPU really runs, so a report
    // that the wide loops match is not read as covering a loop that fell back.
    CHECK(isa_available(ScanIsa::scalar));
    for (const ScanIsa isa : all_isas) {
        const ScanIsa r = runnable_isa(isa);
        CHECK(r <= isa);
        CHECK(isa_available(r));
        if (!isa_available(isa))
            MESSAGE("this CPU has no " << isa_name(isa) << ": asking for it runs the " << isa_name(r) << " loop");
    }
}

TEST_CASE("Face scan: every loop gives the reference's crossed faces on random signs and faces") {
    // Sign bytes of every bit pattern, either everywhere random (nearly every group of 16 faces changes) or one
    // byte for all with a few vertices flipped (nearly every group is skipped, so the wide loops' skip is what
    // is tested); faces over few vertices (many shared and repeated corners) or many; face counts around the
    // multiples of 4, 8 and 16 and the 32768-face block; one family, and four with and without culling, on
    // bits of the byte the frame path does not use too (0x80). The sign buffer is exactly nv + sign_padding
    // bytes (ASan flags a scalar read past it; the gathers' reads are checked by the unreadable-page case
    // below), the padding filled with bytes that differ from every vertex's.
    std::mt19937 rng(5);
    const std::vector<std::vector<SignSelect>> family_sets{
        {{sign_bits::value, false}},
        {{sign_bits::ndotv_nonnegative, false},
         {sign_bits::ndotv_nonnegative, true},
         {sign_bits::kr_sin2_nonnegative, true},
         {0x80, false}},
    };
    const std::size_t sizes[] = {0, 1, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 47, 48, 49, 100, 1001, 32768 + 21};
    std::size_t checked = 0, skipped_groups = 0, crossed = 0;
    for (const Index nv : {Index{1}, Index{2}, Index{5}, Index{61}, Index{4000}}) {
        for (const std::size_t nf : sizes) {
            for (const double flip : {1.0, 0.003}) {
                const auto tri = random_faces(nf, nv, rng);
                const std::unique_ptr<std::uint8_t[]> sign(new std::uint8_t[nv + detail::sign_padding]);
                std::uniform_int_distribution<int> byte(0, 255);
                std::bernoulli_distribution flipped(flip);
                const auto base = static_cast<std::uint8_t>(byte(rng));
                for (Index v = 0; v < nv; ++v) sign[v] = flipped(rng) ? static_cast<std::uint8_t>(byte(rng)) : base;
                for (std::size_t i = 0; i < detail::sign_padding; ++i) sign[nv + i] = static_cast<std::uint8_t>(~base);
                for (const auto& families : family_sets) {
                    const auto want = reference(tri, sign.get(), families);
                    crossed += total(want);
                    std::vector<char> hit(nf, 0);
                    for (const auto& c : want)
                        for (const Index f : c.faces) hit[f] = 1;
                    for (std::size_t g = 0; g + 16 <= nf; g += 16)
                        skipped_groups += std::count(hit.begin() + static_cast<std::ptrdiff_t>(g),
                                                     hit.begin() + static_cast<std::ptrdiff_t>(g + 16), 1) == 0;
                    for (const ScanIsa isa : all_isas) {
                        CAPTURE(isa_name(isa));
                        CAPTURE(nv);
                        CAPTURE(nf);
                        CAPTURE(flip);
                        CAPTURE(families.size());
                        check_same(scan(tri, sign.get(), families, isa), want);
                        ++checked;
                    }
                }
            }
        }
    }
    // Not vacuous: faces crossed, and groups of 16 faces with nothing crossed for the wide loops to skip.
    CHECK(checked == 5 * std::size(sizes) * 2 * 2 * 3);
    CHECK(crossed > 10000);
    CHECK(skipped_groups > 1000);
}

TEST_CASE("Face scan: every loop on two threads gives the one-thread lists (several 32768-face blocks)") {
    std::mt19937 rng(11);
    const Index nv = 50000;
    const auto tri = random_faces(3 * 32768 + 77, nv, rng);
    std::vector<std::uint8_t> sign(nv + detail::sign_padding, 0);
    std::bernoulli_distribution flipped(0.002);
    for (Index v = 0; v < nv; ++v) sign[v] = flipped(rng) ? std::uint8_t{5} : std::uint8_t{2};
    const std::vector<SignSelect> families{{sign_bits::ndotv_nonnegative, true},
                                           {sign_bits::kr_sin2_nonnegative, false}};
    const auto want = reference(tri, sign.data(), families);
    CHECK(total(want) > 500);
    for (const ScanIsa isa : all_isas) {
        CAPTURE(isa_name(isa));
        check_same(scan(tri, sign.data(), families, isa, 2), want);
    }
}

TEST_CASE("Face scan: every loop gives the reference's crossed faces on a torus frame, four families, six eyes") {
    // The signs of a real frame (the sign pass's, in FrameScratch's padded buffer): silhouettes and suggestive
    // lines run along rows of neighbouring faces, so the crossed faces come in runs, unlike the random lists.
    const StaticSurface s(test::torus(300, 200));
    const float fs = s.feature_size();
    const std::vector<FrameFamily> families{Silhouette{}, LocallyVisibleSilhouette{}, SuggestiveContour{fs},
                                            SuggestiveHighlight{fs}};
    const std::vector<SignSelect> sel = detail::frame_selects(families);
    const std::vector<Triangle> tri(s.triangles().begin(), s.triangles().end());
    const auto b = s.bounding_sphere();
    std::size_t crossed = 0;
    for (int e = 0; e < 6; ++e) {
        const float a = 0.9f * static_cast<float>(e) + 0.3f;
        const Vec3 dir = glm::normalize(Vec3(std::cos(a), std::sin(a), 0.6f - 0.25f * static_cast<float>(e)));
        const LineView view{b.center + (2.5f + 0.4f * static_cast<float>(e)) * b.radius * dir, {}};
        const SignPassInput in = detail::frame_sign_input(s, view, families, false);
        FrameScratch scratch;
        detail::frame_signs_and_faces(s, in, sel, scratch, 1);
        REQUIRE(scratch.signs.size() == s.num_vertices() + detail::sign_padding);
        const auto want = reference(tri, scratch.signs.data(), sel);
        // frame_signs_and_faces ran the default loop (the scalar one).
        check_same(scratch.crossed, want);
        for (const ScanIsa isa : all_isas) {
            CAPTURE(isa_name(isa));
            check_same(scan(tri, scratch.signs.data(), sel, isa), want);
        }
        crossed += total(want);
        CHECK(want[0].size() > 300);  // silhouettes from every eye
    }
    CHECK(crossed > 6 * 1000);
}

#if defined(__linux__)
TEST_CASE("Face scan: no loop reads past the sign buffer's padding (buffer ending at an unreadable page)") {
    // ASan does not see the gathers' reads, so the buffer of nv + sign_padding bytes ends exactly where an
    // unreadable page starts: a loop that read a byte past the padding would stop the test with SIGSEGV.
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    void* mem = mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    REQUIRE(mem != MAP_FAILED);
    REQUIRE(mprotect(static_cast<char*>(mem) + page, page, PROT_NONE) == 0);
    const Index nv = 1000;
    std::uint8_t* sign = static_cast<std::uint8_t*>(mem) + page - (nv + detail::sign_padding);
    std::mt19937 rng(3);
    std::bernoulli_distribution flipped(0.01);
    for (Index v = 0; v < nv + detail::sign_padding; ++v) sign[v] = flipped(rng) ? std::uint8_t{4} : std::uint8_t{1};
    // Faces over the last vertices (the 4-byte reads at nv - 1 reach the buffer's last byte) and the rest.
    auto tri = random_faces(4099, nv, rng);
    for (std::size_t f = 0; f < tri.size(); f += 3) tri[f] = {nv - 1, nv - 2, nv - 1 - static_cast<Index>(f % 7)};
    const std::vector<SignSelect> families{{sign_bits::ndotv_nonnegative, false},
                                           {sign_bits::kr_sin2_nonnegative, false}};
    const auto want = reference(tri, sign, families);
    CHECK(total(want) > 100);
    for (const ScanIsa isa : all_isas) {
        CAPTURE(isa_name(isa));
        check_same(scan(tri, sign, families, isa), want);
    }
    munmap(mem, 2 * page);
}
#endif
