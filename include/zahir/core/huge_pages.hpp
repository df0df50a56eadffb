#pragma once
// advise_huge_pages: asks the kernel for transparent huge pages under a large buffer before it is first written,
// so that filling 100 MB costs 50 page faults rather than 25,000 (page faults dominated loading 1M-face meshes
// on hypervisor guests: about 10 us for each 4 KiB page first written, against 0.2 ms for a whole 2 MiB page).
// Advice only: where the kernel or the platform does not take it, nothing changes.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace zahir {

inline constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

/// Advises the whole 2 MiB pages inside [data, data + bytes).
inline void advise_huge_pages([[maybe_unused]] void* data, [[maybe_unused]] std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes < 2 * huge_page_bytes) return;
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge_page_bytes - 1) & ~(huge_page_bytes - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge_page_bytes - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

namespace detail {

/// What glibc's malloc puts before a block it maps on its own (the chunk header) and needs beside the request.
inline constexpr std::size_t malloc_header_bytes = 16, malloc_overhead_bytes = 32;
#if defined(MADV_COLLAPSE)
inline constexpr int madv_collapse = MADV_COLLAPSE;
#else
inline constexpr int madv_collapse = 25;  // Linux's value; older C library headers lack the name
#endif

/// The byte count to ask malloc for so that a block of at least `bytes` is one mapping of whole 2 MiB pages.
inline std::size_t huge_request_bytes(std::size_t bytes) {
    const std::size_t mapped =
        (bytes + malloc_overhead_bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
    return mapped - malloc_overhead_bytes;
}

/// Advises a block of `bytes` from malloc. glibc maps a large block by itself, ((bytes + 23) & ~15) + 8 bytes
/// rounded up to 4 KiB, and the block starts 16 bytes into that mapping; Linux 6.7 and later put a mapping whose
/// length is a multiple of 2 MiB on a 2 MiB boundary. When both show (reserve_huge asks for such sizes), the whole
/// mapping is advised, its first and last pages included. Otherwise (another allocator, an older kernel, a block
/// from the heap) only the whole pages inside the block are.
inline void advise_huge_block([[maybe_unused]] void* data, [[maybe_unused]] std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const auto at = reinterpret_cast<std::uintptr_t>(data);
    const std::size_t mapping = ((((bytes + 23) & ~std::size_t{15}) + 8) + 4095) & ~std::size_t{4095};
    if (bytes >= huge_page_bytes && (at & (huge_page_bytes - 1)) == malloc_header_bytes &&
        mapping % huge_page_bytes == 0) {
        void* const start = reinterpret_cast<void*>(at - malloc_header_bytes);
        ::madvise(start, mapping, MADV_HUGEPAGE);
        // malloc wrote its header on the first page before the advice, so that 2 MiB would stay in small pages:
        // collapse it into a huge one now (one copy of a 4 KiB page; Linux 6.1 and later, else nothing happens).
        ::madvise(start, huge_page_bytes, madv_collapse);
        return;
    }
    advise_huge_pages(data, bytes);
#endif
}

}  // namespace detail

/// Reserves at least `n` elements and advises their pages; call before the vector is filled. Blocks of 2 MiB and
/// more are rounded up to what fills whole 2 MiB pages (detail::advise_huge_block).
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
    if (n <= v.capacity()) return;
    if (n * sizeof(T) >= huge_page_bytes && sizeof(T) <= 64) n = detail::huge_request_bytes(n * sizeof(T)) / sizeof(T);
    v.reserve(n);
    detail::advise_huge_block(v.data(), v.capacity() * sizeof(T));
}

/// Has malloc map every block of 2 MiB or more by itself, for the life of the process (glibc's
/// M_MMAP_THRESHOLD; elsewhere nothing). glibc otherwise raises that threshold to the size of each mapped block
/// freed (up to 32 MiB), and serves later blocks below it from its heap, whose fresh pages are small pages at each
/// block's ends: a 1M-face load then spends a fifth of its time in page faults on a hypervisor guest. Process-wide,
/// so the library never calls it; a program that only loads may (bench_load does). Not for one that also
/// allocates and frees many large blocks afterwards: each then pays its page faults again (the CLI's lapped
/// textures took twice as long with it, benchmarks/README.md).
inline void map_large_blocks() noexcept {
#if defined(__GLIBC__)
    ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(huge_page_bytes));
#endif
}

/// A vector of `n` copies of `value` on huge pages (reserve_huge, then filled).
template <class T>
std::vector<T> huge_vector(std::size_t n, const T& value = T{}) {
    std::vector<T> v;
    reserve_huge(v, n);
    v.assign(n, value);
    return v;
}

}  // namespace zahir
