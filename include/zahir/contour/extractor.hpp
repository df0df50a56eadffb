#pragma once
// ContourExtractor: zero sets of per-vertex functions, found on edges and chained into polylines by walking
// across shared edges to adjacent faces (the Zahir paper's MeshTraversal through the 1-ring).

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <mutex>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/polyline.hpp"
#include "zahir/contour/sign_pass.hpp"
#include "zahir/contour/view.hpp"
#include "zahir/core/parallel.hpp"
#include "zahir/core/simd.hpp"

namespace zahir {

/// Inputs of one zero-set extraction, as flat arrays (the plain core below is not a template on the surface).
struct ZeroSetInput {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;
    std::span<const Triangle> triangles;
    std::span<const FaceNeighbors> neighbors;
    std::span<const float> values;  // one per vertex
    std::span<const float> tests;   // one per vertex, or empty for no test
    std::span<const float> ndotv;   // one per vertex
    Vec3 eye{0.0f};
    bool cull_back_faces = false;
    LineFamily family = LineFamily::silhouette;
    std::span<const Vec3> gradients;  // of `values`, one per vertex: only for a HermiteZeroCrossing
    TestRule test_rule = TestRule::nonnegative;  // where `tests` keeps the line (see TestRule)
};

/// The test rule of a family: its `rule` member where it has one (SuggestiveLine), else Zahir's.
template <class F>
TestRule test_rule_of(const F& f) {
    if constexpr (requires { { f.rule } -> std::convertible_to<TestRule>; }) return f.rule;
    else return TestRule::nonnegative;
}

namespace detail {

/// Splits a polyline where `rule` drops it (TestRule::nonnegative: where the interpolated test goes negative),
/// cutting each run at the zero of the test (or, for TestRule::rtsc, of n.v, when that is what changed sign)
/// between its last kept and first dropped point. A closed line with a dropped stretch becomes open runs.
inline void split_by_test(Polyline&& line, std::vector<Polyline>& out, TestRule rule = TestRule::nonnegative) {
    auto& p = line.points;
    const bool rtsc = rule == TestRule::rtsc;
    const auto keeps = [rtsc](const LinePoint& q) { return rtsc ? (q.test >= 0.0f) == (q.ndotv >= 0.0f) : q.test >= 0.0f; };
    const auto kept = [&](std::size_t i) { return keeps(p[i]); };
    bool all = true, none = true;
    for (std::size_t i = 0; i < p.size(); ++i) (kept(i) ? none : all) = false;
    if (all) {
        out.push_back(std::move(line));
        return;
    }
    if (none) return;
    const bool wrap = line.closed;
    if (wrap) {
        // Start at a kept point that follows a dropped one; the run it starts then begins with the cut
        // between the last point and the first (the closing segment).
        std::size_t start = 0;
        while (!(kept(start) && !kept((start + p.size() - 1) % p.size()))) ++start;
        std::rotate(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(start), p.end());
        line.closed = false;
    }
    const auto cut = [&](const LinePoint& a, const LinePoint& b) {
        // The function that changed sign between a and b: the test, or (RTSC's rule, the test's sign the same
        // at both) n.v.
        const bool on_ndotv = rtsc && (a.test >= 0.0f) == (b.test >= 0.0f);
        const float fa = on_ndotv ? a.ndotv : a.test, fb = on_ndotv ? b.ndotv : b.test;
        const float s = fa / (fa - fb);
        LinePoint c = keeps(a) ? a : b;
        c.position = a.position + s * (b.position - a.position);
        c.normal = glm::normalize(a.normal + s * (b.normal - a.normal));
        c.value = a.value + s * (b.value - a.value);
        c.ndotv = on_ndotv ? 0.0f : a.ndotv + s * (b.ndotv - a.ndotv);
        c.depth = a.depth + s * (b.depth - a.depth);
        c.test = on_ndotv ? a.test + s * (b.test - a.test) : 0.0f;
        return c;
    };
    Polyline run{line.family, false, {}};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (kept(i)) {
            if (run.points.empty() && i > 0) run.points.push_back(cut(p[i - 1], p[i]));
            if (run.points.empty() && i == 0 && wrap) run.points.push_back(cut(p.back(), p[0]));
            run.points.push_back(p[i]);
        } else if (!run.points.empty()) {
            run.points.push_back(cut(p[i - 1], p[i]));
            if (run.points.size() >= 2) out.push_back(std::move(run));
            run = Polyline{line.family, false, {}};
        }
    }
    if (run.points.size() >= 2) out.push_back(std::move(run));
}

}  // namespace detail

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

/// The face scan's loops: scan_faces runs the one asked for, or the widest below it that the CPU has. The
/// scalar loop is the default: on the AMD Zen 5 it was measured on it is the fastest (benchmarks/README.md, "Face
/// scan"), as a 16-wide gather there costs more than the 16 scalar loads it replaces; the gather loops are kept for CPUs with
/// cheaper gathers and for the benchmark row that compares them.
enum class ScanIsa : std::uint8_t {
    scalar,  // three indices and three sign bytes a face (six loads), eight faces a branch
    avx2,    // 8 faces a step: three 256-bit loads of indices, three 32-bit gathers of sign bytes
    avx512,  // 16 faces a step: three 512-bit loads, three gathers
};

