#pragma once
// Stylised strokes on the CPU: extracted polylines projected to the screen, styled per point, resampled along a
// curve policy, split by visibility and built into ribbons (quads with miter or round joins, round or flat caps).
// The GL line renderer draws these ribbons and the SVG writer writes them, so both show the same strokes.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "zahir/contour/functions.hpp"
#include "zahir/contour/polyline.hpp"
#include "zahir/render/curves.hpp"
#include "zahir/render/view.hpp"

namespace zahir::render {

enum class HiddenLines { none, dashed, faint };  // what becomes of hidden runs
enum class Cap { round, flat };                  // the ends of open strokes
enum class WidthBy { constant, depth, curvature };

/// Stroke colour of each built-in family, indexed by LineFamily::builtin (each family's own default colour); a
/// user's family, having no index, is drawn in its own `rgb`.
inline std::array<Vec3, line_family_names.size()> default_family_colors() {
    std::array<Vec3, line_family_names.size()> c;
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = line_family_names[i].first.color();
    return c;
}

/// The surface's view-axis distance per pixel (row 0 at the top, as images are stored), 0 where there is no
/// surface: the alpha channel of GBufferShading's target, read back.
struct DepthImage {
    int width = 0;
    int height = 0;
    std::vector<float> depth;
    float at(int x, int y) const { return depth[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

/// Visibility of stroke samples by a depth test against the surface pass, made per sample at the stroke's
/// centre line rather than per fragment of the widened stroke (as Cole and Finkelstein 2010 test line samples,
/// not line pixels): a fragment test would compare the ribbon's edge, a few pixels inside a silhouette, with
/// a surface that there is much nearer the eye (a sphere of radius r is sqrt(2 r d) nearer at distance d
/// inside its outline), and so cut silhouettes, while an offset large enough to prevent that lets hidden lines
/// through. A sample is visible when its depth is at most the largest surface depth within `radius` pixels
/// (no surface counts as infinitely far), times 1 + `relative`: a line lies on the surface, so near a
/// silhouette the window holds the surface's far side or the background; a line behind an occluder finds the
/// occluder in the whole window, except within `radius` pixels of the occluder's own outline, where the
/// hidden line ends. `relative` covers the facet's depth change across the window on surfaces facing the eye.
struct DepthTest {
    int radius = 1;
    float relative = 0.01f;
    bool visible(const DepthImage& image, Vec2 p, float depth) const {
        const int cx = int(std::floor(p.x)), cy = int(std::floor(p.y));
        float far = 0.0f;
        for (int y = cy - radius; y <= cy + radius; ++y)
            for (int x = cx - radius; x <= cx + radius; ++x) {
                if (x < 0 || y < 0 || x >= image.width || y >= image.height)
                    return true;  // off screen: no occluder known
                const float d = image.at(x, y);
                if (d <= 0.0f) return true;
                far = std::max(far, d);
            }
        return depth <= far * (1.0f + relative);
    }
};

/// The style policy Zahir ships: width, opacity and colour per point from the line's attributes.
struct AttributeStyle {
    float width = 2.0f;                                           // pixels
    std::array<float, line_family_names.size()> family_widths{};  // pixels per built-in family (0: `width`)
    std::array<Vec3, line_family_names.size()> colors = default_family_colors();  // the built-ins', by index
    /// DeCarlo et al. 2004: suggestive contours fade in as tan(theta) D_w kr grows past the threshold
    /// (SuggestiveContour::fade), so they do not pop on and off as the view changes.
    bool fade = false;
    float feature_size = 1.0f;  // the surface's, for the fade
    float taper = 0.0f;         // pixels over which open ends narrow to nothing (0: no taper)
    WidthBy width_by = WidthBy::constant;
    float reference_depth = 0.0f;  // WidthBy::depth: the distance drawn at `width` (0: the mean of the lines)
    HiddenLines hidden = HiddenLines::none;
    float hidden_alpha = 0.35f;  // opacity of faint and dashed hidden lines

    /// A control point's attributes (its position and depth are set by the caller).
    StrokePoint control(const Polyline& line, const LinePoint& p, float depth) const {
        StrokePoint q;
        q.depth = depth;
        const bool builtin = line.family.builtin >= 0 && std::size_t(line.family.builtin) < colors.size();
        q.width = builtin && family_widths[std::size_t(line.family.builtin)] > 0.0f
                      ? family_widths[std::size_t(line.family.builtin)]
                      : width;
        q.color = builtin ? colors[std::size_t(line.family.builtin)] : line.family.color();
        q.visible = p.visible;
        if (fade && line.family == LineFamily::suggestive) q.alpha = SuggestiveContour{feature_size}.fade(p);
        if (width_by == WidthBy::depth && reference_depth > 0.0f && depth > 0.0f)
            q.width *= std::clamp(reference_depth / depth, 0.5f, 2.0f);
        return q;
    }

    /// Along the resampled stroke: the taper at open ends and the width by screen curvature (thinner where the
    /// stroke turns within a few widths, as a pen drawn fast round a tight bend).
    void finish(std::span<StrokePoint> samples, bool closed) const {
        const std::size_t n = samples.size();
        if (n < 2) return;
        if (width_by == WidthBy::curvature)
            for (std::size_t i = 1; i + 1 < n; ++i) {
                const Vec2 a = samples[i].p - samples[i - 1].p, b = samples[i + 1].p - samples[i].p;
                const float la = glm::length(a), lb = glm::length(b);
                if (la <= 0.0f || lb <= 0.0f) continue;
                const float turn = std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0f, 1.0f));
                const float k = 2.0f * turn / (la + lb);  // 1 / radius
                samples[i].width /= 1.0f + k * width;
            }
        if (taper > 0.0f && !closed) {
            const float total = samples[n - 1].s;
            for (auto& q : samples) {
                const float t = std::clamp(std::min(q.s, total - q.s) / taper, 0.0f, 1.0f);
                q.width *= t * (2.0f - t);
            }
        }
    }
};

template <class S>
concept StrokeStyle = requires(const S& s, const Polyline& l, const LinePoint& p, float d,
                               std::span<StrokePoint> samples) {
    { s.control(l, p, d) } -> std::same_as<StrokePoint>;
    s.finish(samples, true);
    { s.hidden } -> std::convertible_to<HiddenLines>;
    { s.hidden_alpha } -> std::convertible_to<float>;
};

/// One run of samples drawn as a ribbon. Each sample has the ribbon's edge where the previous segment ends
/// (in) and where the next begins (out): the same point for a miter join, two points and a round join (a disc)
/// where the miter would be longer than the limit.
struct StrokePiece {
    LineFamily family = LineFamily::silhouette;
    bool hidden = false;
    bool closed = false;
    Cap cap = Cap::round;
    std::vector<StrokePoint> samples;
    std::vector<Vec2> left_in, right_in, left_out, right_out;
    std::vector<char> round_join;
};

/// A ribbon's quad between samples a and a + 1, corners in order (a left, b left, b right, a right).
struct StrokeQuad {
    std::array<Vec2, 4> corners;
    std::size_t a = 0;
};
/// A disc a round cap or join adds.
struct StrokeDisc {
    Vec2 center;
    float radius = 0.0f;
    std::size_t sample = 0;
};

inline std::vector<StrokeQuad> quads(const StrokePiece& piece) {
    std::vector<StrokeQuad> out;
    for (std::size_t i = 0; i + 1 < piece.samples.size(); ++i)
        out.push_back({{piece.left_out[i], piece.left_in[i + 1], piece.right_in[i + 1], piece.right_out[i]}, i});
    return out;
}

inline std::vector<StrokeDisc> discs(const StrokePiece& piece) {
    std::vector<StrokeDisc> out;
    const std::size_t n = piece.samples.size();
    for (std::size_t i = 0; i < n; ++i) {
        const bool end = !piece.closed && (i == 0 || i + 1 == n);
        if ((end && piece.cap == Cap::round) || (!end && piece.round_join[i]))
            if (piece.samples[i].width > 0.0f) out.push_back({piece.samples[i].p, 0.5f * piece.samples[i].width, i});
    }
    return out;
}

/// Segments of a disc drawn as a polygon: the chord's sagitta stays under 1/20 pixel.
inline int disc_segments(float radius) {
    const float sagitta = 0.05f;
    if (radius <= sagitta) return 8;
    return std::clamp(int(std::ceil(std::numbers::pi_v<float> / std::acos(1.0f - sagitta / radius))), 8, 128);
}

/// Screen-space triangle ribbons (glLineWidth does nothing in a core profile): miter joins up to
/// `miter_limit` half-widths, round joins beyond, and round or flat caps.
struct RibbonStroke {
    Cap cap = Cap::round;
    float miter_limit = 2.0f;

