#pragma once
// glTF 2.0 loader (.gltf with external or data-URI buffers, .glb): the default scene's meshes (skinned or
// rigid, every primitive), the skeleton that moves them and the clips.
// The only header that includes tinygltf.
//
// tinygltf's implementation is not compiled here: Debian builds it once into libtinygltf.so (libtinygltf-dev,
// CMake target TinyGLTF::TinyGLTF, which zahir::core links), so TINYGLTF_IMPLEMENTATION is defined in exactly
// one place, that library, and a header-only Zahir needs no "define this in one .cpp" macro of its own; the
// library also brings stb_image and nlohmann-json with it, so their include paths never reach our users.
// tinygltf checks the JSON's shape; everything it does not check (indices in range, accessors inside their
// buffers, the node tree, sampler shapes) is checked here before any byte is read, and reported as LoadError.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "zahir/core/error.hpp"
#include "zahir/io/detail/gltf_files.hpp"
#include "zahir/io/detail/gltf_finite.hpp"
#include "zahir/io/detail/json_depth.hpp"
#include "zahir/io/detail/pose_range.hpp"
#include "zahir/io/detail/stb_decode.hpp"
#include "zahir/io/detail/text.hpp"
#include "zahir/surface/skinned_surface.hpp"

namespace zahir::io {

/// What the file holds, for `zahir info` and for users choosing a clip.
struct GltfInfo {
    struct Animation {
        std::string name;
        float duration = 0.0f;        // seconds, the latest key time
        std::size_t channels = 0;     // in the file
        std::size_t samplers = 0;
        std::size_t ignored_channels = 0;  // morph-target weights, or nodes that move no mesh
    };
    std::string format;  // "gltf" or "glb"
    std::size_t nodes = 0, meshes = 0, skins = 0, materials = 0, textures = 0, images = 0;
    std::size_t primitives = 0;  // loaded (triangles, strips, fans), merged in scene order
    std::size_t vertices = 0, triangles = 0;
    std::size_t mesh_nodes = 0;  // nodes of the default scene with a mesh, all loaded
    std::size_t skins_used = 0;  // skins of those nodes
    std::size_t morph_targets = 0;  // in the loaded meshes, not applied
    bool skinned = false;        // some mesh node has a skin (rigid mesh nodes follow their node's transform)
    std::string mesh_node;       // name of the first mesh node
    std::size_t joints = 0, influences = 0;
    bool has_normals = false, has_uvs = false;
    std::vector<std::string> joint_names;
    std::vector<Animation> animations;
};

struct GltfFile {
    SkinnedModel model;
    GltfInfo info;
};

namespace detail {

inline constexpr std::uint32_t glb_magic = 0x46546C67;  // "glTF"
inline constexpr std::uint32_t glb_json = 0x4E4F534A;   // "JSON"
inline constexpr std::uint32_t glb_bin = 0x004E4942;    // "BIN\0"

inline std::uint32_t read_u32(const std::string& d, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, d.data() + at, 4);
    return v;  // little-endian hosts (the .glb container is little-endian)
}

/// The .glb container (glTF 2.0 spec sec. 4.4): header, JSON chunk, optional BIN chunk, each inside the file.
/// Returns the length the header declares. tinygltf trusts some of these fields; we check them all first.
inline std::size_t check_glb(const std::string& d, const std::string& file) {
    if (d.size() < 12) throw LoadError(file, "truncated .glb: " + std::to_string(d.size()) + " bytes, header needs 12", {}, d.size());
    if (read_u32(d, 0) != glb_magic) throw LoadError(file, "not a .glb file (magic is not 'glTF')", {}, 0);
    if (read_u32(d, 4) != 2) throw LoadError(file, ".glb version " + std::to_string(read_u32(d, 4)) + " (only 2 is supported)", {}, 4);
    const std::size_t length = read_u32(d, 8);
    if (length > d.size())
        throw LoadError(file, "truncated .glb: header declares " + std::to_string(length) + " bytes, file has " +
                                  std::to_string(d.size()), {}, d.size());
    if (length < 20) throw LoadError(file, "truncated .glb: no JSON chunk", {}, length);
    std::size_t at = 12;
    int chunk = 0;
    while (at < length) {
        if (length - at < 8) throw LoadError(file, "truncated .glb: chunk header cut at the end", {}, at);
        const std::size_t len = read_u32(d, at);
        const std::uint32_t type = read_u32(d, at + 4);
        if (chunk == 0 && type != glb_json) throw LoadError(file, ".glb: first chunk is not JSON", {}, at + 4);
        if (chunk == 1 && type != glb_bin) throw LoadError(file, ".glb: second chunk is not BIN", {}, at + 4);
        if (len > length - at - 8)
            throw LoadError(file, "truncated .glb: chunk " + std::to_string(chunk) + " declares " + std::to_string(len) +
                                      " bytes, " + std::to_string(length - at - 8) + " remain", {}, at);
        at += 8 + len;
        ++chunk;
    }
    return length;
}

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

