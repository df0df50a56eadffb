#pragma once
// Quake II MD2 models: a validating parser, the keyframe model built from it, and the skin image beside it.
//
// Layout from id Software's qfiles.h (dmdl_t and the records it points to) as summarised in
// ../shared/algorithms/textures-shading-animation.md, sec. 4. Every offset and count is checked against the file
// before anything is read or allocated; every error names the file and the byte where the problem is.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/core/error.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/io/md2_normals.hpp"
#include "zahir/io/skin_image.hpp"
#include "zahir/mesh/split_non_manifold.hpp"
#include "zahir/surface/keyframes.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/up_axis.hpp"

namespace zahir::io {

/// The 17 little-endian int32 of an MD2 header, in file order.
struct Md2Header {
    std::int32_t ident, version, skin_width, skin_height, frame_size;
    std::int32_t num_skins, num_xyz, num_st, num_tris, num_glcmds, num_frames;
    std::int32_t ofs_skins, ofs_st, ofs_tris, ofs_frames, ofs_glcmds, ofs_end;
};
inline constexpr std::size_t md2_header_size = 68;
inline constexpr std::int32_t md2_ident = 844121161;  // "IDP2" read as a little-endian int32
inline constexpr std::int32_t md2_version = 8;

struct Md2Triangle {
    std::array<std::uint16_t, 3> xyz;  // into the frame vertices
    std::array<std::uint16_t, 3> st;   // into Md2File::st
};

/// A frame as stored: 8-bit positions and normal indices, decoded position = v * scale + translate.
struct Md2Frame {
    std::string name;
    Vec3 scale{}, translate{};
    std::vector<std::array<std::uint8_t, 4>> vertices;  // x, y, z, lightnormalindex
};

/// One OpenGL command: a strip or fan of (s, t, vertex) corners; s, t are already divided by the skin size.
struct Md2GlCommand {
    bool fan = false;
    struct Corner {
        float s, t;
        std::uint32_t xyz;
    };
    std::vector<Corner> corners;
};

/// Everything the file holds, decoded and validated.
struct Md2File {
    Md2Header header{};
    std::vector<std::string> skins;               // char[64] paths (often none in player models)
    std::vector<std::array<std::int16_t, 2>> st;  // texture coordinates in skin pixels
    std::vector<Md2Triangle> triangles;
    std::vector<Md2Frame> frames;
    std::vector<Md2GlCommand> gl_commands;
    std::vector<std::string> warnings;
};

namespace detail {

class Md2Reader {
public:
    Md2Reader(std::string_view data, const std::string& name) : d_(data), name_(name) {}

    [[noreturn]] void fail(std::size_t at, const std::string& reason) const { throw LoadError(name_, reason, {}, at); }

