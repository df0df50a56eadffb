// A program outside Zahir's tree: loads a mesh through the public header and prints its counts.
#include <iostream>

#include <zahir/zahir.hpp>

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