    AccessorView accessor(int index, const std::string& what, std::size_t components) const {
        if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size())
            fail(what + ": accessor " + std::to_string(index) + " does not exist (" + std::to_string(m_.accessors.size()) +
                 " accessors)");
        const auto& a = m_.accessors[static_cast<std::size_t>(index)];
        const std::string name = what + " (accessor " + std::to_string(index) + ")";
        if (a.sparse.isSparse) fail(name + ": sparse accessors are not supported");
        const std::size_t comps = static_cast<std::size_t>(std::max(0, tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type))));
        if (comps != components)
            fail(name + ": has " + std::to_string(comps) + " components per element, expected " + std::to_string(components));
        const std::size_t csize = component_size(a.componentType);
        if (csize == 0) fail(name + ": unknown componentType " + std::to_string(a.componentType));
        if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m_.bufferViews.size())
            fail(name + ": bufferView " + std::to_string(a.bufferView) + " does not exist (" +
                 std::to_string(m_.bufferViews.size()) + " buffer views)");
        const auto& v = m_.bufferViews[static_cast<std::size_t>(a.bufferView)];
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m_.buffers.size())
            fail(name + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const auto& b = m_.buffers[static_cast<std::size_t>(v.buffer)];
        if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
            fail(name + ": bufferView " + std::to_string(a.bufferView) + " (bytes " + std::to_string(v.byteOffset) + " + " +
                 std::to_string(v.byteLength) + ") lies beyond its buffer's " + std::to_string(b.data.size()) + " bytes");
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

    /// Floats, decoding normalised integers as glTF 2.0 sec. 3.11 says (c / 255, max(c / 127, -1), ...).
    std::vector<float> floats(int index, const std::string& what, std::size_t components) const {
        const AccessorView a = accessor(index, what, components);
        if (a.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
            fail(what + " (accessor " + std::to_string(index) + "): must be float or normalised integers");
        std::vector<float> out(a.count * components);
        for (std::size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = a.data + i * a.stride;
            for (std::size_t c = 0; c < components; ++c) out[i * components + c] = component(p, c, a.component_type);
        }
        check_finite(out, components, file_, what + " (accessor " + std::to_string(index) + ")");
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
                else if (cs == 2) { std::uint16_t s; std::memcpy(&s, p, 2); v = s; }
                else std::memcpy(&v, p, 4);
                out[i * components + c] = v;
            }
        return out;
    }

    std::size_t count(int index) const {
        return index >= 0 && static_cast<std::size_t>(index) < m_.accessors.size() ? m_.accessors[static_cast<std::size_t>(index)].count : 0;
    }

private:
    static float component(const unsigned char* p, std::size_t c, int type) {
        switch (type) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p + 4 * c, 4); return f; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return static_cast<float>(p[c]) / 255.0f;
            case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(static_cast<float>(static_cast<std::int8_t>(p[c])) / 127.0f, -1.0f);
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, p + 2 * c, 2); return static_cast<float>(s) / 65535.0f; }
            case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t s; std::memcpy(&s, p + 2 * c, 2); return std::max(static_cast<float>(s) / 32767.0f, -1.0f); }
            default: return 0.0f;  // refused earlier: normalised ints are 8 or 16 bits
        }
    }

    const tinygltf::Model& m_;
    std::string file_;
};

/// The image callback tinygltf calls while parsing. It decodes nothing: an external file keeps its path, and
/// the bytes of a data-URI image (tinygltf's own decoded copy, safe to read) are kept for decode_embedded_image.
/// A buffer-view image is read later, after its view is checked against its buffer (tinygltf hands this callback
/// a pointer into the buffer without checking the view's range).
inline bool keep_data_uri_images(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                                 const unsigned char* bytes, int size, void* user) {
    auto& kept = *static_cast<std::map<int, std::vector<std::uint8_t>>*>(user);
    if (image->bufferView < 0 && image->uri.empty() && bytes && size > 0)
        kept[index].assign(bytes, bytes + size);
    return true;
}