    std::int32_t i32(std::size_t at) const {
        std::int32_t v;
        std::memcpy(&v, d_.data() + at, 4);
        return v;
    }
    std::int16_t i16(std::size_t at) const {
        std::int16_t v;
        std::memcpy(&v, d_.data() + at, 2);
        return v;
    }
    std::uint16_t u16(std::size_t at) const {
        std::uint16_t v;
        std::memcpy(&v, d_.data() + at, 2);
        return v;
    }
    std::uint8_t u8(std::size_t at) const { return static_cast<std::uint8_t>(d_[at]); }
    float f32(std::size_t at, const char* what) const {
        float v;
        std::memcpy(&v, d_.data() + at, 4);
        if (!std::isfinite(v)) fail(at, std::string(what) + " is not a finite number");
        return v;
    }
    /// A fixed-size char field, up to its first NUL (the field need not contain one).
    std::string text(std::size_t at, std::size_t size) const {
        const std::string_view f = d_.substr(at, size);
        return std::string(f.substr(0, std::min(f.find('\0'), f.size())));
    }
    std::size_t size() const { return d_.size(); }

private:
    std::string_view d_;
    const std::string& name_;
};

}  // namespace detail

/// Parses and validates an MD2 file held in memory. Throws LoadError(name, reason, byte offset).
inline Md2File parse_md2(std::string_view data, const std::string& name) {
    detail::Md2Reader r(data, name);
    if (data.size() < md2_header_size)
        r.fail(data.size(), "truncated: an MD2 header needs 68 bytes, the file has " + std::to_string(data.size()));
    Md2File out;
    Md2Header& h = out.header;
    std::int32_t w17[17];
    for (std::size_t i = 0; i < 17; ++i) w17[i] = r.i32(4 * i);
    h = {w17[0], w17[1],  w17[2],  w17[3],  w17[4],  w17[5],  w17[6],  w17[7], w17[8],
         w17[9], w17[10], w17[11], w17[12], w17[13], w17[14], w17[15], w17[16]};
    if (h.ident != md2_ident) r.fail(0, "not an MD2 file (magic is not 'IDP2')");
    if (h.version != md2_version) r.fail(4, "MD2 version " + std::to_string(h.version) + " (Zahir reads version 8)");

    // Counts first: negative ones are errors, and Quake II's own limits are warnings (engines differ).
    struct Count {
        const char* name;
        std::int32_t value;
        std::size_t at;
        std::int32_t quake_limit;
    };
    const Count counts[] = {{"num_skins", h.num_skins, 20, 32},          {"num_xyz", h.num_xyz, 24, 2048},
                            {"num_st", h.num_st, 28, 2048 * 3},          {"num_tris", h.num_tris, 32, 4096},
                            {"num_glcmds", h.num_glcmds, 36, 16384 * 4}, {"num_frames", h.num_frames, 40, 512}};
    for (const auto& c : counts) {
        if (c.value < 0) r.fail(c.at, std::string(c.name) + " is negative (" + std::to_string(c.value) + ")");
        if (c.value > c.quake_limit)
            out.warnings.push_back(std::string(c.name) + " = " + std::to_string(c.value) +
                                   " exceeds Quake II's limit of " + std::to_string(c.quake_limit));
    }
    if (h.num_xyz == 0) r.fail(24, "no vertices (num_xyz = 0)");
    if (h.num_tris == 0) r.fail(32, "no triangles (num_tris = 0)");
    if (h.num_frames == 0) r.fail(40, "no frames (num_frames = 0)");
    if (h.num_xyz > 65536)
        r.fail(24, "num_xyz = " + std::to_string(h.num_xyz) + " cannot be indexed by 16-bit triangles");
    const std::int64_t min_frame = 40 + 4 * std::int64_t{h.num_xyz};
    if (h.frame_size < min_frame)
        r.fail(16, "framesize " + std::to_string(h.frame_size) +
                       " is smaller than 40 + 4 * num_xyz = " + std::to_string(min_frame));
    if (h.num_st > 0 && (h.skin_width <= 0 || h.skin_height <= 0))
        r.fail(8, "skin size " + std::to_string(h.skin_width) + " x " + std::to_string(h.skin_height) +
                      " is not positive, so texture coordinates cannot be scaled");

    // Sections: each inside [68, ofs_end], and ofs_end inside the file.
    if (h.ofs_end < std::int32_t{md2_header_size})
        r.fail(64, "ofs_end " + std::to_string(h.ofs_end) + " is inside the header");
    if (std::size_t(h.ofs_end) > data.size())
        r.fail(data.size(), "truncated: the header says the file ends at byte " + std::to_string(h.ofs_end) +
                                ", it has " + std::to_string(data.size()) + " bytes");
    if (std::size_t(h.ofs_end) < data.size())
        out.warnings.push_back(std::to_string(data.size() - h.ofs_end) + " bytes after ofs_end ignored");
    struct Section {
        const char* name;
        std::int32_t offset;
        std::size_t offset_at;
        std::int32_t count;
        std::int64_t record;
    };
    const Section sections[] = {{"skins", h.ofs_skins, 44, h.num_skins, 64},
                                {"st", h.ofs_st, 48, h.num_st, 4},
                                {"triangles", h.ofs_tris, 52, h.num_tris, 12},
                                {"frames", h.ofs_frames, 56, h.num_frames, h.frame_size},
                                {"glcmds", h.ofs_glcmds, 60, h.num_glcmds, 4}};
    for (const auto& s : sections) {
        if (s.count == 0) continue;  // an empty section may point anywhere
        const std::int64_t end = std::int64_t{s.offset} + std::int64_t{s.count} * s.record;
        if (s.offset < std::int32_t{md2_header_size} || end > h.ofs_end)
            r.fail(s.offset_at, std::string(s.name) + " section [" + std::to_string(s.offset) + ", " +
                                    std::to_string(end) + ") lies outside the file's data [68, " +
                                    std::to_string(h.ofs_end) + ")");
    }

    for (std::int32_t i = 0; i < h.num_skins; ++i) out.skins.push_back(r.text(h.ofs_skins + 64 * std::size_t(i), 64));
    out.st.resize(h.num_st);
    for (std::int32_t i = 0; i < h.num_st; ++i)
        out.st[i] = {r.i16(h.ofs_st + 4 * std::size_t(i)), r.i16(h.ofs_st + 4 * std::size_t(i) + 2)};

    out.triangles.resize(h.num_tris);
    for (std::int32_t i = 0; i < h.num_tris; ++i) {
        const std::size_t at = h.ofs_tris + 12 * std::size_t(i);
        auto& t = out.triangles[i];
        for (int c = 0; c < 3; ++c) {
            t.xyz[c] = r.u16(at + 2 * c);
            t.st[c] = r.u16(at + 6 + 2 * c);
            if (t.xyz[c] >= h.num_xyz)
                r.fail(at + 2 * c, "triangle " + std::to_string(i) + ": vertex index " +
                                       std::to_string(r.i16(at + 2 * c)) +
                                       " out of range (num_xyz = " + std::to_string(h.num_xyz) + ")");
            if (h.num_st > 0 && t.st[c] >= h.num_st)
                r.fail(at + 6 + 2 * c, "triangle " + std::to_string(i) + ": texture coordinate index " +
                                           std::to_string(r.i16(at + 6 + 2 * c)) +
                                           " out of range (num_st = " + std::to_string(h.num_st) + ")");
        }
    }

    out.frames.resize(h.num_frames);
    std::size_t bad_normals = 0;
    for (std::int32_t f = 0; f < h.num_frames; ++f) {
        const std::size_t at = h.ofs_frames + std::size_t(h.frame_size) * std::size_t(f);
        auto& fr = out.frames[f];
        for (int c = 0; c < 3; ++c) {
            fr.scale[c] = r.f32(at + 4 * c, "frame scale");
            fr.translate[c] = r.f32(at + 12 + 4 * c, "frame translate");
        }
        // Bound the decoded coordinates (255 * scale + translate), so interpolation cannot overflow a float.
        for (int c = 0; c < 3; ++c)
            if (!(std::abs(fr.translate[c]) + 255.0f * std::abs(fr.scale[c]) <= 1e18f))
                r.fail(at + 4 * c, "frame " + std::to_string(f) + " reaches coordinates beyond 1e18 (scale " +
                                       std::to_string(fr.scale[c]) + ", translate " + std::to_string(fr.translate[c]) +
                                       ")");
        fr.name = r.text(at + 24, 16);
        fr.vertices.resize(h.num_xyz);
        for (std::int32_t v = 0; v < h.num_xyz; ++v) {
            const std::size_t p = at + 40 + 4 * std::size_t(v);
            fr.vertices[v] = {r.u8(p), r.u8(p + 1), r.u8(p + 2), r.u8(p + 3)};  // unsigned: 0..255
            if (fr.vertices[v][3] >= md2_normal_count) ++bad_normals;
        }
    }
    if (bad_normals)
        out.warnings.push_back(std::to_string(bad_normals) +
                               " vertex normal indices above 161: those normals are "
                               "recomputed from the faces");

    // GL commands: n > 0 a strip, n < 0 a fan of -n corners, 0 ends the list (gl_mesh.c, GL_DrawAliasFrameLerp).
    std::size_t w = 0;
    const std::size_t words = h.num_glcmds;
    bool terminated = words == 0;
    while (w < words) {
        const std::size_t at = h.ofs_glcmds + 4 * w;
        const std::int32_t n = r.i32(at);
        ++w;
        if (n == 0) {
            terminated = true;
            break;
        }
        const std::size_t corners = n > 0 ? std::size_t(n) : std::size_t(-std::int64_t{n});
        if (corners > (words - w) / 3)
            r.fail(at, "OpenGL command of " + std::to_string(corners) + " corners runs past num_glcmds");
        Md2GlCommand cmd;
        cmd.fan = n < 0;
        cmd.corners.resize(corners);
        for (std::size_t c = 0; c < corners; ++c, w += 3) {
            const std::size_t p = h.ofs_glcmds + 4 * w;
            const std::int32_t xyz = r.i32(p + 8);
            if (xyz < 0 || xyz >= h.num_xyz)
                r.fail(p + 8, "OpenGL command: vertex index " + std::to_string(xyz) +
                                  " out of range (num_xyz = " + std::to_string(h.num_xyz) + ")");
            cmd.corners[c] = {r.f32(p, "OpenGL command s"), r.f32(p + 4, "OpenGL command t"), std::uint32_t(xyz)};
        }
        out.gl_commands.push_back(std::move(cmd));
    }
    if (!terminated) out.warnings.push_back("OpenGL command list has no terminating 0");
    return out;
}

struct Md2Options {
    double fps = 10.0;  // Quake II animates at 10 Hz
    // The file's up axis, turned to +Y on load: MD2 is Z-up by format (X forward, Y left), so by default
    // (x, y, z) -> (x, z, -y) and the model stands facing +X; UpAxis::y keeps the file's coordinates.
    UpAxis up_axis = UpAxis::z;
};

/// The keyframe model of a parsed file, on the file's vertices (so topology and curvature see one connected
/// surface) plus the copies split_non_manifold makes so that no triangle is dropped (source_vertex maps every
/// vertex to the file's), with a texture coordinate per triangle corner: st / skin size with v flipped (v = 1 - t /
/// height, the OBJ convention; the skin image keeps its rows top to bottom). Renderers that need one UV per vertex
/// split the seams with split_uv_seams (surface/uv_seams.hpp), which keeps the map back to these vertices. Triangles
/// are reversed: Quake II's front faces are clockwise, Zahir's counter-clockwise.
inline KeyframeModel md2_keyframes(const Md2File& file, const Md2Options& options = {}) {
    const auto& h = file.header;
    KeyframeModel model;
    model.fps = options.fps;
    model.warnings = file.warnings;
    auto& soup = model.connectivity;
    for (const auto& st : file.st)
        soup.uvs.emplace_back(float(st[0]) / float(h.skin_width), 1.0f - float(st[1]) / float(h.skin_height));
    std::vector<Triangle> reversed;
    for (const auto& t : file.triangles) reversed.push_back({t.xyz[0], t.xyz[2], t.xyz[1]});
    // Triangles a half-edge mesh cannot hold (an edge of three faces, flipped neighbours...) get copies of the
    // vertices they need instead of being dropped; every copy moves with its file vertex (source_vertex).
    const mesh::ManifoldSplit split = mesh::split_non_manifold(reversed, std::size_t(h.num_xyz));
    const std::vector<Triangle>& triangles = split.triangles;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        soup.add_polygon(triangles[i]);
        const auto& t = file.triangles[i];
        if (!file.st.empty())
            soup.corner_uv.insert(soup.corner_uv.end(), {Index{t.st[0]}, Index{t.st[2]}, Index{t.st[1]}});
    }
    if (split.added_vertices() > 0) {
        model.source_vertex = split.source;
        model.warnings.push_back(std::to_string(split.added_vertices()) + " vertices duplicated so that " +
                                 std::to_string(split.triangles_changed) +
                                 " triangles are kept that a half-edge mesh cannot join to their neighbours "
                                 "(an edge of three or more triangles, or neighbours facing opposite ways)");
    }
    const auto axis = [&](Vec3 p) { return to_y_up(options.up_axis, p); };
    const std::size_t nv = split.source.size();
    for (const auto& fr : file.frames) {
        Keyframe key{fr.name, std::vector<Vec3>(nv), std::vector<Vec3>(nv)};
        bool bad_normal = false;
        for (std::size_t v = 0; v < nv; ++v) {
            const auto& b = fr.vertices[split.source[v]];
            key.positions[v] = axis(Vec3(b[0], b[1], b[2]) * fr.scale + fr.translate);
            if (b[3] < md2_normal_count) key.normals[v] = axis(md2_normal(b[3]));
            else bad_normal = true;
        }
        if (bad_normal) {
            std::vector<Vec3> computed(nv);
            compute_vertex_normals(key.positions, triangles, computed);
            for (std::size_t v = 0; v < nv; ++v)
                if (fr.vertices[split.source[v]][3] >= md2_normal_count) key.normals[v] = computed[v];
        }
        model.frames.push_back(std::move(key));
    }
    soup.positions = model.frames.front().positions;
    model.animations = animations_from_frame_names(model.frames, options.fps);
    return model;
}