    StrokePiece build(std::vector<StrokePoint> samples, bool closed, LineFamily family, bool hidden) const {
        StrokePiece piece;
        piece.family = family;
        piece.hidden = hidden;
        piece.closed = closed;
        piece.cap = cap;
        const std::size_t n = samples.size();
        piece.left_in.resize(n), piece.right_in.resize(n), piece.left_out.resize(n), piece.right_out.resize(n);
        piece.round_join.assign(n, 0);
        // Unit direction of each segment; a zero-length one takes its neighbour's.
        std::vector<Vec2> dir(n > 1 ? n - 1 : 0, Vec2(1.0f, 0.0f));
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const Vec2 d = samples[i + 1].p - samples[i].p;
            const float l = glm::length(d);
            if (l > 1e-6f) dir[i] = d / l;
            else if (i > 0) dir[i] = dir[i - 1];
        }
        // Leading zero-length segments take the first real direction.
        for (std::size_t i = dir.size(); i-- > 1;)
            if (glm::length(samples[i].p - samples[i - 1].p) <= 1e-6f) dir[i - 1] = dir[i];
        const auto normal = [](Vec2 d) { return Vec2(-d.y, d.x); };
        const bool wraps = closed && n > 2;
        for (std::size_t i = 0; i < n; ++i) {
            const float h = 0.5f * samples[i].width;
            const Vec2 p = samples[i].p;
            const bool first = i == 0, last = i + 1 == n;
            if (n < 2) {
                piece.left_in[i] = piece.left_out[i] = piece.right_in[i] = piece.right_out[i] = p;
                continue;
            }
            if ((first || last) && !wraps) {
                const Vec2 m = normal(first ? dir[0] : dir[n - 2]);
                piece.left_in[i] = piece.left_out[i] = p + h * m;
                piece.right_in[i] = piece.right_out[i] = p - h * m;
                continue;
            }
            // The join between the segment in and the segment out (a closed ribbon's last sample is its first).
            const Vec2 din = first || last ? dir[n - 2] : dir[i - 1];
            const Vec2 dout = first || last ? dir[0] : dir[i];
            const Vec2 nin = normal(din), nout = normal(dout);
            const Vec2 sum = nin + nout;
            const float sl = glm::length(sum);
            const Vec2 m = sl > 1e-6f ? sum / sl : nout;
            const float c = glm::dot(m, nout);
            if (sl > 1e-6f && c > 0.0f && 1.0f / c <= miter_limit) {
                piece.left_in[i] = piece.left_out[i] = p + (h / c) * m;
                piece.right_in[i] = piece.right_out[i] = p - (h / c) * m;
            } else {
                piece.left_in[i] = p + h * nin, piece.right_in[i] = p - h * nin;
                piece.left_out[i] = p + h * nout, piece.right_out[i] = p - h * nout;
                piece.round_join[i] = 1;
            }
        }
        piece.samples = std::move(samples);
        return piece;
    }
};

template <class K>
concept StrokePolicy = requires(const K& k, std::vector<StrokePoint> s, LineFamily f) {
    { k.build(s, true, f, true) } -> std::same_as<StrokePiece>;
};

static_assert(StrokePolicy<RibbonStroke> && StrokeStyle<AttributeStyle>);

/// Every stroke of one view, in drawing order (later pieces are on top): hidden before visible, interior
/// lines before silhouettes and boundaries.
struct StrokeSet {
    int width = 0;
    int height = 0;
    std::vector<StrokePiece> pieces;
};

/// Maps object space to the view's pixels (y down) and view-axis distance.
struct ScreenProjection {
    glm::mat4 view_matrix{1.0f};
    glm::mat4 view_projection{1.0f};
    int width = 0, height = 0;

