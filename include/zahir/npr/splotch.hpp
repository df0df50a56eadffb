#pragma once
// Splotch: a lapped-texture patch image's shape as two grids over uv, where it has any alpha (what patches grow
// into) and where it is fully opaque (what counts as covered); the default splotch mask; the built-in example.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "zahir/core/error.hpp"
#include "zahir/core/image.hpp"
#include "zahir/core/types.hpp"

namespace zahir::npr {

/// A uv triangle, three corners.
using UvTriangle = std::array<Vec2, 3>;

/// The shape of a texture patch on an R x R grid over uv's unit square (v = 0 at the image's bottom row, as OBJ
/// and the renderer's upload have it). Praun 2000 grows a patch while its faces' uv images overlap the splotch's
/// polygonal hull and counts a face covered where the texture is opaque; here both tests are conservative cell
/// tests: a face *touches* the splotch if any cell its uv triangle overlaps has alpha > 0, and is *covered* only
/// if every cell it overlaps (each cell widened by one texel, for bilinear filtering) is fully opaque, alpha 255.
class Splotch {
public:
    Splotch() = default;
    /// From the alpha of `image` (rows top first). Throws LoadError naming `name` when the image is empty or has
    /// no fully opaque texel (nothing could ever be covered).
    explicit Splotch(const Image& image, const std::string& name = "texture", int resolution = 64) {
        if (image.width <= 0 || image.height <= 0 || image.rgba.size() != std::size_t(image.width) * image.height * 4)
            throw LoadError(name, "empty or inconsistent image");
        r_ = std::clamp(resolution, 1, std::min(image.width, image.height));
        support_.assign(std::size_t(r_) * r_, 0);
        opaque_.assign(std::size_t(r_) * r_, 0);
        const int w = image.width, h = image.height;
        const auto alpha = [&](int x, int yb) {  // yb counts rows from the bottom
            x = std::clamp(x, 0, w - 1), yb = std::clamp(yb, 0, h - 1);
            return image.pixel(x, h - 1 - yb)[3];
        };
        bool any_opaque = false;
        for (int j = 0; j < r_; ++j)
            for (int i = 0; i < r_; ++i) {
                const int x0 = i * w / r_, x1 = ((i + 1) * w + r_ - 1) / r_;  // texels [x0, x1)
                const int y0 = j * h / r_, y1 = ((j + 1) * h + r_ - 1) / r_;
                bool support = false, opaque = true;
                for (int y = y0 - 1; y <= y1; ++y)
                    for (int x = x0 - 1; x <= x1; ++x) {
                        const std::uint8_t a = alpha(x, y);
                        const bool inside = x >= x0 && x < x1 && y >= y0 && y < y1;
                        if (inside && a > 0) support = true;
                        if (a < 255) opaque = false;
                    }
                // Texels past the image's edge are transparent (the renderer clamps uv to the unit square).
                if (i == 0 || j == 0 || i == r_ - 1 || j == r_ - 1)
                    opaque = opaque && x0 > 0 && y0 > 0 && x1 < w && y1 < h;
                support_[cell(i, j)] = support;
                opaque_[cell(i, j)] = opaque;
                any_opaque = any_opaque || opaque;
            }
        if (!any_opaque)
            throw LoadError(name, "the texture has no fully opaque region (alpha 255) for lapped patches to cover");
    }

    int resolution() const { return r_; }
    bool support(int i, int j) const { return support_[cell(i, j)]; }
    bool opaque(int i, int j) const { return opaque_[cell(i, j)]; }

    /// Does the uv triangle overlap any cell where the splotch has alpha?
    bool touches(const UvTriangle& t) const {
        bool hit = false;
        visit_cells(t, [&](int i, int j) {
            if (i >= 0 && j >= 0 && i < r_ && j < r_ && support_[cell(i, j)]) hit = true;
            return !hit;
        });
        return hit;
    }
    /// Is the uv triangle inside the opaque region (every cell it overlaps is opaque)?
    bool covers(const UvTriangle& t) const {
        bool ok = true;
        visit_cells(t, [&](int i, int j) {
            if (i < 0 || j < 0 || i >= r_ || j >= r_ || !opaque_[cell(i, j)]) ok = false;
            return ok;
        });
        return ok;
    }

private:
    std::size_t cell(int i, int j) const { return std::size_t(j) * r_ + i; }

