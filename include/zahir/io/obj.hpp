#pragma once
// Wavefront OBJ reader with MTL materials (Kd, Ks, Ka, Ns, d/Tr, map_Kd). Missing .mtl files, unknown
// materials and missing textures are warnings; malformed geometry is an error naming the line.

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "zahir/core/huge_pages.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/mesh/polygon_soup.hpp"

namespace zahir::io {

/// Parses MTL text into `out` (appending). Relative texture paths are resolved against `folder`. Statements
/// before the first newmtl are counted, never quoted: a file named by mtllib that is no material library at all
/// (`mtllib ../../etc/passwd`) gives one warning that shows none of its content.
inline void parse_mtl(std::string_view data, const std::string& file, const std::filesystem::path& folder,
                      std::vector<Material>& out, std::vector<std::string>& warnings) {
    using namespace detail;
    LineReader lines(data);
    std::string_view line;
    Material* current = nullptr;
    std::size_t before_newmtl = 0;
    const auto color = [&](std::string_view rest, const Where& at) {
        Vec3 c;
        std::string_view first = next_token(rest);
        if (first == "spectral" || first == "xyz")
            throw LoadError(file, "only RGB colours are supported, not '" + std::string(first) + "'", at.line);
        c.r = parse_float(first, at, "red");
        const std::string_view g = next_token(rest);
        if (g.empty()) return Vec3(c.r);  // "Kd 0.5" means grey
        c.g = parse_float(g, at, "green");
        c.b = parse_float(next_token(rest), at, "blue");
        return c;
    };
    while (lines.next(line)) {
        const auto hash = line.find('#');
        std::string_view rest = trim(hash == std::string_view::npos ? line : line.substr(0, hash));
        const Where at{file, lines.line_number()};
        const std::string_view word = next_token(rest);
        if (word.empty()) continue;
        if (word == "newmtl") {
            out.emplace_back();
            current = &out.back();
            current->name = std::string(trim(rest));
            current->library = file;
            if (current->name.empty()) throw LoadError(file, "newmtl without a name", at.line);
            continue;
        }
        if (!current) {
            ++before_newmtl;
            continue;
        }
        if (word == "Kd") current->diffuse = color(rest, at);
        else if (word == "Ks") current->specular = color(rest, at);
        else if (word == "Ka") current->ambient = color(rest, at);
        else if (word == "Ns") current->shininess = parse_float(next_token(rest), at, "Ns");
        else if (word == "d") current->opacity = parse_float(next_token(rest), at, "d");
        else if (word == "Tr") current->opacity = 1.0f - parse_float(next_token(rest), at, "Tr");
        else if (word == "map_Kd") {
            // Options come first ("-s 1 1 1", "-bm 0.5", "-clamp on"); the rest of the line is the file name,
            // which may contain spaces.
            std::string_view tail = trim(rest);
            while (tail.starts_with("-")) {
                std::string_view probe = tail;
                const std::string_view option = next_token(probe);
                int arity = 1;
                if (option == "-o" || option == "-s" || option == "-t") arity = 3;
                else if (option == "-mm") arity = 2;
                for (int k = 0; k < arity; ++k) {
                    std::string_view before = probe;
                    const std::string_view value = next_token(probe);
                    // -o/-s/-t take 1 to 3 numbers: stop at the first word that is not one.
                    if (value.empty() ||
                        (arity == 3 && k > 0 &&
                         !(std::isdigit(static_cast<unsigned char>(value[0])) || value[0] == '-' || value[0] == '.'))) {
                        probe = before;
                        break;
                    }
                }
                tail = trim(probe);
            }
            if (tail.empty()) throw LoadError(file, "map_Kd without a file name", at.line);
            std::string name(tail);
            for (char& c : name)
                if (c == '\\') c = '/';
            const std::filesystem::path texture = folder / name;
            current->diffuse_texture = texture.lexically_normal().string();
            std::uintmax_t size = 0;
            if (const auto why = unreadable_reason(texture, max_input_bytes, size))
                warnings.push_back(file + ":" + std::to_string(at.line) + ": texture '" + name + "': " + *why);
        }
        // Other statements (illum, Ni, Ke, map_Ks, bump...) do not affect Zahir's renderers.
    }
    if (!current && before_newmtl)
        warnings.push_back(file + ": not a material library (no newmtl statement in " + std::to_string(before_newmtl) +
                           " lines), ignored");
    else if (before_newmtl)
        warnings.push_back(file + ": " + std::to_string(before_newmtl) + " statements before the first newmtl ignored");
}

/// Parses OBJ text. `file` names it in errors; `folder` is where mtllib paths are looked up (empty: none is read).
inline mesh::PolygonSoup parse_obj(std::string_view data, const std::string& file,
                                   const std::filesystem::path& folder = {}) {
    using namespace detail;
    mesh::PolygonSoup soup;
    LineReader lines(data);
    std::string_view line;
    std::unordered_map<std::string, Index> material_index;
    std::vector<std::string> unknown_materials;
    Index current_material = invalid_index;
    bool any_texcoord_corner = false;
    std::vector<std::size_t> polygon_line;  // to name the line when an index fails the final check
    std::vector<long long> raw_vertex, raw_uv;
    std::size_t unknown_statements = 0;
    std::size_t normals = 0;

    // OBJ indices are 1-based; negative ones count back from the last element read so far.
    const auto resolve = [&](long long raw, std::size_t count, const Where& at, const char* what) -> long long {
        if (raw == 0) throw LoadError(file, std::string(what) + " index 0 (OBJ indices start at 1)", at.line);
        if (raw < 0) {
            const long long r = static_cast<long long>(count) + raw;
            if (r < 0)
                throw LoadError(file,
                                std::string(what) + " index " + std::to_string(raw) + " reaches before the first one",
                                at.line);
            return r;
        }
        return raw - 1;  // checked against the final count once the whole file is read
    };

    // Room for what the file holds, counted from its lines' first letters (one memchr pass), so that the arrays
    // are filled without regrowing: copying them as they grew was most of the time on 1M-face files.
    {
        std::size_t v = 0, vt = 0, corners = 0, faces = 0;
        for (std::size_t i = 0; i < data.size();) {
            while (i < data.size() && (data[i] == ' ' || data[i] == '\t')) ++i;
            const std::size_t end = std::min(data.size(), [&] {
                const void* nl = std::memchr(data.data() + i, '\n', data.size() - i);
                return nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - data.data()) : data.size();
            }());
            if (end - i >= 2 && data[i + 1] == ' ' && data[i] == 'v') ++v;
            else if (end - i >= 2 && data[i] == 'v' && data[i + 1] == 't') ++vt;
            else if (end - i >= 2 && data[i] == 'f' && (data[i + 1] == ' ' || data[i + 1] == '\t')) {
                ++faces;
                for (std::size_t k = i + 1; k < end; ++k)
                    corners += is_space(data[k]) && k + 1 < end && !is_space(data[k + 1]);
            }
            i = end + 1;
        }
        reserve_huge(soup.positions, v);
        reserve_huge(soup.uvs, vt);
        reserve_huge(soup.offsets, faces + 1);
        reserve_huge(soup.polygon_material, faces);
        reserve_huge(polygon_line, faces);
        reserve_huge(raw_vertex, corners);
        reserve_huge(raw_uv, corners);
    }