/// Bytes the sign buffer the face scan reads holds after the last vertex's (any value): the wide loops read the
/// sign byte of vertex v as the low byte of a 4-byte load at sign + v (v below 2^31: the gathers' offsets are
/// signed 32-bit).
inline constexpr std::size_t sign_padding = 3;

/// Whether the loop `isa` can run here (compiled in, and the CPU has the instructions).
inline bool scan_isa_available(ScanIsa isa) {
    switch (isa) {
        case ScanIsa::avx512:
#if ZAHIR_HAS_AVX512_PATH
            return simd::cpu_has_avx512();
#else
            return false;
#endif
        case ScanIsa::avx2:
#if ZAHIR_HAS_AVX2_PATH
            return simd::cpu_has_avx2_fma();
#else
            return false;
#endif
        case ScanIsa::scalar: break;
    }
    return true;
}

/// The widest of `isa` and below that can run here (what scan_faces asked for `isa` actually runs).
inline ScanIsa runnable_scan_isa(ScanIsa isa) {
    if (isa == ScanIsa::avx512 && !scan_isa_available(ScanIsa::avx512)) isa = ScanIsa::avx2;
    if (isa == ScanIsa::avx2 && !scan_isa_available(ScanIsa::avx2)) isa = ScanIsa::scalar;
    return isa;
}

static_assert(sizeof(Triangle) == 3 * sizeof(Index) && sizeof(Index) == 4,
              "the wide face scans read faces as 32-bit words");

// The wide loops find the next group of faces where some corner's sign byte differs from another's in a bit of
// `any` (the families' bits), and leave the faces of that group to the scalar code. The 3n indices of n faces,
// read as a flat array w[0..3n), and their gathered sign words g[i] = 4 bytes at sign + w[i] (the sign byte in
// the low one): face j changes when (g[3j] ^ g[3j+1]) | (g[3j+1] ^ g[3j+2]) has a bit of `any`, i.e. the XOR
// of each word with the next, d[i] = g[i] ^ g[i+1], tested at the positions i with i % 3 != 2.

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

/// The lanes l of a vector of `width` words holding flat positions start + l with (start + l) % 3 != 2.
inline constexpr std::uint32_t corner_pair_lanes(unsigned start, unsigned width) {
    std::uint32_t m = 0;
    for (unsigned l = 0; l < width; ++l)
        if ((start + l) % 3 != 2) m |= 1u << l;
    return m;
}

#if ZAHIR_HAS_AVX512_PATH
/// next_changed_scalar with 16 faces a step, the sign bytes gathered.
ZAHIR_TARGET_AVX512 inline std::size_t next_changed_avx512(const Triangle* tri, const std::uint8_t* sign,
                                                           std::uint8_t any, std::size_t f, std::size_t end) {
    const __m512i bits = _mm512_set1_epi32(any), zero = _mm512_setzero_si512();
    constexpr auto all = static_cast<__mmask16>(0xffff);
    constexpr auto ka = static_cast<__mmask16>(corner_pair_lanes(0, 16)),
                   kb = static_cast<__mmask16>(corner_pair_lanes(16, 16)),
                   kc = static_cast<__mmask16>(corner_pair_lanes(32, 16));
    for (; f + 16 <= end; f += 16) {
        const auto* w = reinterpret_cast<const char*>(tri + f);
        // The masked forms with every lane set: GCC 12's unmasked ones start from an undefined vector, which
        // -Wmaybe-uninitialized reports.
        const __m512i ga = _mm512_mask_i32gather_epi32(zero, all, _mm512_loadu_si512(w), sign, 1);
        const __m512i gb = _mm512_mask_i32gather_epi32(zero, all, _mm512_loadu_si512(w + 64), sign, 1);
        const __m512i gc = _mm512_mask_i32gather_epi32(zero, all, _mm512_loadu_si512(w + 128), sign, 1);
        // valignd: the 16 words after each (the last lane of gc is position 47, never tested).
        const __m512i da = _mm512_xor_si512(ga, _mm512_maskz_alignr_epi32(all, gb, ga, 1));
        const __m512i db = _mm512_xor_si512(gb, _mm512_maskz_alignr_epi32(all, gc, gb, 1));
        const __m512i dc = _mm512_xor_si512(gc, _mm512_maskz_alignr_epi32(all, gc, gc, 1));
        if (_mm512_mask_test_epi32_mask(ka, da, bits) | _mm512_mask_test_epi32_mask(kb, db, bits) |
            _mm512_mask_test_epi32_mask(kc, dc, bits))
            return f;
    }
    return f;
}
#endif

