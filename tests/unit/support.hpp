#pragma once
// Test support: temporary files, data folders, and generated meshes whose geometry is known exactly.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

#include "zahir/contour/polyline.hpp"
#include "zahir/mesh/polygon_soup.hpp"
#include "zahir/mesh/primitives.hpp"

namespace zahir::test {

inline std::filesystem::path test_data(const std::string& name) {
    return std::filesystem::path(ZAHIR_TEST_DATA_DIR) / name;
}
inline std::filesystem::path bundled_data(const std::string& name) {
    return std::filesystem::path(ZAHIR_BUNDLED_DATA_DIR) / name;
}
inline std::filesystem::path shared_data(const std::string& name) {
    return std::filesystem::path(ZAHIR_SHARED_DATA_DIR) / name;
}
inline bool has_shared_data() { return std::filesystem::is_directory(ZAHIR_SHARED_DATA_DIR); }

/// The bundled Spot and every static mesh of ../shared/data (those present), the 1.38M-face armadillo_loop2.ply
/// in optimised builds only: the meshes the line tests run over.
inline std::vector<std::filesystem::path> static_meshes() {
    std::vector<std::filesystem::path> files{bundled_data("spot/spot_triangulated.obj")};
    if (has_shared_data()) {
        for (const char* f :
             {"static/bunny/bunny_pmp.off", "static/bunny/bunny_libigl.off", "static/bunny/bun_zipper.ply",
              "static/armadillo/armadillo_libigl.obj", "static/fandisk/fandisk_pmp.off",
              "static/maxplanck/max-planck.obj", "static/sphere/sphere_pmp.off", "static/sphere/hemisphere_pmp.off",
              "static/sphere/sphere_low_pmp.off", "static/camelhead/camelhead_libigl.off", "static/teapot/teapot.obj",
              "static/bob/bob_tri.obj", "static/spot/spot_quadrangulated.obj"})
            files.push_back(shared_data(f));
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
        // 1.38M faces: in the optimised build only (its curvature alone takes minutes in Debug and under ASan).
        files.push_back(shared_data("static/armadillo/armadillo_loop2.ply"));
#endif
    } else {
        MESSAGE("../shared/data is absent: Spot alone");
    }
    return files;
}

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

/// Base64 (RFC 4648, with padding), for glTF data URIs written by the tests.
inline std::string base64(const std::string& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
        out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
    }
    if (i + 1 == in.size()) {
        const unsigned v = (unsigned char)in[i] << 16;
        out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
        const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
        out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
    }
    return out;
}

/// Analytic meshes: see zahir/mesh/primitives.hpp.
inline mesh::PolygonSoup icosphere(int levels, float r = 1.0f) { return mesh::icosphere(levels, r); }
inline mesh::PolygonSoup torus(int nu, int nv, double R = 1.0, double r = 0.4) { return mesh::torus(nu, nv, R, r); }

/// Torus like torus(), but each vertex's (u, v) is jittered by up to `jitter` of a grid step (positions stay on
/// the torus) and each quad is split along a diagonal chosen at random: an irregular mesh with a known answer.
inline mesh::PolygonSoup jittered_torus(int nu, int nv, double R = 1.0, double r = 0.4, double jitter = 0.3,
                                        unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-jitter, jitter);
    std::bernoulli_distribution coin(0.5);
    mesh::PolygonSoup soup;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2.0 * std::numbers::pi * (i + d(rng)) / nu;
            const double v = 2.0 * std::numbers::pi * (j + d(rng)) / nv;
            soup.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                        r * std::sin(v));
        }
    const auto id = [&](int i, int j) { return static_cast<Index>(((i + nu) % nu) * nv + (j + nv) % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), e = id(i, j + 1);
            if (coin(rng)) {
                const Index t1[3] = {a, b, c}, t2[3] = {a, c, e};
                soup.add_polygon(t1);
                soup.add_polygon(t2);
            } else {
                const Index t1[3] = {a, b, e}, t2[3] = {b, c, e};
                soup.add_polygon(t1);
                soup.add_polygon(t2);
            }
        }
    return soup;
}

/// Open cylinder of radius r around z, z in [0, h], nt x nz vertices (nz rows), CCW outward.
inline mesh::PolygonSoup cylinder(int nt, int nz, double r = 0.5, double h = 1.0) {
    mesh::PolygonSoup soup;
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nt; ++i) {
            const double t = 2.0 * std::numbers::pi * i / nt;
            soup.positions.emplace_back(r * std::cos(t), r * std::sin(t), h * k / (nz - 1));
        }
    const auto id = [&](int i, int k) { return static_cast<Index>(k * nt + (i + nt) % nt); };
    for (int k = 0; k + 1 < nz; ++k)
        for (int i = 0; i < nt; ++i) {
            const Index t1[3] = {id(i, k), id(i + 1, k), id(i + 1, k + 1)},
                        t2[3] = {id(i, k), id(i + 1, k + 1), id(i, k + 1)};
            soup.add_polygon(t1);
            soup.add_polygon(t2);
        }
    return soup;
}

