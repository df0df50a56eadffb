// A program outside Zahir's tree: loads a mesh through the public header and prints its counts.
#include <iostream>

#include <zahir/zahir.hpp>

// zahir.hpp is the mesh-and-lines library: it must bring neither tinygltf nor GL (this program links zahir::core
// alone in the find_package build, issue 18).
#ifdef TINY_GLTF_H_
#error "zahir/zahir.hpp includes tinygltf"
#endif
#if defined(__gl_h_) || defined(__EPOXY_GL_H) || defined(__egl_h_)
#error "zahir/zahir.hpp includes GL or EGL"
#endif

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: consumer MESH\n";
        return 2;
    }
    try {
        const auto loaded = zahir::io::load_surface(argv[1]);
        std::cout << "consumer: " << loaded.surface.num_vertices() << " vertices, " << loaded.surface.num_faces()
                  << " faces\n";
    } catch (const zahir::LoadError& e) {
        std::cerr << e.what() << "\n";
        return 2;
    }
}