#if ZAHIR_HAS_AVX2_PATH
/// next_changed_scalar with the sign bytes gathered, in AVX2 alone.
ZAHIR_TARGET_AVX2_FMA inline std::size_t next_changed_avx2(const Triangle* tri, const std::uint8_t* sign,
                                                           std::uint8_t any, std::size_t f, std::size_t end) {
    // `any` in the tested lanes of each vector, 0 in the others.
    std::int32_t lanes[3][8];
    for (unsigned v = 0; v < 3; ++v)
        for (unsigned l = 0; l < 8; ++l) lanes[v][l] = corner_pair_lanes(8 * v, 8) >> l & 1u ? any : 0;
    const __m256i ba = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lanes[0])),
                  bb = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lanes[1])),
                  bc = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lanes[2]));
    const __m256i rotate = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 0);
    const auto* s = reinterpret_cast<const int*>(sign);
    for (; f + 8 <= end; f += 8) {
        const auto* w = reinterpret_cast<const __m256i*>(tri + f);
        const __m256i ga = _mm256_i32gather_epi32(s, _mm256_loadu_si256(w), 1);
        const __m256i gb = _mm256_i32gather_epi32(s, _mm256_loadu_si256(w + 1), 1);
        const __m256i gc = _mm256_i32gather_epi32(s, _mm256_loadu_si256(w + 2), 1);
        const __m256i ra = _mm256_permutevar8x32_epi32(ga, rotate), rb = _mm256_permutevar8x32_epi32(gb, rotate),
                      rc = _mm256_permutevar8x32_epi32(gc, rotate);
        const __m256i da = _mm256_xor_si256(ga, _mm256_blend_epi32(ra, rb, 0x80));
        const __m256i db = _mm256_xor_si256(gb, _mm256_blend_epi32(rb, rc, 0x80));
        const __m256i dc = _mm256_xor_si256(gc, rc);
        const __m256i t = _mm256_or_si256(_mm256_and_si256(da, ba),
                                          _mm256_or_si256(_mm256_and_si256(db, bb), _mm256_and_si256(dc, bc)));
        if (!_mm256_testz_si256(t, t)) return f;
    }
    return f;
}
#endif

/// One scan of the triangles for every family at once: crossed[k] lists, in increasing order, the faces that
/// family k's zero set crosses. Split over threads in blocks joined in block order (the same lists for any
/// thread count). `sign` holds a byte per vertex and sign_padding bytes after them. Runs loop `isa`, or the
/// widest below it that the CPU has (the same lists from each), and returns which.
inline ScanIsa scan_faces(std::span<const Triangle> tri, const std::uint8_t* sign, std::span<const SignSelect> families,
                          std::span<CrossedFaces* const> crossed, unsigned threads = 0, ScanIsa isa = ScanIsa::scalar) {
    const std::size_t nf = tri.size(), nk = families.size();
    const ScanIsa run = runnable_scan_isa(isa);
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
    parallel_for(nf, threads, [&](std::size_t begin, std::size_t end) {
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
            for (std::size_t j = 0; j < n; ++j) bits |= static_cast<std::uint32_t>((changes(f + j) & any) != 0) << j;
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
    }, 32768);
    std::sort(blocks.begin(), blocks.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [begin, local] : blocks)
        for (std::size_t k = 0; k < nk; ++k) crossed[k]->append(local[k]);
    return run;
}

/// Hint to the processor that `p` will be read soon (a no-op without GCC/Clang builtins).
inline void prefetch(const void* p) {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
}

/// Sorts `keys` by their high 32 bits, whose values are below 2^key_bits (LSD radix sort, stable); `tmp` is
/// scratch. As few passes as 11-bit digits allow, the bits split evenly between them (16 bits: two passes of 256
/// buckets, not 2048 + 32), and every pass's histogram counted in one read of the keys: a frame sorts a few
/// thousand keys, where clearing and summing the buckets costs as much as moving the keys.
inline void radix_sort_high(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp, int key_bits) {
    constexpr int max_digit = 11, max_passes = 3;
    const int passes = std::clamp((key_bits + max_digit - 1) / max_digit, 1, max_passes);
    const int digit = (key_bits + passes - 1) / passes;
    const std::uint64_t mask = (std::uint64_t{1} << digit) - 1;
    const std::size_t buckets = std::size_t{1} << digit;
    tmp.resize(keys.size());
    std::array<std::array<std::uint32_t, std::size_t{1} << max_digit>, max_passes> count;
    for (int p = 0; p < passes; ++p) std::fill_n(count[static_cast<std::size_t>(p)].begin(), buckets, 0u);
    for (const std::uint64_t x : keys)
        for (int p = 0; p < passes; ++p) ++count[static_cast<std::size_t>(p)][(x >> (32 + p * digit)) & mask];
    for (int p = 0; p < passes; ++p) {
        auto& c = count[static_cast<std::size_t>(p)];
        std::uint32_t sum = 0;
        for (std::size_t b = 0; b < buckets; ++b) {
            const std::uint32_t n = c[b];
            c[b] = sum;
            sum += n;
        }
        const int shift = 32 + p * digit;
        for (const std::uint64_t x : keys) tmp[c[(x >> shift) & mask]++] = x;
        keys.swap(tmp);
    }
}

/// A family's value, test and n.v at one vertex, as the chaining reads them.
struct VertexSample {
    float value = 0.0f, test = 0.0f, ndotv = 0.0f;
};

/// A vertex of a crossed face as the walk reads it: gathered once per family and frame, so the walk reads one
/// compact table instead of scattered per-vertex arrays (position, normal and the curvature terms of vertices
/// a few kilobytes apart in the mesh: a dependent cache miss per step otherwise).
struct ChainVertex {
    Vec3 position{0.0f};
    Vec3 normal{0.0f};
    Index id = 0;
    VertexSample sample;
};

inline constexpr std::uint32_t no_record = 0xffffffffu;

/// A crossed face as the walk reads it: its corners' entries in the vertex table and, across each crossed edge,
/// the record of the neighbour (no_record at a boundary or when the neighbour has no crossing) and the
/// number of that edge in the neighbour (-1 when unpaired).
struct ChainFace {
    std::array<std::uint32_t, 3> slot{};
    std::array<std::uint32_t, 3> next{no_record, no_record, no_record};
    std::array<std::int8_t, 3> entry{-1, -1, -1};
    std::uint8_t mask = 0;
};