/// The Gaussian bump z = h exp(-rho^2 / 2 sigma^2) on an n x n grid over [-1, 1]^2, CCW seen from +z: its
/// curvature changes sign on the circle rho = sigma (an inflection of the profile), so it has suggestive contours,
/// ridges and valleys where the algebra puts them.
inline mesh::PolygonSoup gaussian_bump(int n, float h, float sigma) {
    mesh::PolygonSoup soup;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float x = -1.0f + 2.0f * static_cast<float>(i) / static_cast<float>(n - 1);
            const float y = -1.0f + 2.0f * static_cast<float>(j) / static_cast<float>(n - 1);
            soup.positions.emplace_back(x, y, h * std::exp(-(x * x + y * y) / (2.0f * sigma * sigma)));
        }
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const auto a = static_cast<Index>(j * n + i), b = a + 1, c = a + static_cast<Index>(n) + 1,
                       d = a + static_cast<Index>(n);
            const Index t1[3] = {a, b, c}, t2[3] = {a, c, d};
            soup.add_polygon(t1);
            soup.add_polygon(t2);
        }
    return soup;
}

/// `from`'s vertices moved by `shift` and its triangles, appended to `to` (two bodies in one mesh).
inline void append_shifted(mesh::PolygonSoup& to, const mesh::PolygonSoup& from, Vec3 shift) {
    const auto offset = static_cast<Index>(to.positions.size());
    for (const auto& p : from.positions) to.positions.push_back(p + shift);
    for (std::size_t k = 0; k < from.num_polygons(); ++k) {
        std::array<Index, 3> t;
        for (int c = 0; c < 3; ++c) t[c] = from.corner_vertex[from.offsets[k] + c] + offset;
        to.add_polygon(t);
    }
}

/// An icosphere scaled by (a, b, c) into an ellipsoid.
inline mesh::PolygonSoup ellipsoid(int levels, double a, double b, double c) {
    mesh::PolygonSoup soup = icosphere(levels, 1.0f);
    for (auto& p : soup.positions) p = Vec3(DVec3(p) * DVec3(a, b, c));
    return soup;
}

/// Every field of every point of `lines`, in order, as bits, with each line's size and closed flag (to compare two
/// sets of lines bit for bit).
inline std::vector<std::uint32_t> line_bits(const std::vector<Polyline>& lines) {
    std::vector<std::uint32_t> out;
    const auto b = [&](float x) { out.push_back(std::bit_cast<std::uint32_t>(x)); };
    for (const Polyline& l : lines) {
        out.push_back(static_cast<std::uint32_t>(l.points.size()));
        out.push_back(l.closed ? 1u : 0u);
        for (const LinePoint& p : l.points) {
            out.insert(out.end(), {p.edge[0], p.edge[1], p.face});
            for (const float x : {p.t, p.position.x, p.position.y, p.position.z, p.normal.x, p.normal.y, p.normal.z,
                                  p.value, p.test, p.ndotv, p.depth})
                b(x);
        }
    }
    return out;
}

/// Same chain structure (count, closed, length, edges, faces) and points within `tol` of each other. The two paths
/// evaluate the same per-vertex expressions, so the points are expected to agree bit for bit; `tol` (given by the
/// caller, a millionth of the model's size) only allows for the compiler evaluating an expression differently in
/// the two inlined contexts.
inline void check_same_lines(const std::vector<Polyline>& a, const std::vector<Polyline>& b, float tol) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].family == b[i].family);
        CHECK(a[i].closed == b[i].closed);
        REQUIRE(a[i].points.size() == b[i].points.size());
        for (std::size_t j = 0; j < a[i].points.size(); ++j) {
            const LinePoint &p = a[i].points[j], &q = b[i].points[j];
            CHECK(p.edge == q.edge);
            CHECK(p.face == q.face);
            CHECK(glm::distance(p.position, q.position) <= tol);
            CHECK(std::abs(p.value - q.value) <= 1e-6f);  // values of order 1 (n.v) or fs^-2 kr sin^2: rounding
            CHECK(std::abs(p.test - q.test) <= 1e-6f * (1.0f + std::abs(p.test)));
            CHECK(std::abs(p.ndotv - q.ndotv) <= 1e-6f);
        }
    }
}

}  // namespace zahir::test
