#pragma once
// The face scan: one pass over the triangles that lists, for every family at once, the faces its zero set
// crosses, from one sign byte per vertex (contour/sign_pass.hpp). The wide loops are in core/arch/.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include "zahir/contour/sign_pass.hpp"
#include "zahir/core/arch/avx2/face_scan.hpp"
#include "zahir/core/arch/avx512/face_scan.hpp"
#include "zahir/core/arch/isa.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/types.hpp"

namespace zahir {

/// Where one family reads its sign in the per-vertex byte, and whether it culls back faces.
struct SignSelect {
    std::uint8_t positive = sign_bits::value;
    bool cull_back_faces = false;
};

namespace detail {

/// Bit i: edge (v_i, v_i+1) of the face carries a crossing of the family. A vertex is "positive" when its bit
/// is set (f >= 0), so a face has either no crossed edge or exactly two. Culled (0) when no corner is in front.
inline std::uint8_t face_mask(const std::uint8_t* sign, const Triangle& t, const SignSelect& sel) {
    const std::uint8_t s0 = sign[t[0]], s1 = sign[t[1]], s2 = sign[t[2]];
    const unsigned p0 = s0 & sel.positive, p1 = s1 & sel.positive, p2 = s2 & sel.positive;
    if (p0 == p1 && p1 == p2) return 0;
    if (sel.cull_back_faces && !((s0 | s1 | s2) & sign_bits::front)) return 0;
    return static_cast<std::uint8_t>((p0 != p1) | ((p1 != p2) << 1) | ((p2 != p0) << 2));
}

/// One family's crossed faces as the face scan finds them: the faces in increasing order, with their corners
/// and masks (the scan has them at hand; the chaining would otherwise read them again from scattered places).
struct CrossedFaces {
    std::vector<Index> faces;
    std::vector<Triangle> corners;
    std::vector<std::uint8_t> masks;