/// An MD2 file, its keyframe model, and its skin image when one is found beside it.
struct LoadedMd2 {
    Md2File file;
    KeyframeModel model;
    std::optional<std::filesystem::path> skin_path;  // the image used, when one was found
    std::optional<SkinImage> skin;                   // decoded (PCX, BMP, PNG, JPEG, TGA); also model's material
    std::vector<std::string> warnings;
};

/// Where the skin image is: each skin name the file holds (its file name, beside the model, then with each image
/// extension), then MODEL.{pcx,bmp,png,jpg,jpeg,tga}, then the first image in the folder whose name starts with
/// the model's (e.g. faerie2.bmp beside faerie.md2, reported as a guess).
inline std::optional<std::filesystem::path> find_md2_skin(const std::filesystem::path& model,
                                                          const std::vector<std::string>& skins,
                                                          std::vector<std::string>& warnings) {
    namespace fs = std::filesystem;
    static constexpr std::string_view exts[] = {".pcx", ".bmp", ".png", ".jpg", ".jpeg", ".tga"};
    const fs::path dir = model.parent_path().empty() ? fs::path(".") : model.parent_path();
    std::error_code ec;
    const auto is_file = [&](const fs::path& p) { return fs::is_regular_file(p, ec); };
    for (const auto& s : skins) {
        std::string base = s;
        std::replace(base.begin(), base.end(), '\\', '/');
        const fs::path name = fs::path(base).filename();
        if (name.empty()) continue;
        if (is_file(dir / name)) return dir / name;
        for (auto e : exts)
            if (is_file(dir / fs::path(name).replace_extension(e))) return dir / fs::path(name).replace_extension(e);
    }
    for (auto e : exts)
        if (is_file(dir / fs::path(model.stem()).replace_extension(e)))
            return dir / fs::path(model.stem()).replace_extension(e);
    std::vector<fs::path> guesses;
    const std::string stem = detail::lowercase(model.stem().string());
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string file = detail::lowercase(entry.path().filename().string());
        const std::string ext = detail::lowercase(entry.path().extension().string());
        if (file.starts_with(stem) && std::find(std::begin(exts), std::end(exts), ext) != std::end(exts) &&
            is_file(entry.path()))
            guesses.push_back(entry.path());
    }
    if (guesses.empty()) return std::nullopt;
    std::sort(guesses.begin(), guesses.end());
    warnings.push_back("skin " + guesses.front().filename().string() + " chosen by its name (the model names no skin " +
                       "that exists beside it)");
    return guesses.front();
}