/// Buffers of one family's chaining, reused from frame to frame.
struct ChainScratch {
    std::vector<std::uint64_t> keys, tmp;  // (vertex << 32 | corner), sorted to give each vertex one entry
    std::vector<std::uint64_t> edges;      // (vertex pair << 32 | corner), sorted to pair the crossed edges
    std::vector<ChainVertex> vertices;
    std::vector<ChainFace> faces;
    std::vector<std::uint8_t> visited;
};

/// Chains one family's crossed faces (from scan_faces) into polylines, splitting them by the test when there
/// is one. `sample(v)` gives the value, test and n.v at a vertex of a crossed face (read from arrays by the
/// generic path, computed on demand by the frame path), called once per such vertex, in increasing vertex
/// order (and `sample.prefetch(v)` a few vertices ahead when the sampler has it); `in` gives the positions and
/// normals (the topology comes with the crossed faces' corners). The crossed faces and their vertices are first
/// gathered into compact records (the vertices by a radix sort of the corners, the neighbours across crossed
/// edges by a radix sort of those edges: no scattered access; the vertices' data read in increasing order with
/// prefetching, so the cache misses overlap), then the walk goes from record to record, face to adjacent face
/// across shared edges. Each crossing is computed from the edge's lower-numbered vertex, so the two faces of an
/// edge agree on it bit for bit.
template <ZeroCrossing Z, class Sampler>
std::vector<Polyline> chain_crossed_faces(const ZeroSetInput& in, const Z& crossing, const Sampler& sample,
                                          bool has_test, const CrossedFaces& crossed, ChainScratch& cs) {
    const std::size_t nc = crossed.size();
    constexpr std::size_t ahead = 32;  // prefetch distance, in records or vertices
    // 1. Records, and each distinct vertex once (sorted corners).
    auto& verts = cs.vertices;
    auto& faces = cs.faces;
    auto& keys = cs.keys;
    faces.resize(nc);
    keys.resize(3 * nc);
    for (std::size_t r = 0; r < nc; ++r) {
        faces[r] = ChainFace{};
        faces[r].mask = crossed.masks[r];
        for (std::size_t c = 0; c < 3; ++c)
            keys[3 * r + c] = std::uint64_t{crossed.corners[r][c]} << 32 | (3 * r + c);
    }
    radix_sort_high(keys, cs.tmp, std::max(1, static_cast<int>(std::bit_width(in.positions.size()))));
    verts.clear();
    for (const std::uint64_t k : keys) {
        const auto v = static_cast<Index>(k >> 32);
        const auto corner = static_cast<std::size_t>(k & 0xffffffffu);
        // Made in place: a pushed temporary was built on the stack and copied back over the id just stored.
        if (verts.empty() || verts.back().id != v) verts.emplace_back().id = v;
        faces[corner / 3].slot[corner % 3] = static_cast<std::uint32_t>(verts.size() - 1);
    }
    // 2. Positions, normals and samples in increasing vertex order.
    for (std::size_t i = 0; i < verts.size(); ++i) {
        if (i + ahead < verts.size()) {
            const Index w = verts[i + ahead].id;
            prefetch(&in.positions[w]);
            prefetch(&in.normals[w]);
            if constexpr (requires { sample.prefetch(w); }) sample.prefetch(w);
        }
        ChainVertex& x = verts[i];
        x.position = in.positions[x.id];
        x.normal = in.normals[x.id];
        x.sample = sample(x.id);
    }
    // 3. Across each crossed edge: the other record that carries the same edge (the same two vertices), and the
    // edge's number there, by a radix sort of the crossed edges on their vertex pair (no read of the mesh's
    // neighbour table, whose entries for the crossed faces are scattered cache misses). An edge of a manifold
    // mesh has at most two faces, which are then the faces face_neighbors pairs; an edge found on one crossed face
    // only (a boundary, or a neighbour without a crossing or culled) or on more than two is left unpaired.
    auto& edges = cs.edges;
    edges.clear();
    const std::size_t nu = verts.size();
    const int slot_bits = std::max(1, static_cast<int>(std::bit_width(nu)));
    for (std::size_t r = 0; r < nc; ++r)
        for (std::size_t e = 0; e < 3; ++e)
            if (faces[r].mask >> e & 1) {
                const std::uint64_t a = faces[r].slot[e], b = faces[r].slot[(e + 1) % 3];
                const std::uint64_t key = std::min(a, b) << slot_bits | std::max(a, b);
                edges.push_back(key << 32 | (3 * r + e));
            }
    if (2 * slot_bits <= 32) radix_sort_high(edges, cs.tmp, 2 * slot_bits);
    else std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i + 1;
        while (j < edges.size() && edges[j] >> 32 == edges[i] >> 32) ++j;
        if (j == i + 2) {
            const auto c0 = static_cast<std::size_t>(edges[i] & 0xffffffffu), c1 = static_cast<std::size_t>(edges[i + 1] & 0xffffffffu);
            const std::size_t r0 = c0 / 3, e0 = c0 % 3, r1 = c1 / 3, e1 = c1 % 3;
            if (r0 != r1) {
                faces[r0].next[e0] = static_cast<std::uint32_t>(r1);
                faces[r0].entry[e0] = static_cast<std::int8_t>(e1);
                faces[r1].next[e1] = static_cast<std::uint32_t>(r0);
                faces[r1].entry[e1] = static_cast<std::int8_t>(e0);
            }
        }
        i = j;
    }

    const auto point_on = [&](std::size_t r, int e) {
        const auto ue = static_cast<std::size_t>(e);
        const ChainVertex* va = &verts[faces[r].slot[ue]];
        const ChainVertex* vb = &verts[faces[r].slot[(ue + 1) % 3]];
        if (va->id > vb->id) std::swap(va, vb);
        const Index a = va->id, b = vb->id;
        const VertexSample &sa = va->sample, &sb = vb->sample;
        const float fa = sa.value, fb = sb.value;
        float t = 0.0f;
        if constexpr (HermiteZeroCrossing<Z>) {
            const Vec3 edge = vb->position - va->position;
            t = static_cast<float>(crossing(fa, fb, glm::dot(in.gradients[a], edge), glm::dot(in.gradients[b], edge)));
        } else {
            t = static_cast<float>(crossing(fa, fb));
        }
        t = std::clamp(t, 0.0f, 1.0f);
        LinePoint p;
        p.edge = {a, b};
        p.t = t;
        p.face = crossed.faces[r];
        p.position = va->position + t * (vb->position - va->position);
        const Vec3 n = va->normal + t * (vb->normal - va->normal);
        const float len = glm::length(n);
        p.normal = len > 0.0f ? n / len : va->normal;
        p.value = fa + t * (fb - fa);
        p.test = has_test ? sa.test + t * (sb.test - sa.test) : 0.0f;
        p.ndotv = sa.ndotv + t * (sb.ndotv - sa.ndotv);
        p.depth = glm::distance(in.eye, p.position);
        return p;
    };
    const auto other_edge = [&](std::size_t r, int e) {
        const std::uint8_t m = faces[r].mask;
        for (int j = 0; j < 3; ++j)
            if (j != e && (m >> j & 1)) return j;
        return -1;
    };
    auto& visited = cs.visited;
    visited.assign(nc, 0);
    // Walks out of record `start` through edge `e`, appending crossings until a boundary, a face without a
    // crossing, or `start` again (then the line is closed).
    const auto walk = [&](std::size_t start, int e, std::vector<LinePoint>& out) {
        std::size_t r = start;
        for (;;) {
            out.push_back(point_on(r, e));
            const auto ue = static_cast<std::size_t>(e);
            const std::uint32_t q = faces[r].next[ue];
            if (q == no_record) return false;
            if (q == start) return true;
            if (visited[q]) return false;  // only on inconsistent topology
            const int j = faces[r].entry[ue];
            if (j < 0) return false;
            visited[q] = 1;
            const int next = other_edge(q, j);
            if (next < 0) return false;
            r = q;
            e = next;
        }
    };

    std::vector<Polyline> lines;
    std::vector<LinePoint> backward;
    for (std::size_t k = 0; k < nc; ++k) {
        if (visited[k]) continue;
        visited[k] = 1;
        const int ea = other_edge(k, -1);
        const int eb = other_edge(k, ea);
        Polyline line{in.family, false, {}};
        if (walk(k, eb, line.points)) {
            line.closed = true;
        } else {
            backward.clear();
            walk(k, ea, backward);
            line.points.insert(line.points.begin(), backward.rbegin(), backward.rend());
        }
        if (has_test) detail::split_by_test(std::move(line), lines, in.test_rule);
        else lines.push_back(std::move(line));
    }
    return lines;
}

}  // namespace detail

