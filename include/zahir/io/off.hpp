#pragma once
// OFF reader (Geomview Object File Format): OFF, COFF, NOFF, CNOFF, STOFF and their combinations, ASCII only.

#include <string>
#include <vector>

#include "zahir/core/huge_pages.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::io {

/// Parses OFF text. Vertex order is the file's. Errors name `file` and the line.
inline mesh::PolygonSoup parse_off(std::string_view data, const std::string& file) {
    using namespace detail;
    LineReader lines(data);
    std::string_view line;
    // Next line that holds something other than a comment.
    const auto next_content = [&](std::string_view& out) {
        while (lines.next(line)) {
            const auto hash = line.find('#');
            out = trim(hash == std::string_view::npos ? line : line.substr(0, hash));
            if (!out.empty()) return true;
        }
        return false;
    };

    std::string_view content;
    if (!next_content(content)) throw LoadError(file, "empty file: no OFF header");
    std::string_view rest = content;
    const std::string keyword(next_token(rest));
    // The keyword is [ST][C][N][4][n]OFF; we take ST, C and N and refuse the rest.
    if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0)
        throw LoadError(file, "not an OFF file: first word is '" + keyword + "', expected OFF", lines.line_number());
    const std::string prefix = keyword.substr(0, keyword.size() - 3);
    bool has_uv = false, has_color = false, has_normal = false;
    {
        std::string_view p = prefix;
        if (p.starts_with("ST")) has_uv = true, p.remove_prefix(2);
        if (p.starts_with("C")) has_color = true, p.remove_prefix(1);
        if (p.starts_with("N")) has_normal = true, p.remove_prefix(1);
        if (!p.empty())
            throw LoadError(file, "unsupported OFF variant '" + keyword + "' (4D and n-dimensional OFF are not read)",
                            lines.line_number());
    }
    if (trim(rest).starts_with("BINARY"))
        throw LoadError(file, "binary OFF is not supported; convert it to ASCII OFF or PLY", lines.line_number());
    (void)has_color;  // per-vertex colours follow the coordinates; we read what we need and ignore the rest

    // Counts may follow the keyword on the same line.
    if (trim(rest).empty() && !next_content(rest)) throw LoadError(file, "truncated: no vertex and face counts");
    const Where counts_at{file, lines.line_number()};
    const long long nv = parse_integer(next_token(rest), counts_at, "vertex count");
    const long long nf = parse_integer(next_token(rest), counts_at, "face count");
    if (nv < 0 || nf < 0) throw LoadError(file, "negative vertex or face count", counts_at.line);
    // A vertex line holds at least "x y z" (6 bytes with the newline), a face line at least "3 a b c" (8).
    const auto budget = static_cast<long double>(lines.remaining());
    if (static_cast<long double>(nv) * 6 + static_cast<long double>(nf) * 8 > budget + 1)
        throw LoadError(file,
                        "truncated, or counts larger than the file: " + std::to_string(nv) + " vertices and " +
                            std::to_string(nf) + " faces cannot fit in the " + std::to_string(lines.remaining()) +
                            " bytes that follow",
                        counts_at.line);
    if (nf == 0) throw LoadError(file, "no faces (the header says 0)", counts_at.line);

    mesh::PolygonSoup soup;
    reserve_huge(soup.positions, static_cast<std::size_t>(nv));
    if (has_uv) soup.uvs.reserve(static_cast<std::size_t>(nv));
    for (long long i = 0; i < nv; ++i) {
        if (!next_content(rest))
            throw LoadError(file, "truncated: expected " + std::to_string(nv) + " vertices, found " + std::to_string(i),
                            lines.line_number());
        const Where at{file, lines.line_number()};
        Vec3 p;
        p.x = parse_float(next_token(rest), at, "x coordinate");
        p.y = parse_float(next_token(rest), at, "y coordinate");
        p.z = parse_float(next_token(rest), at, "z coordinate");
        soup.positions.push_back(p);
        if (has_normal) {
            for (int k = 0; k < 3; ++k) parse_float(next_token(rest), at, "normal component");
        }
        if (has_uv) {
            // STOFF puts the texture coordinates last, after normal and colour; colours are 3 or 4 numbers.
            std::vector<std::string_view> tail;
            for (auto t = next_token(rest); !t.empty(); t = next_token(rest)) tail.push_back(t);
            if (tail.size() < 2) throw LoadError(file, "STOFF vertex without texture coordinates", at.line);
            soup.uvs.emplace_back(parse_float(tail[tail.size() - 2], at, "u"), parse_float(tail.back(), at, "v"));
        }
    }

    reserve_huge(soup.offsets, static_cast<std::size_t>(nf) + 1);
    reserve_huge(soup.corner_vertex, static_cast<std::size_t>(nf) * 3);
    std::vector<Index> polygon;
    for (long long f = 0; f < nf; ++f) {
        if (!next_content(rest))
            throw LoadError(file, "truncated: expected " + std::to_string(nf) + " faces, found " + std::to_string(f),
                            lines.line_number());
        const Where at{file, lines.line_number()};
        const long long n = parse_integer(next_token(rest), at, "face size");
        if (n < 3) throw LoadError(file, "face with " + std::to_string(n) + " vertices (at least 3 needed)", at.line);
        if (static_cast<std::size_t>(n) > rest.size())
            throw LoadError(file, "face says " + std::to_string(n) + " vertices but the line is shorter", at.line);
        polygon.clear();
        for (long long k = 0; k < n; ++k) {
            const std::string_view token = next_token(rest);
            if (token.empty())
                throw LoadError(file, "face says " + std::to_string(n) + " vertices but lists " + std::to_string(k),
                                at.line);
            const long long v = parse_integer(token, at, "vertex index");
            if (v < 0 || v >= nv)
                throw LoadError(file,
                                "vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")",
                                at.line);
            polygon.push_back(static_cast<Index>(v));
        }
        soup.add_polygon(polygon);  // anything after the indices is a face colour, which we do not use
    }
    if (has_uv) soup.corner_uv = soup.corner_vertex;
    return soup;
}

}  // namespace zahir::io
