#pragma once
// Lines as SVG, so a figure can go straight into a paper: write_strokes_svg writes the stroke ribbons the GL
// line renderer draws (the same points, widths and visibility); write_lines_svg, each polyline projected by a
// view-projection matrix to a viewport as one thin path per visible run, grouped by family.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <sstream>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "zahir/contour/polyline.hpp"
#include "zahir/io/detail/output.hpp"
#include "zahir/render/strokes.hpp"

namespace zahir::io {

struct SvgStyle {
    float stroke_width = 1.5f;   // pixels
    bool hidden_dashed = false;  // draw hidden runs dashed and faint instead of leaving them out
    std::string background = "white";
};

/// Stroke colour of a family: its default, as #rrggbb (black outlines, grey interior lines).
inline std::string svg_color(const LineFamily& f) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%06x", static_cast<unsigned>(f.rgb & 0xffffffu));
    return buf;
}

/// Writes the SVG text. `view_projection` maps object space to clip space (OpenGL conventions); points behind
/// the eye (w <= 0) end a path.
inline void write_lines_svg(std::ostream& out, std::span<const Polyline> lines, const glm::mat4& view_projection,
                            int width, int height, const SvgStyle& style = {}) {
    const auto project = [&](const Vec3& p, Vec2& q) {
        const glm::vec4 c = view_projection * glm::vec4(p, 1.0f);
        if (c.w <= 0.0f) return false;
        q = Vec2((c.x / c.w * 0.5f + 0.5f) * static_cast<float>(width),
                 (0.5f - c.y / c.w * 0.5f) * static_cast<float>(height));
        return true;
    };
    char buf[64];
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" viewBox=\"0 0 " << width << ' ' << height << "\">\n";
    if (!style.background.empty())
        out << "<rect width=\"100%\" height=\"100%\" fill=\"" << style.background << "\"/>\n";
    // One path per polyline (a visibility gap starts a new subpath), in a group per family.
    std::map<LineFamily, std::string> visible, hidden;
    for (const auto& line : lines) {
        for (const bool want : {true, false}) {
            if (!want && !style.hidden_dashed) continue;
            std::string d;
            bool open = false, all = true;
            for (const auto& p : line.points) all &= p.visible == want;
            for (const auto& p : line.points) {
                Vec2 q;
                if (p.visible != want || !project(p.position, q)) {
                    open = false;
                    continue;
                }
                std::snprintf(buf, sizeof buf, "%s%.2f %.2f", open ? " L" : (d.empty() ? "M" : " M"),
                              static_cast<double>(q.x), static_cast<double>(q.y));
                d += buf;
                open = true;
            }
            if (d.empty()) continue;
            if (line.closed && all) d += " Z";
            (want ? visible : hidden)[line.family] += "<path d=\"" + d + "\"/>\n";
        }
    }
    const auto group = [&](const std::map<LineFamily, std::string>& paths, bool is_hidden) {
        for (const auto& [family, text] : paths) {
            out << "<g id=\"" << name(family) << (is_hidden ? "_hidden" : "") << "\" fill=\"none\" stroke=\""
                << svg_color(family) << "\" stroke-width=\"" << style.stroke_width
                << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"";
            if (is_hidden) out << " stroke-dasharray=\"4 3\" stroke-opacity=\"0.4\"";
            out << ">\n" << text << "</g>\n";
        }
    };
    group(hidden, true);
    group(visible, false);
    out << "</svg>\n";
}

inline void write_lines_svg(const std::filesystem::path& path, std::span<const Polyline> lines,
                            const glm::mat4& view_projection, int width, int height, const SvgStyle& style = {}) {
    std::ostringstream out;
    write_lines_svg(out, lines, view_projection, width, height, style);
    detail::write_file_atomically(path, out.str());
}