    explicit ScreenProjection(const View& v)
        : view_matrix(v.camera.view()),
          view_projection(v.camera.projection(v.aspect()) * v.camera.view()),
          width(v.width),
          height(v.height) {}
    /// False for a point at or behind the eye plane.
    bool operator()(Vec3 x, Vec2& pixel, float& depth) const {
        const glm::vec4 c = view_projection * glm::vec4(x, 1.0f);
        if (!(c.w > 1e-12f)) return false;
        pixel = Vec2((c.x / c.w * 0.5f + 0.5f) * float(width), (0.5f - c.y / c.w * 0.5f) * float(height));
        depth = -(view_matrix * glm::vec4(x, 1.0f)).z;
        return true;
    }
};

namespace detail {

inline int family_rank(const LineFamily& f) { return f.outline ? 1 : 0; }

/// Splits a resampled stroke into runs of one visibility; where it changes, a point halfway between the two
/// samples ends one run and starts the next. A closed stroke with no change stays one closed run.
inline std::vector<std::pair<std::vector<StrokePoint>, bool>> visibility_runs(std::vector<StrokePoint> s,
                                                                              bool& closed) {
    std::vector<std::pair<std::vector<StrokePoint>, bool>> runs;
    const std::size_t n = s.size();
    if (n == 0) return runs;
    std::size_t start = 0;
    if (closed) {
        std::size_t change = n;
        for (std::size_t i = 0; i + 1 < n && change == n; ++i)
            if (s[i].visible != s[i + 1].visible) change = i + 1;
        if (change == n) {
            const bool v = s.front().visible;
            runs.emplace_back(std::move(s), v);
            return runs;
        }
        // Rotate so the stroke starts where visibility changes; drop the duplicate closing sample.
        s.pop_back();
        std::rotate(s.begin(), s.begin() + std::ptrdiff_t(change), s.end());
        s.push_back(s.front());
        closed = false;
        start = 0;
    }
    std::vector<StrokePoint> run{s[start]};
    for (std::size_t i = start + 1; i < s.size(); ++i) {
        if (s[i].visible != run.back().visible) {
            StrokePoint mid = detail::lerp_attributes(run.back(), s[i], 0.5f);
            mid.p = 0.5f * (run.back().p + s[i].p);
            mid.s = 0.5f * (run.back().s + s[i].s);
            mid.visible = run.back().visible;
            run.push_back(mid);
            const bool v = run.front().visible;
            runs.push_back({std::move(run), v});
            mid.visible = s[i].visible;
            run = {mid};
        }
        run.push_back(s[i]);
    }
    const bool v = run.front().visible;
    runs.push_back({std::move(run), v});
    return runs;
}

/// Dashes of `dash` pixels with `gap` pixels between them, along a run's arc length.
inline std::vector<std::vector<StrokePoint>> dashes(const std::vector<StrokePoint>& run, float dash, float gap) {
    std::vector<std::vector<StrokePoint>> out;
    if (run.size() < 2) return out;
    const float period = dash + gap;
    const float s0 = run.front().s;
    const auto at = [&](std::size_t i, float s) {
        const StrokePoint &a = run[i], &b = run[i + 1];
        const float u = b.s > a.s ? (s - a.s) / (b.s - a.s) : 0.0f;
        StrokePoint q = lerp_attributes(a, b, u);
        q.p = a.p + (b.p - a.p) * u;
        q.s = s;
        q.visible = a.visible;
        return q;
    };
    std::vector<StrokePoint> cur;
    for (std::size_t i = 0; i + 1 < run.size(); ++i) {
        const float a = run[i].s, b = run[i + 1].s;
        // Phase boundaries inside (a, b].
        float s = a;
        while (s < b) {
            const float phase = std::fmod(s - s0, period);
            const bool on = phase < dash;
            const float next = std::min(b, s - phase + (on ? dash : period));
            if (on) {
                if (cur.empty()) cur.push_back(at(i, s));
                cur.push_back(at(i, next));
            } else if (!cur.empty()) {
                out.push_back(std::move(cur));
                cur.clear();
            }
            if (next <= s) break;
            s = next;
        }
    }
    if (cur.size() >= 2) out.push_back(std::move(cur));
    return out;
}

}  // namespace detail

/// Builds the strokes of `lines` for one view: project, style (Style::control), resample (Curve, every
/// `spacing` pixels), optionally test visibility against a depth image (otherwise each point keeps the
/// visibility the extraction's policy gave it), finish (Style::finish), split by visibility and build ribbons
/// (Stroke). Hidden runs are left out, drawn faint, or dashed and faint, as the style says.
template <class Curve = AnyCurve, StrokePolicy Stroke = RibbonStroke, StrokeStyle Style = AttributeStyle>
struct StrokeBuilder {
    Curve curve{};
    Stroke stroke{};
    Style style{};
    float spacing = 2.0f;                 // pixels between samples
    std::optional<DepthTest> depth_test;  // used when build() is given a depth image