/// Buffers an extraction reuses from frame to frame.
struct ZeroSetScratch {
    std::vector<std::uint8_t> signs;
    detail::CrossedFaces crossed;
    detail::ChainScratch chain;
};

/// The plain core: the zero set of `in.values` (every vertex's value given), found on edges and chained face
/// to face. The frame extractor (contour/frame.hpp) shares its face scan and chaining but computes only signs
/// for every vertex.
template <ZeroCrossing Z>
std::vector<Polyline> extract_zero_set(const ZeroSetInput& in, const Z& crossing, ZeroSetScratch& scratch) {
    auto& signs = scratch.signs;
    // The sign bytes make the face scan read a quarter of what the values would take.
    signs.resize(in.values.size() + detail::sign_padding);
    const bool cull = in.cull_back_faces;
    parallel_for(in.values.size(), 0, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v)
            signs[v] = static_cast<std::uint8_t>((in.values[v] >= 0.0f ? sign_bits::value : 0) |
                                                 (cull && in.ndotv[v] > 0.0f ? sign_bits::front : 0));
    }, 32768);
    const SignSelect sel{sign_bits::value, cull};
    detail::CrossedFaces* crossed[1] = {&scratch.crossed};
    detail::scan_faces(in.triangles, signs.data(), std::span<const SignSelect>(&sel, 1), crossed);
    const bool has_test = !in.tests.empty();
    const auto sample = [&](Index v) {
        return detail::VertexSample{in.values[v], has_test ? in.tests[v] : 0.0f, in.ndotv[v]};
    };
    return detail::chain_crossed_faces(in, crossing, sample, has_test, scratch.crossed, scratch.chain);
}

