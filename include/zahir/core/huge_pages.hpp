#pragma once
// advise_huge_pages: asks the kernel for transparent huge pages under a large buffer before it is first written,
// so that filling 100 MB costs 50 page faults rather than 25,000 (page faults dominated loading 1M-face meshes
// on hypervisor guests). Advice only: where the kernel or the platform does not take it, nothing changes.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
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

/// Reserves `n` elements and advises their pages; call before the vector is filled.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
    v.reserve(n);
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace zahir