/// Loads an MD2 file, its keyframes and (when present and decodable) its skin. Skin problems are warnings.
inline LoadedMd2 load_md2(const std::filesystem::path& path, const Md2Options& options = {}) {
    const std::string data = detail::read_file(path);
    LoadedMd2 out;
    out.file = parse_md2(data, path.string());
    out.model = md2_keyframes(out.file, options);
    out.warnings = out.model.warnings;
    out.skin_path = find_md2_skin(path, out.file.skins, out.warnings);
    if (!out.skin_path && (!out.file.skins.empty() || !out.file.st.empty()))
        out.warnings.push_back("no skin image found beside the model");
    if (out.skin_path) {
        if (!can_decode_skin(*out.skin_path)) {
            out.warnings.push_back(
                "skin " + out.skin_path->filename().string() +
                " found but not decoded (Zahir decodes .pcx, .bmp, .png, .jpg, .jpeg and .tga skins)");
        } else {
            try {
                out.skin = load_skin_image(*out.skin_path);
                // The model's one material carries the decoded skin, so the textured style draws with it.
                Material skin;
                skin.name = out.skin_path->filename().string();
                skin.diffuse_texture = out.skin_path->string();
                skin.diffuse_image = std::make_shared<const Image>(*out.skin);
                out.model.connectivity.materials = {std::move(skin)};
            } catch (const LoadError& e) {
                out.warnings.push_back(std::string("skin not loaded: ") + e.what());
            }
        }
    }
    return out;
}

}  // namespace zahir::io