/// The pixels of image `index` when they are in the file (a buffer view or a data URI), decoded by stb_image;
/// nullptr, with a warning, when they cannot be decoded.
inline std::shared_ptr<const Image> decode_embedded_image(const tinygltf::Model& m, std::size_t index,
                                                          const std::map<int, std::vector<std::uint8_t>>& data_uris,
                                                          const std::string& file, std::vector<std::string>& warnings) {
    const auto& im = m.images[index];
    const std::string what = "image " + std::to_string(index) + (im.name.empty() ? "" : " '" + im.name + "'");
    std::span<const std::uint8_t> bytes;
    if (im.bufferView >= 0) {
        const auto v = static_cast<std::size_t>(im.bufferView);
        if (v >= m.bufferViews.size()) {
            warnings.push_back(what + ": buffer view " + std::to_string(v) + " does not exist (no texture)");
            return nullptr;
        }
        const auto& view = m.bufferViews[v];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= m.buffers.size() ||
            view.byteOffset > m.buffers[static_cast<std::size_t>(view.buffer)].data.size() ||
            view.byteLength > m.buffers[static_cast<std::size_t>(view.buffer)].data.size() - view.byteOffset) {
            warnings.push_back(what + ": buffer view " + std::to_string(v) + " lies outside its buffer (no texture)");
            return nullptr;
        }
        bytes = std::span(m.buffers[static_cast<std::size_t>(view.buffer)].data).subspan(view.byteOffset, view.byteLength);
    } else if (const auto it = data_uris.find(static_cast<int>(index)); it != data_uris.end()) {
        bytes = it->second;
    } else {
        warnings.push_back(what + ": no image data in the file (no texture)");
        return nullptr;
    }
    try {
        return std::make_shared<const Image>(decode_stb_image(bytes, file + " " + what));
    } catch (const LoadError& e) {
        warnings.push_back(what + " (" + (im.mimeType.empty() ? std::string("no MIME type") : im.mimeType) +
                           "): " + e.reason() + " (no texture)");
        return nullptr;
    }
}

inline Trs node_trs(const tinygltf::Node& n) {
    Trs t;
    if (n.matrix.size() == 16) {
        // A matrix node: T * R * S recovered by columns (a shear, which glTF forbids in node matrices, is lost).
        glm::mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(n.matrix[static_cast<std::size_t>(4 * c + r)]);
        t.translation = Vec3(m[3]);
        Vec3 s(glm::length(Vec3(m[0])), glm::length(Vec3(m[1])), glm::length(Vec3(m[2])));
        if (glm::determinant(glm::mat3(m)) < 0.0f) s.x = -s.x;
        glm::mat3 r;
        for (int c = 0; c < 3; ++c) r[c] = s[c] != 0.0f ? Vec3(m[c]) / s[c] : Vec3(c == 0, c == 1, c == 2);
        t.rotation = glm::normalize(glm::quat_cast(r));
        t.scale = s;
        return t;
    }
    if (n.translation.size() == 3)
        t.translation = Vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
    if (n.rotation.size() == 4)  // glTF stores XYZW
        t.rotation = glm::normalize(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3) t.scale = Vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2]));
    return t;
}

}  // namespace detail

