#pragma once
// STL reader, ASCII and binary. STL stores every triangle's corners separately; corners at bit-identical
// positions are welded (first occurrence order), since an unwelded STL has no topology to work on.

#include <cstring>
#include <string>
#include <vector>

#include "zahir/core/huge_pages.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/mesh/weld.hpp"

namespace zahir::io {

namespace detail {

inline mesh::PolygonSoup parse_stl_binary(std::string_view data, const std::string& file) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);  // little-endian on every platform we build for
    const std::size_t expected = 84 + 50 * static_cast<std::size_t>(count);
    if (expected != data.size())
        throw LoadError(file,
                        "binary STL header says " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                            " bytes) but the file has " + std::to_string(data.size()) + " bytes",
                        std::nullopt, 80);
    if (count == 0) throw LoadError(file, "no faces (binary STL with 0 triangles)", std::nullopt, 80);
    mesh::PolygonSoup soup;
    // Corners welded as they are read (what mesh::weld_duplicate_vertices gives: the first of each position,
    // in order), without an array of every corner first. Reserved for no corner shared: pages never written
    // cost nothing.
    reserve_huge(soup.positions, 3 * std::size_t{count});
    reserve_huge(soup.corner_vertex, 3 * std::size_t{count});
    reserve_huge(soup.offsets, std::size_t{count} + 1);
    mesh::detail::PositionTable welded(std::size_t{count} / 2 + 1);  // a closed mesh has about count / 2 vertices
    const auto position = [&](Index w) { return soup.positions[w]; };
    const auto corner = [&](std::size_t t, int c) {
        Vec3 p;
        std::memcpy(&p, data.data() + 84 + 50 * t + 12 + 12 * static_cast<std::size_t>(c), sizeof p);
        return p;
    };
    constexpr std::size_t ahead = 4;
    for (std::size_t t = 0; t < count; ++t) {
        const std::size_t at = 84 + 50 * t;
        float v[9];
        std::memcpy(v, data.data() + at + 12, sizeof v);
        for (int k = 0; k < 9; ++k)
            if (!std::isfinite(v[k]))
                throw LoadError(file, "triangle " + std::to_string(t) + " has a non-finite coordinate", std::nullopt,
                                at + 12 + 4 * static_cast<std::size_t>(k));
        if (t + ahead < count)
            for (int c = 0; c < 3; ++c) __builtin_prefetch(welded.home(corner(t + ahead, c)));
        for (int c = 0; c < 3; ++c) {
            const Vec3 p(v[3 * c], v[3 * c + 1], v[3 * c + 2]);
            const auto next = static_cast<Index>(soup.positions.size());
            const Index id = welded.find_or_insert(p, next, position);
            if (id == next) soup.positions.push_back(p);
            soup.corner_vertex.push_back(id);
        }
        soup.offsets.push_back(static_cast<Index>(soup.corner_vertex.size()));
    }
    return soup;
}

inline mesh::PolygonSoup parse_stl_ascii(std::string_view data, const std::string& file) {
    LineReader lines(data);
    std::string_view line;
    mesh::PolygonSoup soup;
    // A facet takes at least 7 lines and 3 "vertex x y z" lines of 14 bytes: reserved for that many (pages
    // never written cost nothing), so that the arrays do not grow by copies.
    const std::size_t most_facets = data.size() / 98 + 1;
    reserve_huge(soup.positions, 3 * most_facets);
    reserve_huge(soup.corner_vertex, 3 * most_facets);
    reserve_huge(soup.offsets, most_facets + 1);
    std::vector<Index> facet;
    bool in_facet = false, ended = false;
    std::size_t facet_line = 0;
    while (lines.next(line)) {
        std::string_view rest = line;
        const std::string_view word = next_token(rest);
        const Where at{file, lines.line_number()};
        if (word.empty()) continue;
        if (word == "solid") continue;
        if (word == "endsolid") {
            ended = true;
            continue;
        }
        if (word == "facet") {
            if (in_facet) throw LoadError(file, "'facet' inside a facet (missing endfacet)", at.line);
            in_facet = true;
            facet_line = at.line;
            facet.clear();
        } else if (word == "outer" || word == "endloop") {
            if (!in_facet) throw LoadError(file, "'" + std::string(word) + "' outside a facet", at.line);
        } else if (word == "vertex") {
            if (!in_facet) throw LoadError(file, "vertex outside a facet", at.line);
            Vec3 p;
            p.x = parse_float(next_token(rest), at, "x coordinate");
            p.y = parse_float(next_token(rest), at, "y coordinate");
            p.z = parse_float(next_token(rest), at, "z coordinate");
            facet.push_back(static_cast<Index>(soup.positions.size()));
            soup.positions.push_back(p);
        } else if (word == "endfacet") {
            if (!in_facet) throw LoadError(file, "endfacet without facet", at.line);
            if (facet.size() < 3)
                throw LoadError(file, "facet with " + std::to_string(facet.size()) + " vertices", facet_line);
            soup.add_polygon(facet);
            in_facet = false;
        } else {
            throw LoadError(file, "unexpected word '" + std::string(word) + "' in ASCII STL", at.line);
        }
    }
    if (in_facet) throw LoadError(file, "truncated: the file ends inside a facet", facet_line);
    if (soup.num_polygons() == 0) throw LoadError(file, "no faces (no complete facet)");
    if (!ended) soup.warnings.push_back("ASCII STL without 'endsolid' (the file may be truncated)");
    mesh::weld_duplicate_vertices(soup);
    return soup;
}

}  // namespace detail

/// Parses STL. A file whose size is exactly 84 + 50n for the count it carries is binary (binary files may also
/// start with "solid"); otherwise a file starting with "solid" is ASCII.
inline mesh::PolygonSoup parse_stl(std::string_view data, const std::string& file) {
    if (data.size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, data.data() + 80, 4);
        if (84 + 50 * static_cast<std::size_t>(count) == data.size()) return detail::parse_stl_binary(data, file);
    }
    if (detail::trim(data.substr(0, std::min<std::size_t>(data.size(), 256))).starts_with("solid"))
        return detail::parse_stl_ascii(data, file);
    if (data.size() < 84) throw LoadError(file, "truncated: too short for a binary STL (84-byte header)");
    return detail::parse_stl_binary(data, file);
}

}  // namespace zahir::io