/// Writes a StrokeSet as SVG: per family (and hidden or visible), one filled path per run of equal colour,
/// whose subpaths are the ribbon's quads and the discs of its round caps and joins, every subpath wound the
/// same way so the nonzero rule fills their union once (as the GL renderer blends each ribbon once). Pieces
/// are painted in the set's order. Coordinates are pixels with 3 decimals; `background` (a CSS colour, empty
/// for none) fills the page first.
inline void write_strokes_svg(std::ostream& out, const render::StrokeSet& set,
                              const std::string& background = "white") {
    char buf[160];
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << set.width << "\" height=\"" << set.height
        << "\" viewBox=\"0 0 " << set.width << ' ' << set.height << "\">\n";
    if (!background.empty()) out << "<rect width=\"100%\" height=\"100%\" fill=\"" << background << "\"/>\n";
    const auto to8 = [](float c) { return int(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
    const auto area = [](const std::array<Vec2, 4>& q) {
        float a = 0.0f;
        for (int i = 0; i < 4; ++i) a += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
        return a;
    };
    std::string group;
    for (const auto& piece : set.pieces) {
        const std::string id = std::string(name(piece.family)) + (piece.hidden ? "_hidden" : "");
        if (id != group) {
            if (!group.empty()) out << "</g>\n";
            out << "<g id=\"" << id << "\" stroke=\"none\" fill-rule=\"nonzero\">\n";
            group = id;
        }
        const auto qs = render::quads(piece);
        const auto ds = render::discs(piece);
        if (qs.empty()) continue;
        // A quad's colour is its mean; consecutive quads of one 8-bit colour and opacity share a path.
        const auto key = [&](std::size_t i) {
            const auto &a = piece.samples[i], &b = piece.samples[i + 1];
            const Vec3 c = 0.5f * (a.color + b.color);
            const float alpha = 0.5f * (a.alpha + b.alpha);
            return std::array<int, 4>{to8(c.r), to8(c.g), to8(c.b), to8(alpha)};
        };
        std::size_t start = 0;
        while (start < qs.size()) {
            const auto k = key(start);
            std::size_t end = start + 1;
            while (end < qs.size() && key(end) == k) ++end;
            if (k[3] > 0) {
                std::string d;
                for (std::size_t i = start; i < end; ++i) {
                    auto c = qs[i].corners;
                    if (area(c) < 0.0f) std::reverse(c.begin(), c.end());
                    std::snprintf(buf, sizeof buf, "M%.3f %.3fL%.3f %.3fL%.3f %.3fL%.3f %.3fZ", double(c[0].x),
                                  double(c[0].y), double(c[1].x), double(c[1].y), double(c[2].x), double(c[2].y),
                                  double(c[3].x), double(c[3].y));
                    d += buf;
                }
                for (const auto& disc : ds) {
                    const std::size_t q = std::min(disc.sample, qs.size() - 1);
                    if (q < start || q >= end) continue;
                    const double x = disc.center.x, y = disc.center.y, r = disc.radius;
                    std::snprintf(buf, sizeof buf, "M%.3f %.3fA%.3f %.3f 0 1 1 %.3f %.3fA%.3f %.3f 0 1 1 %.3f %.3fZ",
                                  x - r, y, r, r, x + r, y, r, r, x - r, y);
                    d += buf;
                }
                std::snprintf(buf, sizeof buf, "#%02x%02x%02x", k[0], k[1], k[2]);
                out << "<path d=\"" << d << "\" fill=\"" << buf << "\"";
                if (k[3] < 255) {
                    std::snprintf(buf, sizeof buf, "%.3f", double(k[3]) / 255.0);
                    out << " fill-opacity=\"" << buf << "\"";
                }
                out << "/>\n";
            }
            start = end;
        }
    }
    if (!group.empty()) out << "</g>\n";
    out << "</svg>\n";
}

inline void write_strokes_svg(const std::filesystem::path& path, const render::StrokeSet& set,
                              const std::string& background = "white") {
    std::ostringstream out;
    write_strokes_svg(out, set, background);
    detail::write_file_atomically(path, out.str());
}

}  // namespace zahir::io