    std::size_t size() const { return faces.size(); }
    void clear() {
        faces.clear();
        corners.clear();
        masks.clear();
    }
    void push_back(Index f, const Triangle& t, std::uint8_t m) {
        faces.push_back(f);
        corners.push_back(t);
        masks.push_back(m);
    }
    void append(const CrossedFaces& o) {
        faces.insert(faces.end(), o.faces.begin(), o.faces.end());
        corners.insert(corners.end(), o.corners.begin(), o.corners.end());
        masks.insert(masks.end(), o.masks.begin(), o.masks.end());
    }
};

/// The face scan's loops (one Isa, core/arch/isa.hpp). The scalar loop is the default: on the AMD Zen 5 it was
/// measured on it is the fastest (benchmarks/README.md, "Face scan"), as a 16-wide gather there costs more than the
/// 16 scalar loads it replaces; the gather loops (scalar: three indices and three sign bytes a face, eight faces a
/// branch; avx2: 8 faces a step, three 256-bit loads of indices and three 32-bit gathers of sign bytes; avx512: 16
/// faces a step) are kept for CPUs with cheaper gathers and for the benchmark row that compares them.
using ScanIsa = Isa;

/// Bytes the sign buffer the face scan reads holds after the last vertex's (any value): the wide loops read the
/// sign byte of vertex v as the low byte of a 4-byte load at sign + v (v below 2^31: the gathers' offsets are
/// signed 32-bit).
inline constexpr std::size_t sign_padding = 3;

static_assert(sizeof(Triangle) == 3 * sizeof(Index) && sizeof(Index) == 4,
              "the wide face scans read faces as 32-bit words");

/// From face f (f <= end), the first step f + 8i whose 8 faces hold one that changes in `any`, or the first
/// step with fewer than 8 faces left. A function of plain pointers, never inlined, so the loop keeps them, `any`
/// and the face number in registers wherever scan_faces is inlined: written in scan_faces' block lambda (as it
/// was), GCC 12 read the captures from memory and kept the loop's offset there, a store-to-load chain that made
/// the scan take about 1.4 times as long.
[[gnu::noinline]] inline std::size_t next_changed_scalar(const Triangle* tri, const std::uint8_t* sign,
                                                         std::uint8_t any, std::size_t f, std::size_t end) {
    for (; f + 8 <= end; f += 8) {
        unsigned changed = 0;
        for (std::size_t j = f; j < f + 8; ++j) {
            const unsigned s0 = sign[tri[j][0]], s1 = sign[tri[j][1]], s2 = sign[tri[j][2]];
            changed |= (s0 ^ s1) | (s0 ^ s2);
        }
        if (changed & any) return f;
    }
    return f;
}

/// One scan of the triangles for every family at once: crossed[k] lists, in increasing order, the faces that
/// family k's zero set crosses. Split over threads in blocks joined in block order (the same lists for any
/// thread count). `sign` holds a byte per vertex and sign_padding bytes after them. Runs loop `isa`, or the
/// widest below it that the CPU has (the same lists from each), and returns which.
inline ScanIsa scan_faces(std::span<const Triangle> tri, const std::uint8_t* sign, std::span<const SignSelect> families,
                          std::span<CrossedFaces* const> crossed, unsigned threads = 0, ScanIsa isa = ScanIsa::scalar) {
    const std::size_t nf = tri.size(), nk = families.size();
    const ScanIsa run = runnable_isa(isa);
    std::size_t width = 8;
    std::size_t (*next_changed)(const Triangle*, const std::uint8_t*, std::uint8_t, std::size_t, std::size_t) =
        next_changed_scalar;
#if ZAHIR_HAS_AVX512_PATH
    if (run == ScanIsa::avx512) width = 16, next_changed = next_changed_avx512;
#endif
#if ZAHIR_HAS_AVX2_PATH
    if (run == ScanIsa::avx2) next_changed = next_changed_avx2;
#endif
    std::uint8_t any = 0;
    for (const SignSelect& sel : families) any = static_cast<std::uint8_t>(any | sel.positive);
    for (auto* c : crossed) c->clear();
    std::mutex blocks_mutex;
    std::vector<std::pair<std::size_t, std::vector<CrossedFaces>>> blocks;
    parallel_for(
        nf, threads,
        [&](std::size_t begin, std::size_t end) {
            // One block (one thread) appends straight to the lists, which keep their capacity from frame to frame;
            // several fill lists of their own, joined below.
            const bool whole = begin == 0 && end == nf;
            std::vector<CrossedFaces> own(whole ? 0 : nk);
            std::vector<CrossedFaces*> local(nk);
            for (std::size_t k = 0; k < nk; ++k) local[k] = whole ? crossed[k] : &own[k];
            const auto changes = [&](std::size_t f) {
                const Triangle& t = tri[f];
                const unsigned s0 = sign[t[0]], s1 = sign[t[1]], s2 = sign[t[2]];
                return (s0 ^ s1) | (s0 ^ s2);
            };
            // Faces f + j, j < n, with their bit set in `changed`, each family's crossed ones appended in order.
            const auto test = [&](std::size_t f, std::uint32_t changed) {
                for (; changed; changed &= changed - 1) {
                    const std::size_t g = f + static_cast<std::size_t>(std::countr_zero(changed));
                    for (std::size_t k = 0; k < nk; ++k)
                        if (const std::uint8_t m = face_mask(sign, tri[g], families[k]))
                            local[k]->push_back(static_cast<Index>(g), tri[g], m);
                }
            };
            // Bit j: face f + j changes in a family's bit (no branch per face: a step that changes has a few such
            // faces among unchanged ones, a branch on each would be mispredicted).
            const auto changed_in = [&](std::size_t f, std::size_t n) {
                std::uint32_t bits = 0;
                for (std::size_t j = 0; j < n; ++j)
                    bits |= static_cast<std::uint32_t>((changes(f + j) & any) != 0) << j;
                return bits;
            };
            // The common case is that no family changes sign on any face of a step: the loop skips those steps,
            // and the faces of the others (and the last few of the block) go face by face.
            std::size_t f = begin;
            while ((f = next_changed(tri.data(), sign, any, f, end)) + width <= end) {
                test(f, changed_in(f, width));
                f += width;
            }
            test(f, changed_in(f, end - f));
            if (whole) return;
            const std::lock_guard<std::mutex> lock(blocks_mutex);
            blocks.emplace_back(begin, std::move(own));
        },
        32768);
    std::sort(blocks.begin(), blocks.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [begin, local] : blocks)
        for (std::size_t k = 0; k < nk; ++k) crossed[k]->append(local[k]);
    return run;
}

}  // namespace detail

}  // namespace zahir
