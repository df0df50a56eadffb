#pragma once
// Test support: temporary files, data folders, and generated meshes whose geometry is known exactly.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/mesh/primitives.hpp"

namespace zahir::test {

inline std::filesystem::path test_data(const std::string& name) { return std::filesystem::path(ZAHIR_TEST_DATA_DIR) / name; }
inline std::filesystem::path bundled_data(const std::string& name) { return std::filesystem::path(ZAHIR_BUNDLED_DATA_DIR) / name; }
inline std::filesystem::path shared_data(const std::string& name) { return std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / name; }
inline bool has_shared_data() { return std::filesystem::is_directory(ZAHIR_SHARED_DATA_DIR); }

/// A fresh folder under the system temp folder, removed when the test ends.
class TempDir {
public:
    TempDir() {
        static std::mt19937_64 rng(std::random_device{}());
        path_ = std::filesystem::temp_directory_path() / ("zahir-test-" + std::to_string(rng()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::filesystem::path write(const std::string& name, std::string_view content) const {
        const auto p = path_ / name;
        std::ofstream(p, std::ios::binary).write(content.data(), static_cast<std::streamsize>(content.size()));
        return p;
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

inline std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Analytic meshes: see zahir/mesh/primitives.hpp.
inline mesh::PolygonSoup icosphere(int levels, float r = 1.0f) { return mesh::icosphere(levels, r); }
inline mesh::PolygonSoup torus(int nu, int nv, double R = 1.0, double r = 0.4) { return mesh::torus(nu, nv, R, r); }

}  // namespace zahir::test
