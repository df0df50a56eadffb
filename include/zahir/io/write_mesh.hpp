#pragma once
// Mesh writers: PLY (binary little-endian or ASCII, with extra per-vertex float properties), OBJ and OFF.

#include <cstring>
#include <filesystem>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "zahir/core/concepts.hpp"
#include "zahir/io/detail/output.hpp"
#include "zahir/io/detail/text.hpp"

namespace zahir::io {

/// A named per-vertex scalar written as a PLY vertex property (e.g. "k1"), one value per vertex.
struct VertexProperty {
    std::string name;
    std::span<const float> values;
};

struct PlyWriteOptions {
    bool binary = true;
    bool normals = true;  // nx ny nz from surface.normals()
};

namespace detail {

inline void check_properties(const std::filesystem::path& path, std::size_t nv, std::span<const VertexProperty> props) {
    for (const auto& p : props) {
        if (p.values.size() != nv)
            throw WriteError(path.string() + ": property '" + p.name + "' has " + std::to_string(p.values.size()) +
                             " values for " + std::to_string(nv) + " vertices");
        if (p.name.empty() || p.name.find_first_of(" \t\n") != std::string::npos)
            throw WriteError(path.string() + ": property name '" + p.name + "' is empty or has white space");
    }
}

template <class T>
void append_binary(std::string& out, T v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    out.append(b, sizeof v);  // little-endian hosts only (x86-64, aarch64): the header says so
}

inline void append_float(std::ostringstream& out, float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
    out << buf;
}

}  // namespace detail

/// Writes `surface` as PLY, vertices in the surface's order, with `extra` per-vertex properties.
template <Surface S>
void write_ply(const std::filesystem::path& path, const S& surface, std::span<const VertexProperty> extra = {},
               const PlyWriteOptions& options = {}) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Vec3> n = surface.normals();
    const std::span<const Triangle> t = surface.triangles();
    detail::check_properties(path, p.size(), extra);
    std::ostringstream header;
    header << "ply\nformat " << (options.binary ? "binary_little_endian" : "ascii") << " 1.0\n"
           << "comment written by Zahir\nelement vertex " << p.size()
           << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (options.normals) header << "property float nx\nproperty float ny\nproperty float nz\n";
    for (const auto& e : extra) header << "property float " << e.name << "\n";
    header << "element face " << t.size() << "\nproperty list uchar uint vertex_indices\nend_header\n";
    std::string out = header.str();
    if (options.binary) {
        out.reserve(out.size() + p.size() * 4 * (6 + extra.size()) + t.size() * 13);
        for (std::size_t v = 0; v < p.size(); ++v) {
            for (int k = 0; k < 3; ++k) detail::append_binary(out, p[v][k]);
            if (options.normals)
                for (int k = 0; k < 3; ++k) detail::append_binary(out, n[v][k]);
            for (const auto& e : extra) detail::append_binary(out, e.values[v]);
        }
        for (const auto& tri : t) {
            out.push_back(3);
            for (Index i : tri) detail::append_binary(out, i);
        }
    } else {
        std::ostringstream body;
        for (std::size_t v = 0; v < p.size(); ++v) {
            for (int k = 0; k < 3; ++k) detail::append_float(body, p[v][k]), body << (k < 2 ? " " : "");
            if (options.normals)
                for (int k = 0; k < 3; ++k) body << ' ', detail::append_float(body, n[v][k]);
            for (const auto& e : extra) body << ' ', detail::append_float(body, e.values[v]);
            body << '\n';
        }
        for (const auto& tri : t) body << "3 " << tri[0] << ' ' << tri[1] << ' ' << tri[2] << '\n';
        out += body.str();
    }
    detail::write_file_atomically(path, out);
}

/// Writes `surface` as OFF (positions and triangles).
template <Surface S>
void write_off(const std::filesystem::path& path, const S& surface) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Triangle> t = surface.triangles();
    std::ostringstream out;
    out << "OFF\n" << p.size() << ' ' << t.size() << " 0\n";
    for (const Vec3& q : p) {
        detail::append_float(out, q.x), out << ' ', detail::append_float(out, q.y), out << ' ';
        detail::append_float(out, q.z), out << '\n';
    }
    for (const auto& tri : t) out << "3 " << tri[0] << ' ' << tri[1] << ' ' << tri[2] << '\n';
    detail::write_file_atomically(path, out.str());
}

/// Writes `surface` as OBJ with vertex normals (and corner texture coordinates when the surface has them).
template <Surface S>
void write_obj(const std::filesystem::path& path, const S& surface) {
    const std::span<const Vec3> p = surface.positions();
    const std::span<const Vec3> n = surface.normals();
    const std::span<const Triangle> t = surface.triangles();
    std::span<const Vec2> uv;
    if constexpr (TexturedSurface<S>) {
        if (surface.has_uvs()) uv = surface.corner_uvs();
    }
    std::ostringstream out;
    out << "# written by Zahir\n";
    for (const Vec3& q : p) {
        out << "v ", detail::append_float(out, q.x), out << ' ', detail::append_float(out, q.y), out << ' ';
        detail::append_float(out, q.z), out << '\n';
    }
    for (const Vec3& q : n) {
        out << "vn ", detail::append_float(out, q.x), out << ' ', detail::append_float(out, q.y), out << ' ';
        detail::append_float(out, q.z), out << '\n';
    }
    for (const Vec2& q : uv)
        out << "vt ", detail::append_float(out, q.x), out << ' ', detail::append_float(out, q.y), out << '\n';
    for (std::size_t f = 0; f < t.size(); ++f) {
        out << 'f';
        for (int c = 0; c < 3; ++c) {
            const Index v = t[f][c] + 1;
            if (uv.empty()) out << ' ' << v << "//" << v;
            else out << ' ' << v << '/' << (3 * f + c + 1) << '/' << v;
        }
        out << '\n';
    }
    detail::write_file_atomically(path, out.str());
}

/// Picks the writer from the extension (.ply, .obj, .off).
template <Surface S>
void write_mesh(const std::filesystem::path& path, const S& surface, std::span<const VertexProperty> extra = {}) {
    const std::string ext = detail::lowercase(path.extension().string());
    if (ext == ".ply") return write_ply(path, surface, extra);
    if (!extra.empty()) throw WriteError(path.string() + ": per-vertex properties need a .ply file");
    if (ext == ".obj") return write_obj(path, surface);
    if (ext == ".off") return write_off(path, surface);
    throw WriteError(path.string() + ": unknown mesh format '" + ext + "' (write .ply, .obj or .off)");
}

}  // namespace zahir::io