    StrokeSet build(std::span<const Polyline> lines, const View& view, const DepthImage* depth = nullptr) const {
        StrokeSet out;
        out.width = view.width;
        out.height = view.height;
        const ScreenProjection project(view);
        Style st = style;
        if constexpr (requires { st.reference_depth; }) {
            if (st.width_by == WidthBy::depth && st.reference_depth <= 0.0f) {
                double sum = 0;
                std::size_t count = 0;
                Vec2 q;
                float d;
                for (const auto& l : lines)
                    for (const auto& p : l.points)
                        if (project(p.position, q, d)) sum += d, ++count;
                st.reference_depth = count ? float(sum / double(count)) : 1.0f;
            }
        }
        std::vector<StrokePiece> pieces;
        for (const auto& line : lines) {
            // Control points; a point behind the eye splits the line.
            std::vector<std::vector<StrokePoint>> parts(1);
            bool closed = line.closed;
            for (const auto& p : line.points) {
                StrokePoint q;
                float d = 0.0f;
                Vec2 pixel;
                if (!project(p.position, pixel, d)) {
                    closed = false;
                    if (!parts.back().empty()) parts.emplace_back();
                    continue;
                }
                q = st.control(line, p, d);
                q.p = pixel;
                q.depth = d;
                parts.back().push_back(q);
            }
            if (parts.size() > 1) closed = false;
            for (auto& control : parts) {
                if (control.size() < 2) continue;
                auto samples = resample(curve, std::span<const StrokePoint>(control), closed, spacing);
                if (depth && depth_test)
                    for (auto& q : samples) q.visible = depth_test->visible(*depth, q.p, q.depth);
                st.finish(samples, closed);
                bool run_closed = closed;
                for (auto& [run, visible] : detail::visibility_runs(std::move(samples), run_closed)) {
                    if (run.size() < 2) continue;
                    if (visible) {
                        pieces.push_back(stroke.build(std::move(run), run_closed, line.family, false));
                        continue;
                    }
                    if (st.hidden == HiddenLines::none) continue;
                    for (auto& q : run) q.alpha *= st.hidden_alpha;
                    if (st.hidden == HiddenLines::faint) {
                        pieces.push_back(stroke.build(std::move(run), run_closed, line.family, true));
                        continue;
                    }
                    const float w = std::max(run.front().width, 1.5f);
                    for (auto& d : detail::dashes(run, 3.0f * w, 2.0f * w)) {
                        StrokePiece piece = stroke.build(std::move(d), false, line.family, true);
                        piece.cap = Cap::flat;
                        pieces.push_back(std::move(piece));
                    }
                }
            }
        }
        std::stable_sort(pieces.begin(), pieces.end(), [](const StrokePiece& a, const StrokePiece& b) {
            if (a.hidden != b.hidden) return a.hidden;
            const int ra = detail::family_rank(a.family), rb = detail::family_rank(b.family);
            if (ra != rb) return ra < rb;
            return a.family < b.family;
        });
        out.pieces = std::move(pieces);
        return out;
    }
};

/// The triangles of a piece, as the GL renderer draws them: 7 floats a vertex (x, y in pixels, z, and
/// premultiplied r, g, b, a), two triangles a quad and a fan a disc.
inline void append_triangles(const StrokePiece& piece, float z, std::vector<float>& out) {
    const auto vertex = [&](Vec2 p, const StrokePoint& s) {
        const float a = std::clamp(s.alpha, 0.0f, 1.0f);
        out.insert(out.end(), {p.x, p.y, z, s.color.r * a, s.color.g * a, s.color.b * a, a});
    };
    for (const auto& q : quads(piece)) {
        const StrokePoint &a = piece.samples[q.a], &b = piece.samples[q.a + 1];
        vertex(q.corners[0], a), vertex(q.corners[1], b), vertex(q.corners[2], b);
        vertex(q.corners[0], a), vertex(q.corners[2], b), vertex(q.corners[3], a);
    }
    for (const auto& d : discs(piece)) {
        const int k = disc_segments(d.radius);
        const StrokePoint& s = piece.samples[d.sample];
        for (int j = 0; j < k; ++j) {
            const float t0 = 2.0f * std::numbers::pi_v<float> * float(j) / float(k);
            const float t1 = 2.0f * std::numbers::pi_v<float> * float(j + 1) / float(k);
            // Vertices on the circle (the polygon is inscribed); its sagitta is what disc_segments bounds.
            vertex(d.center, s);
            vertex(d.center + d.radius * Vec2(std::cos(t0), std::sin(t0)), s);
            vertex(d.center + d.radius * Vec2(std::cos(t1), std::sin(t1)), s);
        }
    }
}

/// All triangles of a set, each piece at its layer's depth so a later piece never blends twice over an
/// earlier one of the same layer (the depth test rejects equal depths): visible pieces in front of hidden ones.
inline std::vector<float> stroke_triangles(const StrokeSet& set) {
    std::vector<float> out;
    // Drawing order is back to front; the depth test keeps the first fragment, so draw front layers first.
    for (std::size_t k = set.pieces.size(); k-- > 0;) {
        const auto& p = set.pieces[k];
        const float z = (p.hidden ? 0.6f : 0.2f) - 0.1f * float(detail::family_rank(p.family));
        append_triangles(p, z, out);
    }
    return out;
}

}  // namespace zahir::render