// ---------------------------------------------------------------------------------------------------------------
// The frame path: every family of a frame from one sign pass and one face scan, with n.v, kr and D_w kr
// computed only at the vertices of crossed faces (a few thousand of a million). Same lines as extract_zero_set
// given the full view terms: the sign bytes are the values' signs (sign_pass.hpp), the per-vertex values are the
// same expressions (SignPassFunction), and the face scan and chaining are the same code.

/// The families the frame path draws: those whose value and test are per-vertex expressions of n.v, kr and
/// D_w kr (contour/functions.hpp's SignPassFunction).
using FrameFamily = std::variant<Silhouette, LocallyVisibleSilhouette, SuggestiveContour, SuggestiveHighlight>;

template <class F>
inline constexpr bool is_frame_family = false;
template <>
inline constexpr bool is_frame_family<Silhouette> = true;
template <>
inline constexpr bool is_frame_family<LocallyVisibleSilhouette> = true;
template <>
inline constexpr bool is_frame_family<SuggestiveContour> = true;
template <>
inline constexpr bool is_frame_family<SuggestiveHighlight> = true;

/// Buffers the frame path reuses from frame to frame.
struct FrameScratch {
    std::vector<std::uint8_t> signs;
    std::vector<detail::CrossedFaces> crossed;
    std::vector<detail::ChainScratch> chains;  // one per block of families chained together
};

namespace detail {

inline bool frame_needs_curvature(std::span<const FrameFamily> families) {
    bool any = false;
    for (const auto& f : families) any |= std::visit([](const auto& g) { return needs_curvature<std::decay_t<decltype(g)>>; }, f);
    return any;
}

/// What the sign pass of a frame reads: curvature when a family needs it or `with_curvature`.
template <TopologicalSurface S>
SignPassInput frame_sign_input(const S& surface, const LineView& view, std::span<const FrameFamily> families,
                               bool with_curvature) {
    SignPassInput in{surface.positions(), surface.normals(), nullptr, nullptr, view.eye};
    if (with_curvature || frame_needs_curvature(families)) {
        // A surface that caches its curvature (SurfaceBase; contour/ridges.hpp's CurvedSurface).
        if constexpr (requires {
                          { surface.curvature() } -> std::convertible_to<const PrincipalCurvatures&>;
                          { surface.curvature_derivatives() } -> std::convertible_to<const CurvatureDerivatives&>;
                      }) {
            in.curvature = &surface.curvature();
            in.derivatives = &surface.curvature_derivatives();
        } else {
            throw std::invalid_argument("zahir: this line family needs curvature, which this surface type does not "
                                        "provide (curvature() and curvature_derivatives())");
        }
    }
    // A surface that keeps a compact copy of these inputs while it stays still (SurfaceBase): the same signs.
    if constexpr (requires { { surface.still_view_geometry(true) } -> std::convertible_to<const CompactViewGeometry*>; })
        in.compact = surface.still_view_geometry(in.curvature != nullptr);
    return in;
}

/// Where each family reads its sign in the sign byte, and whether it culls back faces.
inline std::vector<SignSelect> frame_selects(std::span<const FrameFamily> families) {
    std::vector<SignSelect> sel(families.size());
    for (std::size_t k = 0; k < families.size(); ++k)
        sel[k] = std::visit([](const auto& g) {
            using F = std::decay_t<decltype(g)>;
            return SignSelect{F::sign_source == SignSource::ndotv ? sign_bits::ndotv_nonnegative
                                                                  : sign_bits::kr_sin2_nonnegative,
                              F::cull_back_faces};
        }, families[k]);
    return sel;
}

/// Steps 1 and 2 of the frame path: the sign bytes (scratch.signs) and every family's crossed faces
/// (scratch.crossed).
template <TopologicalSurface S>
void frame_signs_and_faces(const S& surface, const SignPassInput& in, std::span<const SignSelect> sel,
                           FrameScratch& scratch, unsigned threads) {
    const std::size_t nk = sel.size();
    scratch.signs.resize(in.positions.size() + sign_padding);
    sign_pass(in, std::span(scratch.signs).first(in.positions.size()), threads);
    scratch.crossed.resize(nk);
    std::vector<CrossedFaces*> crossed(nk);
    for (std::size_t k = 0; k < nk; ++k) crossed[k] = &scratch.crossed[k];
    scan_faces(surface.triangles(), scratch.signs.data(), sel, crossed, threads);
}

/// A frame family's value, test and n.v at a vertex, from the view terms computed there (what
/// compute_view_terms would store for it, or n.v alone for a family without curvature).
template <class F>
struct FrameSampler {
    const F& family;
    const SignPassInput& in;

