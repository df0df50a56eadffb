#pragma once
// PLY reader (Turk 1994): ASCII, binary little- and big-endian; vertices with x y z and optional u v,
// faces with a vertex index list (and an optional per-corner texcoord list), triangle strips (the
// `tristrips` element trimesh2 and many scanners write); other elements are skipped.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "zahir/core/huge_pages.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::io {

namespace detail {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

inline bool ply_type_from_name(std::string_view name, PlyType& type) {
    struct Entry {
        std::string_view name;
        PlyType type;
    };
    static constexpr Entry table[] = {
        {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
        {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
        {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
        {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
        {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
        {"float64", PlyType::float64}};
    for (const auto& e : table)
        if (e.name == name) return type = e.type, true;
    return false;
}

inline std::size_t ply_type_size(PlyType t) {
    switch (t) {
        case PlyType::int8:
        case PlyType::uint8: return 1;
        case PlyType::int16:
        case PlyType::uint16: return 2;
        case PlyType::int32:
        case PlyType::uint32:
        case PlyType::float32: return 4;
        case PlyType::float64: return 8;
    }
    return 1;
}

inline bool ply_type_is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }
inline bool ply_type_is_signed(PlyType t) { return t == PlyType::int8 || t == PlyType::int16 || t == PlyType::int32; }

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::float32;
    bool is_list = false;
    PlyType count_type = PlyType::uint8;
};

struct PlyElement {
    std::string name;
    std::size_t count = 0;
    std::vector<PlyProperty> properties;
    std::size_t header_line = 0;
};

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

/// Reads values of a body, ASCII or binary, with bounds checks that name the byte offset (or line).
class PlyBody {
public:
    PlyBody(std::string_view data, std::size_t start, std::size_t start_line, PlyFormat format, const std::string& file)
        : data_(data), pos_(start), format_(format), file_(file), lines_(data.substr(start)), line_base_(start_line) {}

    // ASCII items are one line each; binary items have no boundary to find.
    void begin_item(std::string_view what) {
        if (format_ != PlyFormat::ascii) return;
        std::string_view line;
        do {
            if (!lines_.next(line))
                throw LoadError(file_, "truncated: the file ends before the last " + std::string(what), line_no());
            line_ = trim(line);
        } while (line_.empty());
    }

    void end_item() {
        if (format_ == PlyFormat::ascii && !trim(line_).empty())
            throw LoadError(file_, "extra values at the end of the line: '" + std::string(trim(line_)) + "'",
                            line_no());
    }

    double read(PlyType type, std::string_view what) {
        return read_as(type, [&] { return std::string(what); });
    }

    /// read, with the value named by `what()`, called only to report an error (an item's name is built from its
    /// number: a string per value read made binary PLY ten times slower).
    template <class Describe>
    double read_as(PlyType type, Describe&& what) {
        if (format_ == PlyFormat::ascii) {
            const Where at{file_, line_no()};
            const std::string_view token = next_token(line_);
            if (token.empty()) throw LoadError(file_, "missing value for " + what(), at.line);
            try {
                if (ply_type_is_integer(type)) return static_cast<double>(parse_integer(token, at, "value"));
                return static_cast<double>(parse_float(token, at, "value"));
            } catch (const LoadError&) {
                if (ply_type_is_integer(type)) return static_cast<double>(parse_integer(token, at, what()));
                return static_cast<double>(parse_float(token, at, what()));
            }
        }
        const std::size_t size = ply_type_size(type);
        if (pos_ + size > data_.size())
            throw LoadError(file_, "truncated: the file ends inside " + what(), std::nullopt, pos_);
        unsigned char bytes[8];
        std::memcpy(bytes, data_.data() + pos_, size);
        const bool swap = (format_ == PlyFormat::binary_big_endian) != (std::endian::native == std::endian::big);
        if (swap)
            for (std::size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
        const std::size_t at = pos_;
        pos_ += size;
        const auto get = [&]<class T>(T) {
            T v;
            std::memcpy(&v, bytes, sizeof v);
            return v;
        };
        switch (type) {
            case PlyType::int8: return get(std::int8_t{});
            case PlyType::uint8: return get(std::uint8_t{});
            case PlyType::int16: return get(std::int16_t{});
            case PlyType::uint16: return get(std::uint16_t{});
            case PlyType::int32: return get(std::int32_t{});
            case PlyType::uint32: return get(std::uint32_t{});
            case PlyType::float32: {
                const float v = get(float{});
                if (!std::isfinite(v)) throw LoadError(file_, what() + " is not finite", std::nullopt, at);
                return v;
            }
            case PlyType::float64: {
                const double v = get(double{});
                if (!std::isfinite(v)) throw LoadError(file_, what() + " is not finite", std::nullopt, at);
                return v;
            }
        }
        return 0.0;
    }

    /// Where an item starts, for errors about it: its line (ASCII) or byte offset (binary).
    struct ItemStart {
        std::size_t line, offset;
    };
    ItemStart item_start() const { return {line_no(), offset()}; }
    LoadError error_at(const ItemStart& at, const std::string& what) const {
        return ascii() ? LoadError(file_, what, at.line) : LoadError(file_, what, std::nullopt, at.offset);
    }
    /// A list's element count, refused when negative or larger than the bytes left; `item` names the item.
    template <class Name>
    std::size_t list_count(PlyType count_type, const ItemStart& at, Name&& item) {
        const double n = read(count_type, "list count");
        if (n < 0 || n > static_cast<double>(remaining_bytes()))
            throw error_at(at, item() + ": list count " + std::to_string(static_cast<long long>(n)) + " out of range");
        return static_cast<std::size_t>(n);
    }

    /// One item of `e`: scalar properties read past, each list's count read and checked, then
    /// `on_list(k, property, count)` reads (or skips) its `count` values.
    template <class Name, class OnList>
    void read_lists(const PlyElement& e, const ItemStart& at, Name&& item, OnList&& on_list) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const auto& p = e.properties[k];
            if (!p.is_list) {
                read(p.type, p.name);
                continue;
            }
            on_list(k, p, list_count(p.count_type, at, item));
        }
    }

    std::size_t remaining_bytes() const { return data_.size() - pos_; }
    std::size_t offset() const { return pos_; }
    /// Binary in this machine's byte order: values can be copied as they are.
    bool native_binary() const {
        return format_ != PlyFormat::ascii &&
               (format_ == PlyFormat::binary_big_endian) == (std::endian::native == std::endian::big);
    }
    const char* here() const { return data_.data() + pos_; }
    void advance(std::size_t bytes) { pos_ += bytes; }
    std::size_t line_no() const { return line_base_ + lines_.line_number(); }
    bool ascii() const { return format_ == PlyFormat::ascii; }

private:
    std::string_view data_;
    std::size_t pos_;
    PlyFormat format_;
    const std::string& file_;
    LineReader lines_;
    std::size_t line_base_;
    std::string_view line_;
};

/// A `tristrips` element: each item's vertex_indices list holds strips separated by -1 (or, in an unsigned
/// list, its largest value). Triangle i of a strip is (s_i, s_i+1, s_i+2) for even i and (s_i+1, s_i, s_i+2)
/// for odd i, so that every triangle winds as the first does. Triangles that name a vertex twice are how
/// strips join and turn; they are part of the encoding, not of the surface, and are not kept.
inline void read_tristrips(PlyBody& body, const PlyElement& e, std::size_t nv, mesh::PolygonSoup& soup,
                           const std::string& file) {
    int indices = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k)
        if (e.properties[k].is_list &&
            (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index"))
            indices = static_cast<int>(k);
    if (indices < 0) throw LoadError(file, "tristrips element has no vertex_indices list", e.header_line);
    const PlyType type = e.properties[static_cast<std::size_t>(indices)].type;
    if (!ply_type_is_integer(type)) throw LoadError(file, "tristrips vertex_indices are not integers", e.header_line);
    const double restart_unsigned = type == PlyType::uint8 ? 255.0 : type == PlyType::uint16 ? 65535.0 : 4294967295.0;
    std::vector<Index> strip;
    const auto flush = [&] {
        for (std::size_t i = 0; i + 2 < strip.size(); ++i) {
            const Index a = strip[i + (i % 2)], b = strip[i + 1 - (i % 2)], c = strip[i + 2];
            if (a == b || b == c || a == c) continue;
            const Index t[3] = {a, b, c};
            soup.add_polygon(t);
        }
        strip.clear();
    };
    for (std::size_t item = 0; item < e.count; ++item) {
        body.begin_item("tristrips");
        const auto start = body.item_start();
        const auto name = [&] { return "tristrips " + std::to_string(item); };
        body.read_lists(e, start, name, [&](std::size_t k, const PlyProperty& p, std::size_t count) {
            if (static_cast<int>(k) != indices) {
                for (std::size_t j = 0; j < count; ++j) body.read(p.type, p.name);
                return;
            }
            for (std::size_t j = 0; j < count; ++j) {
                const double v = body.read(p.type, "strip vertex index");
                if (v == -1.0 || (!ply_type_is_signed(p.type) && v == restart_unsigned)) {
                    flush();
                    continue;
                }
                if (v < 0 || v >= static_cast<double>(nv))
                    throw body.error_at(start, name() + ": vertex index " + std::to_string(static_cast<long long>(v)) +
                                                   " out of range [0, " + std::to_string(nv) + ")");
                strip.push_back(static_cast<Index>(v));
            }
            flush();  // a strip ends with its list
        });
        body.end_item();
    }
}

/// The fast path of binary PLY in native byte order for vertices of fixed-size scalars with float x y z (and
/// float u v): reads vertices from `first` on while each is whole and finite, and returns the next one's number.
/// The general loop takes over from there (and reports what stopped this one, in its words).
inline std::size_t read_vertices_fast(PlyBody& body, const PlyElement& e, const int (&slot)[5], bool uv,
                                      mesh::PolygonSoup& soup) {
    if (!body.native_binary()) return 0;
    std::size_t stride = 0, offset[5] = {};
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (p.is_list) return 0;
        for (int j = 0; j < 5; ++j)
            if (slot[j] == static_cast<int>(k)) {
                if (p.type != PlyType::float32) return 0;
                offset[j] = stride;
            }
        stride += ply_type_size(p.type);
    }
    const std::size_t n = std::min(e.count, body.remaining_bytes() / std::max<std::size_t>(stride, 1));
    const char* at = body.here();
    std::size_t i = 0;
    for (; i < n; ++i, at += stride) {
        float v[5] = {0, 0, 0, 0, 0};
        for (int j = 0; j < (uv ? 5 : 3); ++j) std::memcpy(&v[j], at + offset[j], 4);
        if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]) &&
              std::isfinite(v[4])))
            break;
        soup.positions.emplace_back(v[0], v[1], v[2]);
        if (uv) soup.uvs.emplace_back(v[3], v[4]);
    }
    body.advance(i * stride);
    return i;
}