    // Calls visit(i, j) for every grid cell the triangle overlaps (separating axes: the box axes, by the loop
    // bounds, and the three edge normals), until visit returns false. Cells just outside the grid are visited
    // too (as -1 or r), and a triangle wholly outside it visits (-1, -1) once.
    template <class Visit>
    void visit_cells(const UvTriangle& t, Visit&& visit) const {
        const float r = float(r_);
        Vec2 lo = glm::min(glm::min(t[0], t[1]), t[2]) * r, hi = glm::max(glm::max(t[0], t[1]), t[2]) * r;
        if (!std::isfinite(lo.x) || !std::isfinite(lo.y) || !std::isfinite(hi.x) || !std::isfinite(hi.y)) {
            visit(-1, -1);
            return;
        }
        // A triangle far outside the grid needs no cell-by-cell walk: one outside cell stands for it.
        if (hi.x < 0.0f || hi.y < 0.0f || lo.x >= r || lo.y >= r) {
            visit(-1, -1);
            return;
        }
        lo = glm::clamp(lo, Vec2(-1.0f), Vec2(r)), hi = glm::clamp(hi, Vec2(-1.0f), Vec2(r));
        const int i0 = int(std::floor(lo.x)), i1 = int(std::floor(hi.x));
        const int j0 = int(std::floor(lo.y)), j1 = int(std::floor(hi.y));
        const Vec2 p[3] = {t[0] * r, t[1] * r, t[2] * r};
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                bool separated = false;
                for (int e = 0; e < 3 && !separated; ++e) {
                    const Vec2 a = p[e], b = p[(e + 1) % 3], c = p[(e + 2) % 3];
                    const Vec2 n(b.y - a.y, a.x - b.x);
                    const float side = glm::dot(n, c - a);
                    if (side == 0.0f) continue;  // degenerate: the box axes decide
                    // The box's corner farthest toward the triangle's side of edge (a, b).
                    const float s = side > 0.0f ? 1.0f : -1.0f;
                    const Vec2 corner(float(i) + (n.x * s > 0.0f ? 1.0f : 0.0f),
                                      float(j) + (n.y * s > 0.0f ? 1.0f : 0.0f));
                    if (glm::dot(n, corner - a) * s < 0.0f) separated = true;
                }
                if (!separated && !visit(i, j)) return;
            }
    }

    int r_ = 0;
    std::vector<std::uint8_t> support_, opaque_;
};

namespace detail {

inline float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Small deterministic hash noise for the procedural textures (no std distribution, whose output differs between
// standard libraries).
inline std::uint64_t splitmix(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
inline float uniform01(std::uint64_t& s) { return float(splitmix(s) >> 40) / float(1ull << 24); }

}  // namespace detail

/// The default splotch's alpha at uv (the unit square): an irregular blob of radius about 0.44 about the centre
/// with a feathered rim 0.07 wide; opaque within about 0.33, transparent at the square's edge.
inline float splotch_alpha(Vec2 uv) {
    const Vec2 d = uv - Vec2(0.5f);
    const float rho = glm::length(d), theta = std::atan2(d.y, d.x);
    const float edge = 0.44f + 0.03f * std::sin(3.0f * theta + 0.7f) + 0.02f * std::sin(5.0f * theta + 2.1f);
    return 1.0f - detail::smoothstep(edge - 0.07f, edge, rho);
}

/// Multiplies the image's alpha by the default splotch: what an image without an alpha channel is given.
inline void apply_splotch_mask(Image& image) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Vec2 uv((float(x) + 0.5f) / float(image.width), 1.0f - (float(y) + 0.5f) / float(image.height));
            const float a = splotch_alpha(uv);
            std::uint8_t* p = image.pixel(x, y);
            p[3] = std::uint8_t(std::lround(float(p[3]) * (a >= 0.999f ? 1.0f : a)));
        }
}