    VertexSample operator()(Index v) const {
        VertexViewTerms t;
        if constexpr (needs_curvature<F>) {
            t = vertex_view_terms(v, in.positions, in.normals, *in.curvature, *in.derivatives, in.eye);
        } else {
            t.ndotv = in.curvature ? glm::dot(in.normals[v], unit_view(in.positions[v], in.normals[v], in.eye))
                                   : vertex_ndotv(in.positions[v], in.normals[v], in.eye);
        }
        VertexSample out{family.value_at(t), 0.0f, t.ndotv};
        if constexpr (FilteredSignPassFunction<F>) out.test = family.test_at(t);
        return out;
    }
    /// The curvature data operator() will read at v (positions and normals are the chaining's).
    void prefetch(Index v) const {
        if constexpr (needs_curvature<F>) {
            detail::prefetch(&in.curvature->d1[v]);
            detail::prefetch(&in.curvature->d2[v]);
            detail::prefetch(&in.curvature->k1[v]);
            detail::prefetch(&in.curvature->k2[v]);
            detail::prefetch(&in.derivatives->c[v]);
        }
    }
};

/// Step 3 of the frame path: each family's crossed faces chained (chain_crossed_faces), with its value, test
/// and n.v computed at the vertices of its crossed faces only. Families are independent: with threads > 1
/// they are chained on several threads, each list the same as on one.
template <TopologicalSurface S, ZeroCrossing Z>
    requires(!HermiteZeroCrossing<Z>)
void frame_chain(const S& surface, const LineView& view, std::span<const FrameFamily> families, const Z& crossing, const SignPassInput& in, FrameScratch& scratch,
                 std::vector<std::vector<Polyline>>& out, unsigned threads) {
    const std::size_t nk = families.size();
    const std::span<const Vec3> positions = in.positions, normals = in.normals;
    const std::span<const Triangle> tri = surface.triangles();
    out.resize(nk);
    if (scratch.chains.size() < nk) scratch.chains.resize(nk);
    parallel_for(nk, threads, [&](std::size_t begin, std::size_t end) {
        ChainScratch& cs = scratch.chains[begin];  // one per block: blocks start at distinct families
        for (std::size_t k = begin; k < end; ++k) {
            std::visit([&](const auto& g) {
                using F = std::decay_t<decltype(g)>;
                const FrameSampler<F> sample{g, in};
                const ZeroSetInput zin{positions, normals, tri,      surface.face_neighbors(), {}, {}, {},
                                       view.eye,  F::cull_back_faces, F::family, {}, test_rule_of(g)};
                out[k] = chain_crossed_faces(zin, crossing, sample, FilteredSignPassFunction<F>, scratch.crossed[k], cs);
            }, families[k]);
        }
    }, 2);
}

/// The frame path for `families` (one list of polylines per family, in order). `with_curvature` makes n.v that
/// of the curvature view terms (surface.view_terms(eye)) even when no family needs kr, for callers that mix
/// these lines with families computed from those terms.
template <TopologicalSurface S, ZeroCrossing Z>
    requires(!HermiteZeroCrossing<Z>)
void extract_frame(const S& surface, const LineView& view, std::span<const FrameFamily> families, const Z& crossing,
                   FrameScratch& scratch, std::vector<std::vector<Polyline>>& out, bool with_curvature = false,
                   unsigned threads = 0) {
    out.assign(families.size(), {});
    if (families.empty()) return;
    const SignPassInput in = frame_sign_input(surface, view, families, with_curvature);
    const std::vector<SignSelect> sel = frame_selects(families);
    // 1. One byte of signs per vertex; 2. one scan of the triangles for every family.
    frame_signs_and_faces(surface, in, sel, scratch, threads);
    // 3. Chaining, family by family, as extract_zero_set does.
    frame_chain(surface, view, families, crossing, in, scratch, out, threads);
}

}  // namespace detail

/// Extracts several families of one view together: silhouettes, locally visible silhouettes, suggestive
/// contours and highlights (FrameFamily), from one sign pass over the vertices (n.v and kr signs from position,
/// normal, d1, k1, k2) and one scan of the triangles, with the view terms computed only where lines are. The
/// lines are those ContourExtractor gives each family from the full view terms (surface.view_terms(eye) when a
/// family needs curvature, compute_view_terms(surface, view) otherwise), without visibility: apply a policy
/// to each list. Not shared between threads (it keeps scratch).
template <ZeroCrossing Crossing = LinearCrossing>
    requires(!HermiteZeroCrossing<Crossing>)
class FrameExtractor {
public:
    explicit FrameExtractor(std::vector<FrameFamily> families, Crossing crossing = {})
        : families_(std::move(families)), crossing_(std::move(crossing)) {}

    /// n.v from the curvature view terms even without a curvature family (to match lines of other families
    /// extracted from surface.view_terms(eye)).
    FrameExtractor& with_curvature_terms(bool on = true) {
        with_curvature_ = on;
        return *this;
    }
    /// Threads for the sign pass, the face scan and the chaining (families on separate threads; 0:
    /// default_threads()). The lines are the same for any count.
    FrameExtractor& threads(unsigned n) {
        threads_ = n;
        return *this;
    }

    /// One list of polylines per family, in the order of `families()`.
    template <TopologicalSurface S>
    std::vector<std::vector<Polyline>> extract(const S& surface, const LineView& view) const {
        std::vector<std::vector<Polyline>> out;
        extract(surface, view, out);
        return out;
    }
    template <TopologicalSurface S>
    void extract(const S& surface, const LineView& view, std::vector<std::vector<Polyline>>& out) const {
        detail::extract_frame(surface, view, families_, crossing_, scratch_, out, with_curvature_, threads_);
    }

    const std::vector<FrameFamily>& families() const { return families_; }

private:
    std::vector<FrameFamily> families_;
    [[no_unique_address]] Crossing crossing_;
    bool with_curvature_ = false;
    unsigned threads_ = 0;
    mutable FrameScratch scratch_;
};

