#pragma once
// A stable LSD radix sort of 64-bit keys by their high bits, and a prefetch hint: the chaining's tools.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace zahir {

namespace detail {

/// Hint to the processor that `p` will be read soon (a no-op without GCC/Clang builtins).
inline void prefetch(const void* p) {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
}

/// Sorts `keys` by bits [low, low + key_bits) (the bits above are 0; LSD radix sort, stable); `tmp` is scratch. As
/// few passes as 11-bit digits allow (at most 4: key_bits up to 44), the bits split evenly between them (16 bits:
/// two passes of 256 buckets, not 2048 + 32), and every pass's histogram counted in one read of the keys: a frame
/// sorts a few thousand keys, where clearing and summing the buckets costs as much as moving the keys.
inline void radix_sort_bits(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp, int low, int key_bits) {
    constexpr int max_digit = 11, max_passes = 4;
    const int passes = std::clamp((key_bits + max_digit - 1) / max_digit, 1, max_passes);
    const int digit = (key_bits + passes - 1) / passes;
    const std::uint64_t mask = (std::uint64_t{1} << digit) - 1;
    const std::size_t buckets = std::size_t{1} << digit;
    tmp.resize(keys.size());
    std::array<std::array<std::uint32_t, std::size_t{1} << max_digit>, max_passes> count;
    for (int p = 0; p < passes; ++p) std::fill_n(count[static_cast<std::size_t>(p)].begin(), buckets, 0u);
    for (const std::uint64_t x : keys)
        for (int p = 0; p < passes; ++p) ++count[static_cast<std::size_t>(p)][(x >> (low + p * digit)) & mask];
    for (int p = 0; p < passes; ++p) {
        auto& c = count[static_cast<std::size_t>(p)];
        std::uint32_t sum = 0;
        for (std::size_t b = 0; b < buckets; ++b) {
            const std::uint32_t n = c[b];
            c[b] = sum;
            sum += n;
        }
        const int shift = low + p * digit;
        for (const std::uint64_t x : keys) tmp[c[(x >> shift) & mask]++] = x;
        keys.swap(tmp);
    }
}

/// Sorts `keys` by their high 32 bits, whose values are below 2^key_bits (radix_sort_bits).
inline void radix_sort_high(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp, int key_bits) {
    radix_sort_bits(keys, tmp, 32, key_bits);
}

}  // namespace detail

}  // namespace zahir