/// The same for faces whose only property is a vertex index list with a uchar count and int or uint indices:
/// reads faces while each is whole, has 3 or more corners and indices below `nv`; returns the next one's number.
inline std::size_t read_faces_fast(PlyBody& body, const PlyElement& e, std::size_t nv, mesh::PolygonSoup& soup) {
    if (!body.native_binary() || e.properties.size() != 1) return 0;
    const PlyProperty& p = e.properties[0];
    if (!p.is_list || p.count_type != PlyType::uint8 || (p.type != PlyType::int32 && p.type != PlyType::uint32))
        return 0;
    const char* const begin = body.here();
    const char* at = begin;
    const char* const end = begin + body.remaining_bytes();
    std::size_t f = 0;
    for (; f < e.count; ++f) {
        if (at == end) break;
        const auto n = static_cast<unsigned char>(*at);
        if (n < 3 || static_cast<std::size_t>(end - at - 1) < 4 * std::size_t{n}) break;
        const std::size_t first = soup.corner_vertex.size();
        bool ok = true;
        for (std::size_t j = 0; j < n; ++j) {
            std::uint32_t v;
            std::memcpy(&v, at + 1 + 4 * j, 4);  // an int below 0 reads as 2^31 or more: out of range either way
            ok &= v < nv;
            soup.corner_vertex.push_back(v);
        }
        if (!ok) {
            soup.corner_vertex.resize(first);
            break;
        }
        soup.offsets.push_back(static_cast<Index>(soup.corner_vertex.size()));
        at += 1 + 4 * std::size_t{n};
    }
    body.advance(static_cast<std::size_t>(at - begin));
    return f;
}

}  // namespace detail