namespace detail {

/// Per-vertex gradients of a piecewise-linear function: the area-weighted mean of the gradients of the faces
/// around each vertex (exact for a linear function). Feeds Hermite crossings.
inline void vertex_gradients(std::span<const Vec3> p, std::span<const Triangle> tri, std::span<const float> f,
                             std::vector<Vec3>& out) {
    out.assign(p.size(), Vec3(0.0f));
    std::vector<float> area(p.size(), 0.0f);
    for (const Triangle& t : tri) {
        const Vec3 n = glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
        const float a2 = glm::length(n);  // twice the area
        if (!(a2 > 0.0f)) continue;
        const Vec3 un = n / a2;
        // grad f = sum_i f_i (n x e_i) / 2A, e_i the edge opposite corner i, counter-clockwise; times A.
        Vec3 g(0.0f);
        for (int c = 0; c < 3; ++c) g += f[t[c]] * glm::cross(un, p[t[(c + 2) % 3]] - p[t[(c + 1) % 3]]);
        for (int c = 0; c < 3; ++c) out[t[c]] += 0.5f * g, area[t[c]] += 0.5f * a2;
    }
    for (std::size_t v = 0; v < p.size(); ++v)
        if (area[v] > 0.0f) out[v] /= area[v];
}

}  // namespace detail

/// Visibility policies mark each point's `visible` (and `invisibility`); see contour/visibility.hpp.
template <class V, class S>
concept VisibilityPolicy = requires(const V& vis, const S& s, const LineView& view, std::vector<Polyline>& lines) {
    vis.apply(s, view, lines);
};

/// Every point visible: the lines as the mesh has them, occluded or not.
struct NoVisibility {
    template <class S>
    void apply(const S&, const LineView&, std::vector<Polyline>&) const {}
};

/// Extracts one family: `Function` says what (silhouette, suggestive...), `Crossing` where on an edge,
/// `Visibility` what can be seen. Several extractors share one ViewTerms per view.
template <class Function, ZeroCrossing Crossing = LinearCrossing, class Visibility = NoVisibility>
class ContourExtractor {
public:
    explicit ContourExtractor(Function function = {}, Crossing crossing = {}, Visibility visibility = {})
        : function_(std::move(function)), crossing_(std::move(crossing)), visibility_(std::move(visibility)) {}

    template <TopologicalSurface S>
        requires(ContourFunction<Function, S> || SegmentFamily<Function, S>) && VisibilityPolicy<Visibility, S>
    std::vector<Polyline> extract(const S& surface, const LineView& view, const ViewTerms& terms) const {
        std::vector<Polyline> lines;
        if constexpr (SegmentFamily<Function, S>) lines = function_.lines(surface, terms);
        else lines = zero_set(surface, view, terms);
        visibility_.apply(surface, view, lines);
        return lines;
    }

    /// Without view terms: the frame path (n.v, kr and D_w kr only where the lines are; see FrameExtractor) for
    /// the families it knows with a linear crossing, else the full view terms (with curvature when the family
    /// needs it). Extract several families of one view with one FrameExtractor, or from one ViewTerms.
    template <TopologicalSurface S>
        requires(ContourFunction<Function, S> || SegmentFamily<Function, S>) && VisibilityPolicy<Visibility, S>
    std::vector<Polyline> extract(const S& surface, const LineView& view) const {
        if constexpr (is_frame_family<Function> && !HermiteZeroCrossing<Crossing>) {
            const FrameFamily family = function_;
            detail::extract_frame(surface, view, std::span<const FrameFamily>(&family, 1), crossing_, frame_scratch_,
                                  frame_out_);
            std::vector<Polyline> lines = std::move(frame_out_[0]);
            visibility_.apply(surface, view, lines);
            return lines;
        } else if constexpr (needs_curvature<Function> && requires { surface.view_terms(view.eye); }) {
            return extract(surface, view, surface.view_terms(view.eye));
        } else {
            return extract(surface, view, compute_view_terms(surface, view));
        }
    }

    const Function& function() const { return function_; }

private:
    template <TopologicalSurface S>
    std::vector<Polyline> zero_set(const S& surface, const LineView& view, const ViewTerms& terms) const {
        const std::size_t nv = surface.positions().size();
        values_.resize(nv);
        function_.values(surface, terms, std::span<float>(values_));
        ZeroSetInput in{surface.positions(), surface.normals(), surface.triangles(), surface.face_neighbors(),
                        values_,             {},                terms.ndotv,          view.eye,
                        Function::cull_back_faces, Function::family, {}, test_rule_of(function_)};
        if constexpr (FilteredContourFunction<Function, S>) {
            tests_.resize(nv);
            function_.tests(surface, terms, std::span<float>(tests_));
            in.tests = tests_;
        }
        if constexpr (HermiteZeroCrossing<Crossing>) {
            detail::vertex_gradients(surface.positions(), surface.triangles(), values_, gradients_);
            in.gradients = gradients_;
        }
        return extract_zero_set(in, crossing_, scratch_);
    }

    [[no_unique_address]] Function function_;
    [[no_unique_address]] Crossing crossing_;
    [[no_unique_address]] Visibility visibility_;
    // Scratch reused between frames (an extractor is not shared between threads).
    mutable std::vector<float> values_, tests_;
    mutable std::vector<Vec3> gradients_;
    mutable ZeroSetScratch scratch_;
    mutable FrameScratch frame_scratch_;
    mutable std::vector<std::vector<Polyline>> frame_out_;
};

}  // namespace zahir