/// Loads a .gltf or .glb file: every node of the default scene that has a mesh, all their primitives (triangle
/// lists, strips and fans, indexed or not) merged in scene order with their materials; one skeleton for the
/// scene: the joints of every skin used, and one joint per unskinned mesh node, which moves rigidly with that
/// node (so a clip that animates the node's TRS moves it), with all their ancestors; and every animation.
/// Primitives of other modes and morph targets are left out with a warning that says so. A file whose scene
/// has no mesh node loads mesh 0 as stored. Throws LoadError naming the file.
inline GltfFile load_gltf(const std::filesystem::path& path) {
    const std::string file = path.string();
    const std::string data = detail::read_file(path);
    if (data.empty()) throw LoadError(file, "empty file");
    const bool glb = data.size() >= 4 && detail::read_u32(data, 0) == detail::glb_magic;
    tinygltf::Model m;
    std::map<int, std::vector<std::uint8_t>> data_uri_images;  // image index -> encoded bytes
    {
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(detail::keep_data_uri_images, &data_uri_images);
        loader.SetFsCallbacks(detail::gltf_fs_callbacks());
        std::string err, warn;
        const std::string base = path.parent_path().empty() ? "." : path.parent_path().string();
        bool ok = false;
        try {
            if (glb) {
                const std::size_t length = detail::check_glb(data, file);
                detail::check_json_depth(std::string_view(data).substr(20, detail::read_u32(data, 12)), file);
                ok = loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(data.data()),
                                                 static_cast<unsigned int>(length), base);
            } else {
                detail::check_json_depth(data, file);
                ok = loader.LoadASCIIFromString(&m, &err, &warn, data.data(), static_cast<unsigned int>(data.size()), base);
            }
        } catch (const LoadError&) {
            throw;
        } catch (const std::exception& e) {
            throw LoadError(file, std::string("glTF parser failed: ") + e.what());
        }
        if (!ok) {
            std::string reason = err.empty() ? warn : err;
            while (!reason.empty() && (reason.back() == '\n' || reason.back() == '\r')) reason.pop_back();
            for (char& c : reason)
                if (c == '\n' || c == '\r') c = ' ';
            throw LoadError(file, "invalid glTF: " + (reason.empty() ? std::string("parser gave no reason") : reason));
        }
    }
    detail::check_gltf_json_floats(m, file);
    detail::GltfReader rd(m, file);
    GltfFile out;
    GltfInfo& info = out.info;
    info.format = glb ? "glb" : "gltf";
    info.nodes = m.nodes.size(), info.meshes = m.meshes.size(), info.skins = m.skins.size();
    info.materials = m.materials.size(), info.textures = m.textures.size(), info.images = m.images.size();
    const std::size_t nn = m.nodes.size();

    // The node tree: each node has at most one parent, children in range.
    std::vector<Index> parent(nn, invalid_index);
    for (std::size_t i = 0; i < nn; ++i)
        for (const int c : m.nodes[i].children) {
            if (c < 0 || static_cast<std::size_t>(c) >= nn)
                rd.fail("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist (" +
                        std::to_string(nn) + " nodes)");
            if (parent[static_cast<std::size_t>(c)] != invalid_index)
                rd.fail("node " + std::to_string(c) + " has two parents (nodes " +
                        std::to_string(parent[static_cast<std::size_t>(c)]) + " and " + std::to_string(i) + ")");
            parent[static_cast<std::size_t>(c)] = static_cast<Index>(i);
        }

    // The default scene (every root node when the file has no scene), walked depth first: its mesh nodes.
    std::vector<std::vector<Index>> children(nn);
    for (std::size_t i = 0; i < nn; ++i)
        for (const int c : m.nodes[i].children) children[i].push_back(static_cast<Index>(c));
    std::vector<Index> roots;
    if (!m.scenes.empty()) {
        const std::size_t si = m.defaultScene >= 0 ? static_cast<std::size_t>(m.defaultScene) : 0;
        if (si >= m.scenes.size())
            rd.fail("default scene " + std::to_string(si) + " does not exist (" + std::to_string(m.scenes.size()) + " scenes)");
        for (const int r : m.scenes[si].nodes) {
            if (r < 0 || static_cast<std::size_t>(r) >= nn)
                rd.fail("scene " + std::to_string(si) + ": node " + std::to_string(r) + " does not exist (" +
                        std::to_string(nn) + " nodes)");
            roots.push_back(static_cast<Index>(r));
        }
    } else {
        for (std::size_t i = 0; i < nn; ++i)
            if (parent[i] == invalid_index) roots.push_back(static_cast<Index>(i));
    }
    std::vector<Index> mesh_nodes;
    {
        std::vector<char> seen(nn, 0);  // a node twice in the scene (listed as a root and as a child) counts once
        std::vector<Index> stack(roots.rbegin(), roots.rend());
        while (!stack.empty()) {
            const Index v = stack.back();
            stack.pop_back();
            if (seen[v]) continue;
            seen[v] = 1;
            const auto& node = m.nodes[v];
            if (node.mesh >= 0) {
                if (static_cast<std::size_t>(node.mesh) >= m.meshes.size())
                    rd.fail("node " + std::to_string(v) + ": mesh " + std::to_string(node.mesh) + " does not exist (" +
                            std::to_string(m.meshes.size()) + " meshes)");
                if (node.skin >= 0 && static_cast<std::size_t>(node.skin) >= m.skins.size())
                    rd.fail("node " + std::to_string(v) + ": skin " + std::to_string(node.skin) + " does not exist (" +
                            std::to_string(m.skins.size()) + " skins)");
                mesh_nodes.push_back(v);
            }
            for (auto it = children[v].rbegin(); it != children[v].rend(); ++it) stack.push_back(*it);
        }
    }
    auto& warnings = out.model.warnings;
    if (mesh_nodes.empty() && m.meshes.empty()) rd.fail("no mesh");
    if (mesh_nodes.empty())
        warnings.push_back("no node of the default scene has a mesh: mesh 0 loaded as it is stored, unanimated");
    info.mesh_node = mesh_nodes.empty() ? std::string() : m.nodes[mesh_nodes[0]].name;
    info.mesh_nodes = mesh_nodes.size();

    // The joints: every used skin's, in order of first use (skinned vertices follow their joints; a skinned
    // mesh node's own transform does not apply, glTF 2.0 sec. 3.7.3), then one per rigid mesh node, with an
    // identity inverse bind matrix, so that its vertices follow the node's global transform (animated or not).
    std::vector<Index> joint_nodes;  // glTF node of each joint
    std::vector<glm::mat4> ibm;
    std::vector<Index> skin_base(m.skins.size(), invalid_index);
    std::vector<Index> rigid_joint(nn, invalid_index);
    for (const Index v : mesh_nodes) {
        const int skin_index = m.nodes[v].skin;
        if (skin_index < 0 || skin_base[static_cast<std::size_t>(skin_index)] != invalid_index) continue;
        const auto& skin = m.skins[static_cast<std::size_t>(skin_index)];
        if (skin.joints.empty()) rd.fail("skin " + std::to_string(skin_index) + " has no joints");
        skin_base[static_cast<std::size_t>(skin_index)] = static_cast<Index>(joint_nodes.size());
        for (std::size_t j = 0; j < skin.joints.size(); ++j) {
            const int node = skin.joints[j];
            if (node < 0 || static_cast<std::size_t>(node) >= nn)
                rd.fail("skin " + std::to_string(skin_index) + ": joint " + std::to_string(j) + " is node " +
                        std::to_string(node) + ", which is not in the node tree (" + std::to_string(nn) + " nodes)");
            joint_nodes.push_back(static_cast<Index>(node));
        }
        std::vector<glm::mat4> skin_ibm(skin.joints.size(), glm::mat4(1.0f));
        if (skin.inverseBindMatrices >= 0) {
            const auto f = rd.floats(skin.inverseBindMatrices, "skin " + std::to_string(skin_index) + " inverseBindMatrices", 16);
            if (f.size() / 16 < skin.joints.size())
                rd.fail("skin " + std::to_string(skin_index) + ": " + std::to_string(f.size() / 16) +
                        " inverse bind matrices for " + std::to_string(skin.joints.size()) + " joints");
            for (std::size_t j = 0; j < skin.joints.size(); ++j) std::memcpy(&skin_ibm[j][0][0], f.data() + 16 * j, 64);
        }
        ibm.insert(ibm.end(), skin_ibm.begin(), skin_ibm.end());
        ++info.skins_used;
    }
    info.skinned = info.skins_used > 0;
    for (const Index v : mesh_nodes)
        if (m.nodes[v].skin < 0) {
            rigid_joint[v] = static_cast<Index>(joint_nodes.size());
            joint_nodes.push_back(v);
            ibm.emplace_back(1.0f);
        }
    if (joint_nodes.size() > 65536)
        rd.fail(std::to_string(joint_nodes.size()) + " joints in the scene (skins and rigid mesh nodes; 65536 supported)");

    // The skeleton: every joint and all its ancestors.
    std::vector<Index> local(nn, invalid_index);  // glTF node -> skeleton input index
    std::vector<Index> members;
    for (const Index j : joint_nodes) {
        std::size_t steps = 0;
        for (Index v = j; v != invalid_index && local[v] == invalid_index; v = parent[v]) {
            if (++steps > nn) rd.fail("the node tree has a cycle through node " + std::to_string(j));
            local[v] = static_cast<Index>(members.size());
            members.push_back(v);
        }
    }
    std::vector<Index> sk_parent;
    std::vector<Trs> sk_rest;
    std::vector<std::string> sk_names;
    std::vector<Index> sk_joints;
    if (members.empty()) {  // mesh 0 outside the scene: one identity joint
        sk_parent = {invalid_index}, sk_rest = {Trs{}}, sk_names = {"(mesh)"}, sk_joints = {0};
        ibm = {glm::mat4(1.0f)};
    } else {
        for (const Index v : members) {
            sk_parent.push_back(parent[v] == invalid_index ? invalid_index : local[parent[v]]);
            sk_rest.push_back(detail::node_trs(m.nodes[v]));
            sk_names.push_back(m.nodes[v].name.empty() ? "node " + std::to_string(v) : m.nodes[v].name);
        }
        for (const Index j : joint_nodes) sk_joints.push_back(local[j]);
    }
    try {
        out.model.skeleton = Skeleton(sk_parent, sk_rest, sk_names, sk_joints, ibm);
    } catch (const std::invalid_argument& e) {
        rd.fail(e.what());
    }
    const Skeleton& sk = out.model.skeleton;
    info.joints = sk.num_joints();
    for (const Index j : sk.joints()) info.joint_names.push_back(sk.names()[j]);

    // The mesh: every primitive of every mesh node, in scene order, merged; no vertex is shared between
    // primitives, so each keeps its own components.
    struct Part {
        Index node;  // invalid_index: mesh 0 outside the scene
        std::size_t mesh;
    };
    std::vector<Part> parts;
    for (const Index v : mesh_nodes) parts.push_back({v, static_cast<std::size_t>(m.nodes[v].mesh)});
    if (parts.empty()) parts.push_back({invalid_index, 0});
    SkinnedMesh& sm = out.model.mesh;
    std::size_t sets = 0;
    bool all_normals = true, any_uvs = false;
    for (const Part& part : parts)
        for (const auto& p : m.meshes[part.mesh].primitives) {
            std::size_t s = 0;
            while (p.attributes.count("JOINTS_" + std::to_string(s)) && p.attributes.count("WEIGHTS_" + std::to_string(s))) ++s;
            if (part.node != invalid_index && m.nodes[part.node].skin >= 0) sets = std::max(sets, s);
            all_normals = all_normals && p.attributes.count("NORMAL");
            any_uvs = any_uvs || p.attributes.count("TEXCOORD_0");
        }
    const std::size_t K = info.skinned ? std::max<std::size_t>(1, 4 * sets) : 1;
    sm.influences = K;
    std::vector<Index> material_slot(m.materials.size() + 1, invalid_index);
    std::map<std::size_t, std::shared_ptr<const Image>> decoded_images;  // image index -> pixels (or none)
    std::vector<std::string> image_warnings;
    const auto material_of = [&](int mi) -> Index {
        const std::size_t key = mi >= 0 && static_cast<std::size_t>(mi) < m.materials.size() ? static_cast<std::size_t>(mi) : m.materials.size();
        if (mi >= 0 && key == m.materials.size())
            rd.fail("primitive material " + std::to_string(mi) + " does not exist (" + std::to_string(m.materials.size()) + " materials)");
        if (material_slot[key] != invalid_index) return material_slot[key];
        Material mat;
        if (key < m.materials.size()) {
            const auto& g = m.materials[key];
            mat.name = g.name.empty() ? "material " + std::to_string(key) : g.name;
            const auto& f = g.pbrMetallicRoughness.baseColorFactor;
            if (f.size() == 4) mat.diffuse = Vec3(float(f[0]), float(f[1]), float(f[2])), mat.opacity = float(f[3]);
            const int tex = g.pbrMetallicRoughness.baseColorTexture.index;
            if (tex >= 0 && static_cast<std::size_t>(tex) < m.textures.size()) {
                const int img = m.textures[static_cast<std::size_t>(tex)].source;
                if (img >= 0 && static_cast<std::size_t>(img) < m.images.size()) {
                    const auto& im = m.images[static_cast<std::size_t>(img)];
                    // A file texture keeps its path (the renderer reads it); an embedded one (a buffer view or a
                    // data URI) is decoded here, once per image.
                    if (!im.uri.empty() && !im.uri.starts_with("data:")) {
                        mat.diffuse_texture = (path.parent_path() / im.uri).string();
                    } else {
                        const auto ii = static_cast<std::size_t>(img);
                        if (!decoded_images.count(ii))
                            decoded_images[ii] = detail::decode_embedded_image(m, ii, data_uri_images, file, image_warnings);
                        mat.diffuse_image = decoded_images[ii];
                        mat.diffuse_texture.clear();
                    }
                }
            }
        }
        material_slot[key] = static_cast<Index>(sm.materials.size());
        sm.materials.push_back(mat);
        return material_slot[key];
    };
    std::map<std::string, std::size_t> skipped;  // primitive mode -> count
    std::size_t morph_meshes = 0, morph_targets = 0;
    for (const Part& part : parts) {
        const auto& mesh = m.meshes[part.mesh];
        const int skin_index = part.node == invalid_index ? -1 : m.nodes[part.node].skin;
        const std::size_t skin_joints = skin_index >= 0 ? m.skins[static_cast<std::size_t>(skin_index)].joints.size() : 0;
        const Index joint_base = skin_index >= 0 ? skin_base[static_cast<std::size_t>(skin_index)] : 0;
        const Index rigid = part.node == invalid_index ? 0 : rigid_joint[part.node];
        std::size_t targets = 0;
        for (const auto& p : mesh.primitives) targets = std::max(targets, p.targets.size());
        if (targets) ++morph_meshes, morph_targets += targets;
        for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const auto& p = mesh.primitives[pi];
            const std::string where = (part.node == invalid_index ? std::string() : "node " + std::to_string(part.node) + " ") +
                                      "mesh " + std::to_string(part.mesh) + " primitive " + std::to_string(pi);
            const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                static constexpr const char* names[] = {"points", "lines", "line loops", "line strips"};
                ++skipped[mode >= 0 && mode < 4 ? names[mode] : "mode " + std::to_string(mode)];
                continue;
            }
            const auto attr = [&](const char* name) {
                const auto it = p.attributes.find(name);
                return it == p.attributes.end() ? -1 : it->second;
            };
            if (attr("POSITION") < 0) rd.fail(where + ": no POSITION attribute");
            const auto pos = rd.floats(attr("POSITION"), where + " POSITION", 3);
            const std::size_t nv = pos.size() / 3, base = sm.positions.size();
            if (base + nv > (std::size_t{1} << 31)) rd.fail(where + ": too many vertices");
            for (std::size_t v = 0; v < nv; ++v) sm.positions.emplace_back(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
            const auto same_count = [&](const std::vector<float>& f, std::size_t comps, const char* name) {
                if (f.size() != nv * comps)
                    rd.fail(where + " " + name + ": " + std::to_string(f.size() / comps) + " elements for " +
                            std::to_string(nv) + " vertices");
            };
            if (all_normals) {
                const auto n = rd.floats(attr("NORMAL"), where + " NORMAL", 3);
                same_count(n, 3, "NORMAL");
                for (std::size_t v = 0; v < nv; ++v) sm.normals.emplace_back(n[3 * v], n[3 * v + 1], n[3 * v + 2]);
            }
            if (any_uvs) {
                if (attr("TEXCOORD_0") >= 0) {
                    const auto uv = rd.floats(attr("TEXCOORD_0"), where + " TEXCOORD_0", 2);
                    same_count(uv, 2, "TEXCOORD_0");
                    // glTF's v runs down the image; Zahir (like OBJ and OpenGL) has v up.
                    for (std::size_t v = 0; v < nv; ++v) sm.uvs.emplace_back(uv[2 * v], 1.0f - uv[2 * v + 1]);
                } else {
                    sm.uvs.resize(sm.uvs.size() + nv, Vec2(0.0f));
                }
            }
            sm.joints.resize((base + nv) * K, 0);
            sm.weights.resize((base + nv) * K, 0.0f);
            if (skin_index >= 0) {
                for (std::size_t s = 0; 4 * s < K; ++s) {
                    const int ja = attr(("JOINTS_" + std::to_string(s)).c_str());
                    const int wa = attr(("WEIGHTS_" + std::to_string(s)).c_str());
                    if (ja < 0 || wa < 0) break;
                    const auto j = rd.uints(ja, where + " JOINTS_" + std::to_string(s), 4);
                    const auto w = rd.floats(wa, where + " WEIGHTS_" + std::to_string(s), 4);
                    if (j.size() != 4 * nv || w.size() != 4 * nv)
                        rd.fail(where + ": JOINTS_" + std::to_string(s) + "/WEIGHTS_" + std::to_string(s) +
                                " do not have one element per vertex");
                    for (std::size_t v = 0; v < nv; ++v)
                        for (std::size_t k = 0; k < 4; ++k) {
                            const std::uint32_t joint = j[4 * v + k];
                            const float weight = w[4 * v + k];
                            if (joint >= skin_joints && weight != 0.0f)
                                rd.fail(where + " JOINTS_" + std::to_string(s) + ": vertex " + std::to_string(v) +
                                        " names joint " + std::to_string(joint) + ", the skin has " +
                                        std::to_string(skin_joints));
                            sm.joints[(base + v) * K + 4 * s + k] = joint_base + (joint < skin_joints ? joint : 0);
                            sm.weights[(base + v) * K + 4 * s + k] = weight;
                        }
                }
            } else {
                for (std::size_t v = 0; v < nv; ++v) sm.joints[(base + v) * K] = rigid, sm.weights[(base + v) * K] = 1.0f;
            }
            const Index mat = material_of(p.material);
            std::vector<std::uint32_t> idx;
            if (p.indices >= 0) {
                idx = rd.uints(p.indices, where + " indices", 1);
                for (std::size_t i = 0; i < idx.size(); ++i)
                    if (idx[i] >= nv)
                        rd.fail(where + " indices: index " + std::to_string(idx[i]) + " at position " + std::to_string(i) +
                                " is out of range (" + std::to_string(nv) + " vertices)");
            } else {
                idx.resize(nv);
                std::iota(idx.begin(), idx.end(), std::uint32_t{0});
            }
            const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                sm.triangles.push_back({static_cast<Index>(base + a), static_cast<Index>(base + b), static_cast<Index>(base + c)});
                sm.triangle_material.push_back(mat);
            };
            if (mode == TINYGLTF_MODE_TRIANGLES) {
                if (idx.size() % 3)
                    rd.fail(where + ": " + std::to_string(idx.size()) + (p.indices >= 0 ? " indices" : " non-indexed vertices") +
                            " is not a multiple of 3");
                for (std::size_t i = 0; i < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
            } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                // glTF 2.0 sec. 3.7.2.1: triangle i is (i, i+1, i+2), its first two swapped for odd i.
                for (std::size_t i = 0; i + 2 < idx.size(); ++i)
                    add(idx[i + (i % 2)], idx[i + 1 - (i % 2)], idx[i + 2]);
            } else {
                for (std::size_t i = 1; i + 1 < idx.size(); ++i) add(idx[i], idx[i + 1], idx[0]);
            }
            ++info.primitives;
        }
    }
    if (sm.triangles.empty()) rd.fail(parts.size() == 1 ? "mesh " + std::to_string(parts[0].mesh) + " has no triangles"
                                                        : "the scene's meshes have no triangles");
    if (!all_normals) sm.normals.clear();
    info.vertices = sm.positions.size(), info.triangles = sm.triangles.size();
    info.influences = K, info.has_normals = !sm.normals.empty(), info.has_uvs = !sm.uvs.empty();
    info.morph_targets = morph_targets;
    warnings.insert(warnings.end(), image_warnings.begin(), image_warnings.end());
    for (const auto& [what, count] : skipped)
        warnings.push_back(std::to_string(count) + " primitives skipped: " + what + " (not triangles)");
    if (morph_targets)
        warnings.push_back(std::to_string(morph_targets) + " morph targets of " + std::to_string(morph_meshes) +
                           " meshes not applied (morph targets are not implemented): the meshes keep their base shape");
    if (info.skinned) {
        const WeightReport wr = normalize_weights(K, sm.joints, sm.weights);
        if (wr.renormalised)
            warnings.push_back(std::to_string(wr.renormalised) + " vertices had weights not summing to 1 (off by more than " +
                               std::to_string(weight_sum_tolerance) + "): normalised");
        if (wr.negative) warnings.push_back(std::to_string(wr.negative) + " vertices had negative weights: set to 0");
        if (wr.unweighted)
            warnings.push_back(std::to_string(wr.unweighted) + " vertices had no weight: bound to joint " +
                               "of their first slot");
    }

    // Animations.
    for (std::size_t ai = 0; ai < m.animations.size(); ++ai) {
        const auto& a = m.animations[ai];
        const std::string where = "animation " + std::to_string(ai) + (a.name.empty() ? "" : " '" + a.name + "'");
        Clip clip;
        clip.name = a.name;
        GltfInfo::Animation ia;
        ia.name = a.name, ia.channels = a.channels.size(), ia.samplers = a.samplers.size();
        std::vector<Index> sampler_slot(a.samplers.size(), invalid_index);
        std::vector<int> sampler_width(a.samplers.size(), 0);
        for (std::size_t ci = 0; ci < a.channels.size(); ++ci) {
            const auto& c = a.channels[ci];
            const std::string cw = where + " channel " + std::to_string(ci);
            if (c.sampler < 0 || static_cast<std::size_t>(c.sampler) >= a.samplers.size())
                rd.fail(cw + ": sampler " + std::to_string(c.sampler) + " does not exist (" + std::to_string(a.samplers.size()) + " samplers)");
            if (c.target_node < 0 || static_cast<std::size_t>(c.target_node) >= nn)
                rd.fail(cw + ": target node " + std::to_string(c.target_node) + " is not in the node tree (" + std::to_string(nn) + " nodes)");
            ChannelPath target;
            if (c.target_path == "translation") target = ChannelPath::translation;
            else if (c.target_path == "rotation") target = ChannelPath::rotation;
            else if (c.target_path == "scale") target = ChannelPath::scale;
            else if (c.target_path == "weights") { ++ia.ignored_channels; continue; }
            else rd.fail(cw + ": unknown target path '" + c.target_path + "'");
            const Index node = local[static_cast<std::size_t>(c.target_node)];
            if (node == invalid_index || members.empty()) { ++ia.ignored_channels; continue; }
            const int width = target == ChannelPath::rotation ? 4 : 3;
            const std::size_t si = static_cast<std::size_t>(c.sampler);
            if (sampler_slot[si] == invalid_index) {
                const auto& s = a.samplers[si];
                const std::string sw = where + " sampler " + std::to_string(si);
                Sampler out_s;
                out_s.width = width;
                if (s.interpolation == "LINEAR") out_s.interpolation = SamplerInterpolation::linear;
                else if (s.interpolation == "STEP") out_s.interpolation = SamplerInterpolation::step;
                else if (s.interpolation == "CUBICSPLINE") out_s.interpolation = SamplerInterpolation::cubic_spline;
                else rd.fail(sw + ": unknown interpolation '" + s.interpolation + "'");
                out_s.times = rd.floats(s.input, sw + " input", 1);
                out_s.values = rd.floats(s.output, sw + " output", static_cast<std::size_t>(width));
                const std::size_t n = out_s.times.size();
                const bool cubic = out_s.interpolation == SamplerInterpolation::cubic_spline;
                if (n == 0 || (cubic && n < 2)) rd.fail(sw + ": " + std::to_string(n) + " keys is too few");
                for (std::size_t k = 0; k < n; ++k)
                    if (!std::isfinite(out_s.times[k]) || (k > 0 && out_s.times[k] < out_s.times[k - 1]))
                        rd.fail(sw + " input: key time " + std::to_string(k) + " is not finite and non-decreasing");
                const std::size_t expect = (cubic ? 3 : 1) * n * static_cast<std::size_t>(width);
                if (out_s.values.size() != expect)
                    rd.fail(sw + " output: " + std::to_string(out_s.values.size() / static_cast<std::size_t>(width)) +
                            " values for " + std::to_string(n) + " keys" + (cubic ? " (cubic spline needs 3 per key)" : ""));
                sampler_slot[si] = static_cast<Index>(clip.samplers.size());
                sampler_width[si] = width;
                clip.samplers.push_back(std::move(out_s));
            } else if (sampler_width[si] != width) {
                rd.fail(cw + ": sampler " + std::to_string(si) + " is shared by channels of different widths");
            }
            clip.channels.push_back({sk.node_of_source(node), target, sampler_slot[si]});
        }
        ia.duration = clip.duration();
        if (ia.ignored_channels)
            warnings.push_back(where + ": " + std::to_string(ia.ignored_channels) +
                               " channels ignored (morph weights, or nodes that move no mesh)");
        info.animations.push_back(ia);
        out.model.clips.push_back(std::move(clip));
    }
    detail::check_pose_range(out.model, file);
    return out;
}

/// Loads a glTF file straight into a skinned surface of the given method and welding.
template <SkinningMethod Method = LinearBlend>
SkinnedSurface<Method> load_skinned_surface(const std::filesystem::path& path, Welding welding = Welding::exact) {
    return SkinnedSurface<Method>(load_gltf(path).model, welding);
}

}  // namespace zahir::io