/// Parses PLY. Vertex order is the file's. Errors name `file` and the line (ASCII, header) or byte offset.
inline mesh::PolygonSoup parse_ply(std::string_view data, const std::string& file) {
    using namespace detail;
    LineReader lines(data);
    std::string_view line;
    if (!lines.next(line) || trim(line) != "ply")
        throw LoadError(file, "not a PLY file: it does not start with 'ply'", 1);

    PlyFormat format = PlyFormat::ascii;
    bool have_format = false, have_end = false;
    std::vector<PlyElement> elements;
    while (lines.next(line)) {
        std::string_view rest = line;
        const std::string_view word = next_token(rest);
        const std::size_t at = lines.line_number();
        if (word.empty() || word == "comment" || word == "obj_info") continue;
        if (word == "format") {
            const std::string_view name = next_token(rest);
            if (name == "ascii") format = PlyFormat::ascii;
            else if (name == "binary_little_endian") format = PlyFormat::binary_little_endian;
            else if (name == "binary_big_endian") format = PlyFormat::binary_big_endian;
            else throw LoadError(file, "unknown PLY format '" + std::string(name) + "'", at);
            have_format = true;
        } else if (word == "element") {
            PlyElement e;
            e.name = std::string(next_token(rest));
            const long long count = parse_integer(next_token(rest), Where{file, at}, "element count");
            if (e.name.empty() || count < 0) throw LoadError(file, "malformed element line", at);
            // No item takes less than a byte in a file that means anything (an element without properties takes
            // none, and is skipped in one step below): a count above the file's size is a lie.
            if (static_cast<unsigned long long>(count) > data.size())
                throw LoadError(file,
                                "element '" + e.name + "' has " + std::to_string(count) +
                                    " items, larger than the file (" + std::to_string(data.size()) + " bytes)",
                                at);
            e.count = static_cast<std::size_t>(count);
            e.header_line = at;
            elements.push_back(std::move(e));
        } else if (word == "property") {
            if (elements.empty()) throw LoadError(file, "property before any element", at);
            PlyProperty p;
            std::string_view type = next_token(rest);
            if (type == "list") {
                p.is_list = true;
                const std::string_view count_type = next_token(rest);
                if (!ply_type_from_name(count_type, p.count_type) || !ply_type_is_integer(p.count_type))
                    throw LoadError(file, "bad list count type '" + std::string(count_type) + "'", at);
                type = next_token(rest);
            }
            if (!ply_type_from_name(type, p.type))
                throw LoadError(file, "unknown property type '" + std::string(type) + "'", at);
            p.name = std::string(next_token(rest));
            if (p.name.empty()) throw LoadError(file, "property without a name", at);
            elements.back().properties.push_back(std::move(p));
        } else if (word == "end_header") {
            have_end = true;
            break;
        } else {
            throw LoadError(file, "unknown header line '" + std::string(trim(line)) + "'", at);
        }
    }
    if (!have_format) throw LoadError(file, "PLY header has no format line");
    if (!have_end) throw LoadError(file, "truncated: PLY header has no end_header");

    PlyBody body(data, lines.offset(), lines.line_number(), format, file);
    // Every item of every element costs at least one byte per scalar (binary) or two (ASCII "0 ").
    {
        long double least = 0;
        for (const auto& e : elements) {
            std::size_t item = 0;
            for (const auto& p : e.properties) item += p.is_list ? ply_type_size(p.count_type) : ply_type_size(p.type);
            least += static_cast<long double>(e.count) *
                     static_cast<long double>(body.ascii() ? 2 * e.properties.size() : item);
        }
        if (least > static_cast<long double>(body.remaining_bytes()) + 1)
            throw LoadError(file,
                            "truncated, or element counts larger than the file: the header's elements need at least " +
                                std::to_string(static_cast<unsigned long long>(least)) + " bytes, " +
                                std::to_string(body.remaining_bytes()) + " follow the header");
    }

    mesh::PolygonSoup soup;
    bool have_vertices = false, have_faces = false, have_strips = false, vertex_uv = false, corner_uv = false;
    std::vector<Index> polygon;
    for (const auto& e : elements) {
        if (e.name == "vertex") {
            if (have_vertices) throw LoadError(file, "two vertex elements", e.header_line);
            have_vertices = true;
            int ix = -1, iy = -1, iz = -1, iu = -1, iv = -1;
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const auto& n = e.properties[k].name;
                const int ki = static_cast<int>(k);
                if (e.properties[k].is_list) continue;
                if (n == "x") ix = ki;
                else if (n == "y") iy = ki;
                else if (n == "z") iz = ki;
                else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = ki;
                else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = ki;
            }
            if (ix < 0 || iy < 0 || iz < 0) throw LoadError(file, "vertex element lacks x, y or z", e.header_line);
            vertex_uv = iu >= 0 && iv >= 0;
            reserve_huge(soup.positions, e.count);
            if (vertex_uv) reserve_huge(soup.uvs, e.count);
            const int slot[5] = {ix, iy, iz, iu, iv};
            for (std::size_t i = read_vertices_fast(body, e, slot, vertex_uv, soup); i < e.count; ++i) {
                body.begin_item("vertex");
                double values[5] = {0, 0, 0, 0, 0};
                for (std::size_t k = 0; k < e.properties.size(); ++k) {
                    const auto& p = e.properties[k];
                    if (p.is_list) {
                        const double n = body.read(p.count_type, "list count");
                        if (n < 0 || n > static_cast<double>(body.remaining_bytes()))
                            throw LoadError(file, "list count out of range in vertex " + std::to_string(i));
                        for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) body.read(p.type, p.name);
                        continue;
                    }
                    const double value =
                        body.read_as(p.type, [&] { return "vertex " + std::to_string(i) + " " + p.name; });
                    const int ki = static_cast<int>(k);
                    if (ki == ix) values[0] = value;
                    else if (ki == iy) values[1] = value;
                    else if (ki == iz) values[2] = value;
                    else if (ki == iu) values[3] = value;
                    else if (ki == iv) values[4] = value;
                }
                body.end_item();
                soup.positions.emplace_back(values[0], values[1], values[2]);
                if (vertex_uv) soup.uvs.emplace_back(values[3], values[4]);
            }
        } else if (e.name == "face") {
            if (have_faces) throw LoadError(file, "two face elements", e.header_line);
            if (!have_vertices) throw LoadError(file, "face element before the vertex element", e.header_line);
            have_faces = true;
            int indices = -1, texcoords = -1;
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const auto& p = e.properties[k];
                if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    indices = static_cast<int>(k);
                if (p.is_list && p.name == "texcoord") texcoords = static_cast<int>(k);
            }
            if (indices < 0) throw LoadError(file, "face element has no vertex_indices list", e.header_line);
            if (!ply_type_is_integer(e.properties[static_cast<std::size_t>(indices)].type))
                throw LoadError(file, "vertex_indices are not integers", e.header_line);
            corner_uv = texcoords >= 0;
            const std::size_t nv = soup.positions.size();
            reserve_huge(soup.offsets, e.count + 1);
            reserve_huge(soup.corner_vertex, e.count * 3);
            for (std::size_t f = corner_uv ? 0 : read_faces_fast(body, e, nv, soup); f < e.count; ++f) {
                body.begin_item("face");
                const auto start = body.item_start();
                const auto name = [&] { return "face " + std::to_string(f); };
                const auto fail = [&](const std::string& reason) {
                    return body.error_at(start, name() + ": " + reason);
                };
                polygon.clear();
                const std::size_t uv_start = soup.uvs.size();
                body.read_lists(e, start, name, [&](std::size_t k, const PlyProperty& p, std::size_t count) {
                    if (static_cast<int>(k) == indices) {
                        if (count < 3)
                            throw fail("face with " + std::to_string(count) + " vertices (at least 3 needed)");
                        for (std::size_t j = 0; j < count; ++j) {
                            const double v = body.read(p.type, "vertex index");
                            if (v < 0 || v >= static_cast<double>(nv))
                                throw fail("vertex index " + std::to_string(static_cast<long long>(v)) +
                                           " out of range [0, " + std::to_string(nv) + ")");
                            polygon.push_back(static_cast<Index>(v));
                        }
                    } else if (static_cast<int>(k) == texcoords) {
                        for (std::size_t j = 0; j + 1 < count; j += 2) {
                            const float u = static_cast<float>(body.read(p.type, "texcoord"));
                            const float v = static_cast<float>(body.read(p.type, "texcoord"));
                            soup.uvs.emplace_back(u, v);
                        }
                        if (count % 2) body.read(p.type, "texcoord");
                        if (polygon.empty()) throw fail("texcoord list comes before vertex_indices");
                        if (count != 0 && count != 2 * polygon.size())
                            throw fail("texcoord list has " + std::to_string(count) + " values for " +
                                       std::to_string(polygon.size()) + " corners");
                    } else {
                        for (std::size_t j = 0; j < count; ++j) body.read(p.type, p.name);
                    }
                });
                body.end_item();
                soup.add_polygon(polygon);
                if (corner_uv) {
                    // A face whose texcoord list was empty gets no coordinates at its corners.
                    const bool has = soup.uvs.size() == uv_start + polygon.size();
                    for (std::size_t j = 0; j < polygon.size(); ++j)
                        soup.corner_uv.push_back(has ? static_cast<Index>(uv_start + j) : invalid_index);
                }
            }
        } else if (e.name == "tristrips") {
            if (!have_vertices) throw LoadError(file, "tristrips element before the vertex element", e.header_line);
            if (have_strips) throw LoadError(file, "two tristrips elements", e.header_line);
            have_strips = true;
            read_tristrips(body, e, soup.positions.size(), soup, file);
        } else {
            // An element we do not use: read past it. One without properties has nothing to read in a binary
            // file, so it is skipped at once (in ASCII each item is a line: the loop ends with the file).
            for (std::size_t i = 0; i < e.count && !(e.properties.empty() && !body.ascii()); ++i) {
                body.begin_item(e.name);
                for (const auto& p : e.properties) {
                    if (!p.is_list) {
                        body.read(p.type, e.name);
                        continue;
                    }
                    const double n = body.read(p.count_type, "list count");
                    if (n < 0 || n > static_cast<double>(body.remaining_bytes()))
                        throw LoadError(file, "list count out of range in element " + e.name);
                    for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) body.read(p.type, e.name);
                }
                body.end_item();
            }
            soup.warnings.push_back("ignored PLY element '" + e.name + "' (" + std::to_string(e.count) + " items)");
        }
    }
    if (!have_vertices) throw LoadError(file, "no vertex element");
    if (!(have_faces || have_strips) || soup.num_polygons() == 0)
        throw LoadError(file, have_strips ? "no faces: the triangle strips hold no triangle" : "no faces");
    if (have_strips && corner_uv) throw LoadError(file, "tristrips beside faces with texcoords are not supported");
    if (vertex_uv && !corner_uv) soup.corner_uv = soup.corner_vertex;
    return soup;
}

}  // namespace zahir::io