    while (lines.next(line)) {
        const auto hash = line.find('#');
        std::string_view rest = hash == std::string_view::npos ? line : line.substr(0, hash);
        const Where at{file, lines.line_number()};
        const std::string_view word = next_token(rest);
        if (word.empty()) continue;
        if (word == "v") {
            Vec3 p;
            p.x = parse_float(next_token(rest), at, "x coordinate");
            p.y = parse_float(next_token(rest), at, "y coordinate");
            p.z = parse_float(next_token(rest), at, "z coordinate");
            soup.positions.push_back(p);  // a fourth value (w) or vertex colours may follow: not used
        } else if (word == "vt") {
            Vec2 t;
            t.x = parse_float(next_token(rest), at, "u");
            const std::string_view v = next_token(rest);
            t.y = v.empty() ? 0.0f : parse_float(v, at, "v");
            soup.uvs.push_back(t);
        } else if (word == "vn") {
            for (int k = 0; k < 3; ++k) parse_float(next_token(rest), at, "normal component");
            ++normals;  // Zahir computes its own normals (see surface/normals.hpp); file normals are checked only
        } else if (word == "f" || word == "fo") {
            std::size_t corners = 0;
            for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
                const auto slash = token.find('/');
                const long long v = parse_integer(token.substr(0, slash), at, "vertex index");
                raw_vertex.push_back(resolve(v, soup.positions.size(), at, "vertex"));
                long long t = -1;
                if (slash != std::string_view::npos) {
                    std::string_view after = token.substr(slash + 1);
                    const auto slash2 = after.find('/');
                    const std::string_view ts = after.substr(0, slash2);
                    if (!ts.empty()) {
                        t = resolve(parse_integer(ts, at, "texture index"), soup.uvs.size(), at, "texture");
                        any_texcoord_corner = true;
                    }
                    if (slash2 != std::string_view::npos) {
                        const std::string_view ns = after.substr(slash2 + 1);
                        if (!ns.empty()) resolve(parse_integer(ns, at, "normal index"), normals, at, "normal");
                    }
                }
                raw_uv.push_back(t);
                ++corners;
            }
            if (corners < 3)
                throw LoadError(file, "face with " + std::to_string(corners) + " vertices (at least 3 needed)",
                                at.line);
            soup.offsets.push_back(static_cast<Index>(raw_vertex.size()));
            soup.polygon_material.push_back(current_material);
            polygon_line.push_back(at.line);
        } else if (word == "usemtl") {
            const std::string name(trim(rest));
            const auto it = material_index.find(name);
            if (it != material_index.end()) {
                current_material = it->second;
            } else {
                // Unknown (or its .mtl is missing): give it a default material of its own so faces keep their groups.
                unknown_materials.push_back(name);
                Material m;
                m.name = name;
                soup.materials.push_back(m);
                current_material = material_index[name] = static_cast<Index>(soup.materials.size() - 1);
            }
        } else if (word == "mtllib") {
            const std::string whole(trim(rest));
            if (whole.empty()) throw LoadError(file, "mtllib without a file name", at.line);
            if (folder.empty()) continue;
            // The statement may list several libraries, or one name with spaces: the whole name first.
            std::vector<std::string> names{whole};
            std::error_code ec;
            if (!std::filesystem::exists(folder / whole, ec)) {
                names.clear();
                for (auto t = next_token(rest); !t.empty(); t = next_token(rest)) names.emplace_back(t);
            }
            for (const auto& name : names) {
                const std::filesystem::path path = folder / name;
                std::string text;
                try {
                    text = read_file(path);
                } catch (const LoadError& e) {
                    soup.warnings.push_back(file + ":" + std::to_string(at.line) + ": material library '" + name +
                                            "': " + e.reason());
                    continue;
                }
                std::vector<Material> loaded;
                parse_mtl(text, path.string(), path.parent_path(), loaded, soup.warnings);
                for (auto& m : loaded) {
                    const auto [it, inserted] =
                        material_index.try_emplace(m.name, static_cast<Index>(soup.materials.size()));
                    if (inserted) soup.materials.push_back(std::move(m));
                    else soup.materials[it->second] = std::move(m);  // a later definition wins, as in most readers
                }
            }
        } else if (word == "o" || word == "g" || word == "s" || word == "l" || word == "p" || word == "mg" ||
                   word == "usemap" || word == "maplib" || word == "vp") {
            // Groups, smoothing groups, points, lines and free-form data do not make triangles.
        } else {
            ++unknown_statements;
        }
    }

    const std::size_t nv = soup.positions.size(), nt = soup.uvs.size();
    for (std::size_t k = 0; k < soup.num_polygons(); ++k) {
        for (Index c = soup.offsets[k]; c < soup.offsets[k + 1]; ++c) {
            if (raw_vertex[c] >= static_cast<long long>(nv))
                throw LoadError(file,
                                "vertex index " + std::to_string(raw_vertex[c] + 1) + " out of range (the file has " +
                                    std::to_string(nv) + " vertices)",
                                polygon_line[k]);
            if (raw_uv[c] >= static_cast<long long>(nt))
                throw LoadError(file,
                                "texture index " + std::to_string(raw_uv[c] + 1) + " out of range (the file has " +
                                    std::to_string(nt) + " texture coordinates)",
                                polygon_line[k]);
        }
    }
    if (soup.num_polygons() == 0) throw LoadError(file, "no faces");
    reserve_huge(soup.corner_vertex, raw_vertex.size());
    soup.corner_vertex.assign(raw_vertex.begin(), raw_vertex.end());
    if (any_texcoord_corner) {
        soup.corner_uv.resize(raw_uv.size());
        for (std::size_t c = 0; c < raw_uv.size(); ++c)
            soup.corner_uv[c] = raw_uv[c] < 0 ? invalid_index : static_cast<Index>(raw_uv[c]);
    }
    // Faces before the first usemtl get a default material, when any material is in play.
    bool needs_default = false;
    for (Index m : soup.polygon_material) needs_default |= m == invalid_index;
    if (needs_default) {
        soup.materials.emplace_back();
        for (Index& m : soup.polygon_material)
            if (m == invalid_index) m = static_cast<Index>(soup.materials.size() - 1);
    }
    for (const auto& name : unknown_materials)
        soup.warnings.push_back(file + ": material '" + name + "' is used but not defined in any material library");
    if (unknown_statements)
        soup.warnings.push_back(file + ": " + std::to_string(unknown_statements) + " unknown statements ignored");
    cap_warnings(soup.warnings);
    return soup;
}

}  // namespace zahir::io