/// True when every texel is opaque: the image carries no shape of its own (a PNG without an alpha channel).
inline bool fully_opaque(const Image& image) {
    for (std::size_t i = 3; i < image.rgba.size(); i += 4)
        if (image.rgba[i] != 255) return false;
    return true;
}

/// The built-in example patch: a splotch of grass-like brush strokes that all point up the texture's v axis (so
/// the field they follow is plain to see), over a mottled green ground, with the default splotch mask.
/// Transparent texels carry the ground colour, so filtering at the rim darkens nothing.
inline Image example_texture(int size = 256) {
    Image img(size, size);
    const Vec3 ground(0.30f, 0.45f, 0.16f);
    std::vector<Vec3> color(std::size_t(size) * size);
    std::uint64_t seed = 0x1a99edull;
    // Mottled ground: a few soft blobs of lighter and darker green.
    std::vector<std::array<float, 4>> blobs;
    for (int k = 0; k < 14; ++k)
        blobs.push_back({detail::uniform01(seed), detail::uniform01(seed), 0.08f + 0.12f * detail::uniform01(seed),
                         detail::uniform01(seed) * 2.0f - 1.0f});
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const Vec2 uv((float(x) + 0.5f) / float(size), 1.0f - (float(y) + 0.5f) / float(size));
            float m = 0.0f;
            for (const auto& b : blobs) {
                const float d = glm::length(uv - Vec2(b[0], b[1])) / b[2];
                m += b[3] * std::exp(-d * d);
            }
            color[std::size_t(y) * size + x] = ground * (1.0f + 0.12f * std::clamp(m, -1.0f, 1.0f));
        }
    // Strokes: tapered, slightly curved blades from a base point upward; drawn in order, later over earlier.
    const Vec3 palette[] = {{0.12f, 0.26f, 0.07f},
                            {0.50f, 0.66f, 0.22f},
                            {0.20f, 0.38f, 0.10f},
                            {0.72f, 0.78f, 0.36f},
                            {0.36f, 0.54f, 0.16f}};
    for (int k = 0; k < 70; ++k) {
        const Vec2 base(0.12f + 0.76f * detail::uniform01(seed), 0.08f + 0.62f * detail::uniform01(seed));
        const float length = 0.18f + 0.16f * detail::uniform01(seed);
        const float bend = (detail::uniform01(seed) - 0.5f) * 0.12f;
        const float width = 0.018f + 0.012f * detail::uniform01(seed);
        const Vec3 c = palette[k % 5] * (0.9f + 0.2f * detail::uniform01(seed));
        const int x0 = std::max(0, int((base.x - 0.1f) * float(size))),
                  x1 = std::min(size - 1, int((base.x + 0.1f) * float(size)));
        const int yt0 = std::max(0, int((1.0f - base.y - length - 0.02f) * float(size)));
        const int yt1 = std::min(size - 1, int((1.0f - base.y + 0.02f) * float(size)));
        for (int y = yt0; y <= yt1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const Vec2 uv((float(x) + 0.5f) / float(size), 1.0f - (float(y) + 0.5f) / float(size));
                const float s = (uv.y - base.y) / length;  // 0 at the base, 1 at the tip
                if (s < 0.0f || s > 1.0f) continue;
                const float centre = base.x + bend * s * s;
                const float half = 0.5f * width * (1.0f - s * s);  // tapering to a point
                const float dist = std::abs(uv.x - centre);
                const float cover =
                    1.0f - detail::smoothstep(half - 1.0f / float(size), half + 1.0f / float(size), dist);
                if (cover <= 0.0f) continue;
                const float shade = 0.85f + 0.3f * s;  // lighter toward the tip
                Vec3& dst = color[std::size_t(y) * size + x];
                dst = glm::mix(dst, glm::min(c * shade, Vec3(1.0f)), cover);
            }
    }
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const Vec3 c = color[std::size_t(y) * size + x];
            std::uint8_t* p = img.pixel(x, y);
            for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
            p[3] = 255;
        }
    apply_splotch_mask(img);
    return img;
}

}  // namespace zahir::npr
