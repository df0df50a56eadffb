#pragma once
// Accessors read with every range checked first (tinygltf checks the JSON's shape, not that an accessor lies
// inside its buffer view and buffer), decoded to floats or unsigned integers; failures name the file.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/core/error.hpp"
#include "zahir/io/detail/gltf_finite.hpp"

namespace zahir::io {

namespace detail {

/// An accessor checked against its buffer view and buffer: every element lies inside the data.
struct AccessorView {
    const unsigned char* data = nullptr;
    std::size_t count = 0, stride = 0, components = 0;
    int component_type = 0;
    bool normalized = false;
};

inline std::size_t component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

class GltfReader {
public:
    GltfReader(const tinygltf::Model& m, std::string file) : m_(m), file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& reason) const { throw LoadError(file_, reason); }

    /// `sparse`: the accessor may be sparse, and may then lack a buffer view (a base of zeros; data is null).
    AccessorView accessor(int index, const std::string& what, std::size_t components, bool sparse = false) const {
        if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size())
            fail(what + ": accessor " + std::to_string(index) + " does not exist (" +
                 std::to_string(m_.accessors.size()) + " accessors)");
        const auto& a = m_.accessors[static_cast<std::size_t>(index)];
        const std::string name = what + " (accessor " + std::to_string(index) + ")";
        if (a.sparse.isSparse && !sparse) fail(name + ": sparse accessors are supported only for float attributes");
        const std::size_t comps =
            static_cast<std::size_t>(std::max(0, tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type))));
        if (comps != components)
            fail(name + ": has " + std::to_string(comps) + " components per element, expected " +
                 std::to_string(components));
        const std::size_t csize = component_size(a.componentType);
        if (csize == 0) fail(name + ": unknown componentType " + std::to_string(a.componentType));
        if (a.bufferView < 0 && sparse) {
            AccessorView out;
            out.count = a.count, out.components = comps;
            out.component_type = a.componentType, out.normalized = a.normalized;
            return out;
        }
        if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m_.bufferViews.size())
            fail(name + ": bufferView " + std::to_string(a.bufferView) + " does not exist (" +
                 std::to_string(m_.bufferViews.size()) + " buffer views)");
        const auto& v = m_.bufferViews[static_cast<std::size_t>(a.bufferView)];
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m_.buffers.size())
            fail(name + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const auto& b = m_.buffers[static_cast<std::size_t>(v.buffer)];
        if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
            fail(name + ": bufferView " + std::to_string(a.bufferView) + " (bytes " + std::to_string(v.byteOffset) +
                 " + " + std::to_string(v.byteLength) + ") lies beyond its buffer's " + std::to_string(b.data.size()) +
                 " bytes");
        const std::size_t elem = comps * csize;
        const std::size_t stride = v.byteStride ? v.byteStride : elem;
        if (stride < elem) fail(name + ": byteStride " + std::to_string(stride) + " is smaller than an element");
        if (a.count > 0) {
            const std::size_t need = a.byteOffset + (a.count - 1) * stride + elem;  // count < 2^32: no overflow
            if (a.byteOffset > v.byteLength || a.count > (std::size_t{1} << 32) || need > v.byteLength)
                fail(name + ": " + std::to_string(a.count) + " elements from byte " + std::to_string(a.byteOffset) +
                     " need " + std::to_string(need) + " bytes, its bufferView has " + std::to_string(v.byteLength));
        }
        AccessorView out;
        out.data = b.data.data() + v.byteOffset + a.byteOffset;
        out.count = a.count;
        out.stride = stride;
        out.components = comps;
        out.component_type = a.componentType;
        out.normalized = a.normalized;
        return out;
    }

    /// Floats, decoding normalised integers as glTF 2.0 sec. 3.11 says (c / 255, max(c / 127, -1), ...). A sparse
    /// accessor (sec. 3.6.2.3) is its base with the listed elements replaced; a base of zeros (no buffer view) is
    /// allowed only where the caller knows how many elements to expect (`zero_base_count`, so that a count in the
    /// JSON alone cannot ask for a huge allocation), and must have that many.
    std::vector<float> floats(int index, const std::string& what, std::size_t components,
                              std::size_t zero_base_count = 0) const {
        const std::string name = what + " (accessor " + std::to_string(index) + ")";
        const bool sparse = index >= 0 && static_cast<std::size_t>(index) < m_.accessors.size() &&
                            m_.accessors[static_cast<std::size_t>(index)].sparse.isSparse;
        const AccessorView a = accessor(index, what, components, sparse);
        if (!a.data && a.count != zero_base_count)
            fail(name + ": a sparse accessor without a buffer view has " + std::to_string(a.count) + " elements, " +
                 (zero_base_count ? std::to_string(zero_base_count) + " expected" : std::string("not supported here")));
        if (a.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
            fail(name + ": must be float or normalised integers");
        std::vector<float> out(a.count * components, 0.0f);
        if (a.data)
            for (std::size_t i = 0; i < a.count; ++i) {
                const unsigned char* p = a.data + i * a.stride;
                for (std::size_t c = 0; c < components; ++c)
                    out[i * components + c] = component(p, c, a.component_type);
            }
        if (sparse) {
            const auto& sp = m_.accessors[static_cast<std::size_t>(index)].sparse;
            if (sp.count < 1 || static_cast<std::size_t>(sp.count) > a.count)
                fail(name + ": sparse count " + std::to_string(sp.count) + " is not between 1 and the accessor's " +
                     std::to_string(a.count) + " elements");
            const std::size_t n = static_cast<std::size_t>(sp.count), isize = component_size(sp.indices.componentType);
            const int it = sp.indices.componentType;
            if (it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(name + ": sparse indices must be unsigned integers");
            const unsigned char* idx =
                view_bytes(sp.indices.bufferView, sp.indices.byteOffset, n * isize, name + " sparse indices");
            const std::size_t elem = components * component_size(a.component_type);
            const unsigned char* val =
                view_bytes(sp.values.bufferView, sp.values.byteOffset, n * elem, name + " sparse values");
            std::size_t previous = 0;
            for (std::size_t k = 0; k < n; ++k) {
                std::uint32_t i = 0;
                if (isize == 1) i = idx[k];
                else if (isize == 2) {
                    std::uint16_t v;
                    std::memcpy(&v, idx + 2 * k, 2);
                    i = v;
                } else std::memcpy(&i, idx + 4 * k, 4);
                if (i >= a.count || (k > 0 && i <= previous))
                    fail(name + ": sparse index " + std::to_string(i) + " at position " + std::to_string(k) +
                         " is out of range or not increasing (" + std::to_string(a.count) + " elements)");
                previous = i;
                for (std::size_t c = 0; c < components; ++c)
                    out[i * components + c] = component(val + k * elem, c, a.component_type);
            }
        }
        check_finite(out, components, file_, name);
        return out;
    }

    /// Unsigned integers (indices, joints), refused when negative types or floats are given.
    std::vector<std::uint32_t> uints(int index, const std::string& what, std::size_t components) const {
        const AccessorView a = accessor(index, what, components);
        const int t = a.component_type;
        if (t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            fail(what + " (accessor " + std::to_string(index) + "): must be unsigned integers");
        std::vector<std::uint32_t> out(a.count * components);
        const std::size_t cs = component_size(t);
        for (std::size_t i = 0; i < a.count; ++i)
            for (std::size_t c = 0; c < components; ++c) {
                const unsigned char* p = a.data + i * a.stride + c * cs;
                std::uint32_t v = 0;
                if (cs == 1) v = *p;
                else if (cs == 2) {
                    std::uint16_t s;
                    std::memcpy(&s, p, 2);
                    v = s;
                } else std::memcpy(&v, p, 4);
                out[i * components + c] = v;
            }
        return out;
    }

    std::size_t count(int index) const {
        return index >= 0 && static_cast<std::size_t>(index) < m_.accessors.size()
                   ? m_.accessors[static_cast<std::size_t>(index)].count
                   : 0;
    }

private:
    /// `bytes` bytes from `offset` in buffer view `view`, checked to lie inside it and its buffer.
    const unsigned char* view_bytes(int view, int offset, std::size_t bytes, const std::string& name) const {
        if (view < 0 || static_cast<std::size_t>(view) >= m_.bufferViews.size())
            fail(name + ": bufferView " + std::to_string(view) + " does not exist (" +
                 std::to_string(m_.bufferViews.size()) + " buffer views)");
        const auto& v = m_.bufferViews[static_cast<std::size_t>(view)];
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m_.buffers.size())
            fail(name + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const auto& b = m_.buffers[static_cast<std::size_t>(v.buffer)];
        if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset || offset < 0 ||
            static_cast<std::size_t>(offset) > v.byteLength || bytes > v.byteLength - static_cast<std::size_t>(offset))
            fail(name + ": " + std::to_string(bytes) + " bytes from byte " + std::to_string(offset) +
                 " lie beyond bufferView " + std::to_string(view) + " or its buffer");
        return b.data.data() + v.byteOffset + static_cast<std::size_t>(offset);
    }

    static float component(const unsigned char* p, std::size_t c, int type) {
        switch (type) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                float f;
                std::memcpy(&f, p + 4 * c, 4);
                return f;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return static_cast<float>(p[c]) / 255.0f;
            case TINYGLTF_COMPONENT_TYPE_BYTE:
                return std::max(static_cast<float>(static_cast<std::int8_t>(p[c])) / 127.0f, -1.0f);
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                std::uint16_t s;
                std::memcpy(&s, p + 2 * c, 2);
                return static_cast<float>(s) / 65535.0f;
            }
            case TINYGLTF_COMPONENT_TYPE_SHORT: {
                std::int16_t s;
                std::memcpy(&s, p + 2 * c, 2);
                return std::max(static_cast<float>(s) / 32767.0f, -1.0f);
            }
            default: return 0.0f;  // refused earlier: normalised ints are 8 or 16 bits
        }
    }

    const tinygltf::Model& m_;
    std::string file_;
};

}  // namespace detail

}  // namespace zahir::io
