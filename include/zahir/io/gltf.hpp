#pragma once
// glTF 2.0 loader (.gltf with external or data-URI buffers, .glb): the default scene's meshes (skinned or
// rigid, every primitive), the skeleton that moves them and the clips.
// io/gltf/ are the only headers that include tinygltf (io/detail/gltf_files.hpp, gltf_finite.hpp: its types).
//
// tinygltf's implementation is not compiled here: Debian builds it once into libtinygltf.so (libtinygltf-dev,
// CMake target TinyGLTF::TinyGLTF, which zahir::gltf links), so TINYGLTF_IMPLEMENTATION is defined in exactly
// one place, that library, and a header-only Zahir needs no "define this in one .cpp" macro of its own; the
// library also brings stb_image and nlohmann-json with it, so their include paths never reach our users.
// tinygltf checks the JSON's shape; everything it does not check (indices in range, accessors inside their
// buffers, the node tree, sampler shapes) is checked here before any byte is read, and reported as LoadError.
//
// Steps, one file each under io/gltf/: parse.hpp (file, container, tinygltf), scene.hpp (node tree, mesh nodes),
// skeleton.hpp (joints), mesh.hpp (primitives, materials, weights; morph.hpp its morph targets), clips.hpp
// (animations); reader.hpp checks every accessor. Link zahir::gltf (tinygltf) to use it; zahir/zahir.hpp does not
// include it.

#include <filesystem>

#include "zahir/io/detail/gltf_finite.hpp"
#include "zahir/io/detail/pose_range.hpp"
#include "zahir/io/gltf/clips.hpp"
#include "zahir/io/gltf/info.hpp"
#include "zahir/io/gltf/mesh.hpp"
#include "zahir/io/gltf/parse.hpp"
#include "zahir/io/gltf/reader.hpp"
#include "zahir/io/gltf/scene.hpp"
#include "zahir/io/gltf/skeleton.hpp"
#include "zahir/surface/skinned_surface.hpp"

namespace zahir::io {

/// Loads a .gltf or .glb file: every node of the default scene that has a mesh, all their primitives (triangle
/// lists, strips and fans, indexed or not) merged in scene order with their materials; one skeleton for the
/// scene: the joints of every skin used, and one joint per unskinned mesh node, which moves rigidly with that
/// node (so a clip that animates the node's TRS moves it), with all their ancestors; and every animation.
/// Morph targets are applied (POSITION and NORMAL deltas; their weights by default and as clips animate them).
/// Primitives of other modes are left out with a warning that says so, as is what morph targets give beyond those
/// deltas. A file whose scene
/// has no mesh node loads mesh 0 as stored. Throws LoadError naming the file.
inline GltfFile load_gltf(const std::filesystem::path& path) {
    detail::ParsedGltf parsed;
    detail::parse_gltf(path, parsed);
    const tinygltf::Model& m = parsed.model;
    detail::check_gltf_json_floats(m, parsed.file);
    const detail::GltfReader rd(m, parsed.file);
    GltfFile out;
    GltfInfo& info = out.info;
    info.format = parsed.glb ? "glb" : "gltf";
    info.nodes = m.nodes.size(), info.meshes = m.meshes.size(), info.skins = m.skins.size();
    info.materials = m.materials.size(), info.textures = m.textures.size(), info.images = m.images.size();
    const detail::GltfSceneNodes scene = detail::gltf_scene_nodes(m, rd, out);
    const detail::GltfJoints joints = detail::gltf_skeleton(m, rd, scene, out);
    const std::vector<Index> morph_of_node = detail::gltf_mesh(parsed, path, rd, scene, joints, out);
    detail::gltf_clips(m, rd, joints, morph_of_node, out);
    detail::check_pose_range(out.model, parsed.file);
    return out;
}

/// Loads a glTF file straight into a skinned surface of the given method and welding.
template <SkinningMethod Method = LinearBlend>
SkinnedSurface<Method> load_skinned_surface(const std::filesystem::path& path, Welding welding = Welding::exact) {
    return SkinnedSurface<Method>(load_gltf(path).model, welding);
}

}  // namespace zahir::io
