#pragma once
// KeyframeSurface: a vertex-animated triangle mesh; at time t it is a Surface like any static one.

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>

#include "zahir/core/concepts.hpp"
#include "zahir/mesh/openmesh_adapter.hpp"
#include "zahir/surface/interpolation.hpp"
#include "zahir/surface/keyframes.hpp"
#include "zahir/surface/normals.hpp"
#include "zahir/surface/surface_base.hpp"

namespace zahir {

/// Normals policy: blend the keyframes' normals with the surface's interpolation, then renormalise; where the
/// blend is (nearly) zero, as between opposite normals, take the nearer key's normal (../shared/algorithms, sec. 5).
struct InterpolatedNormals {
    template <Interpolation I>
    void update(const I& interpolation, const KeySegment& normal_keys, float s, std::span<const Vec3>,
                std::span<const Triangle>, std::span<Vec3> out) const {
        interpolation.interpolate(normal_keys, s, out);
        const Vec3* nearer = s < 0.5f ? normal_keys.from : normal_keys.to;
        for (std::size_t v = 0; v < out.size(); ++v) {
            const float len = glm::length(out[v]);
            out[v] = (len > 1e-6f && std::isfinite(len)) ? out[v] / len : nearer[v];
        }
    }
};

/// Normals policy: recompute from the interpolated positions (exact for the shape shown, costs a pass over faces).
struct RecomputedNormals {
    NormalWeighting weighting = NormalWeighting::max1999;

    template <Interpolation I>
    void update(const I&, const KeySegment&, float, std::span<const Vec3> positions,
                std::span<const Triangle> triangles, std::span<Vec3> out) const {
        compute_vertex_normals(positions, triangles, out, weighting);
    }
};

/// What happens past the end of an animation.
enum class TimeMode {
    loop,   // wraps; the last key blends back into the first; period = frames / fps
    clamp,  // holds the first key before 0 and the last after (frames - 1) / fps
};

/// One connectivity, many keyframes. `set_time(t)` (seconds, in the selected animation) rewrites positions and
/// normals and drops every cached quantity, so curvature, contours and renderers see an ordinary mesh.
/// The interpolation and normals policies are stored with [[no_unique_address]]: empty ones cost nothing.
template <Interpolation Interp = LinearInterpolation, class Normals = InterpolatedNormals>
class KeyframeSurface : public SurfaceBase<KeyframeSurface<Interp, Normals>> {
public:
    explicit KeyframeSurface(KeyframeModel model, Interp interpolation = {}, Normals normals = {})
        : built_(mesh::build_mesh(model.connectivity)),
          materials_(std::move(model.connectivity.materials)),
          frames_(std::move(model.frames)),
          animations_(std::move(model.animations)),
          fps_(model.fps),
          interpolation_(interpolation),
          normals_policy_(normals) {
        if (frames_.empty()) throw std::invalid_argument("KeyframeSurface: no keyframes");
        if (!(fps_ > 0.0) || !std::isfinite(fps_)) throw std::invalid_argument("KeyframeSurface: fps must be > 0");
        if (materials_.empty()) materials_.emplace_back();
        const std::size_t nv = built_.positions.size();
        for (auto& f : frames_) {
            if (f.positions.size() != nv)
                throw std::invalid_argument("KeyframeSurface: keyframe '" + f.name + "' has " +
                                            std::to_string(f.positions.size()) + " positions for " +
                                            std::to_string(nv) + " vertices");
            if (f.normals.empty()) {
                f.normals.resize(nv);
                compute_vertex_normals(f.positions, built_.triangles, f.normals);
            } else if (f.normals.size() != nv) {
                throw std::invalid_argument("KeyframeSurface: keyframe '" + f.name + "' has " +
                                            std::to_string(f.normals.size()) + " normals for " + std::to_string(nv) +
                                            " vertices");
            }
        }
        for (const auto& a : animations_)
            if (a.frame_count == 0 || a.first_frame + std::size_t{a.frame_count} > frames_.size() || !(a.fps > 0.0))
                throw std::invalid_argument("KeyframeSurface: animation '" + a.name + "' is out of range");
        neighbors_ = built_.neighbors;
        normals_.resize(nv);
        select_all_frames();
    }

    // The Surface concept, at the current time.
    std::span<const Vec3> positions() const { return built_.positions; }
    std::span<const Vec3> normals() const { return normals_; }
    std::span<const Triangle> triangles() const { return built_.triangles; }
    // TopologicalSurface: connectivity never changes with time.
    std::span<const FaceNeighbors> face_neighbors() const { return neighbors_; }
    // MaterialSurface, TexturedSurface.
    std::span<const Material> materials() const { return materials_; }
    std::span<const Index> face_materials() const { return built_.face_material; }
    bool has_uvs() const { return !built_.corner_uvs.empty(); }
    std::span<const Vec2> corner_uvs() const { return built_.corner_uvs; }

    std::span<const Keyframe> keyframes() const { return frames_; }
    std::span<const Animation> animations() const { return animations_; }
    const mesh::BuildReport& build_report() const { return built_.report; }
    const Interp& interpolation() const { return interpolation_; }

    /// The selected animation: one of animations(), or every keyframe at the model's rate.
    const Animation& animation() const { return active_; }

    /// Plays the named animation from t = 0; throws std::out_of_range naming the ones there are.
    void select_animation(std::string_view name) {
        for (const auto& a : animations_)
            if (a.name == name) {
                active_ = a;
                evaluate_at(0.0, true);
                return;
            }
        std::string known;
        for (const auto& a : animations_) known += (known.empty() ? "" : ", ") + a.name;
        throw std::out_of_range("no animation '" + std::string(name) +
                                "' (there are: " + (known.empty() ? std::string("none") : known) + ")");
    }

    /// Plays the whole keyframe sequence, as one animation, from t = 0.
    void select_all_frames() {
        active_ = {"all frames", 0, static_cast<Index>(frames_.size()), fps_};
        evaluate_at(0.0, true);
    }

    TimeMode time_mode() const { return mode_; }
    void set_time_mode(TimeMode mode) {
        mode_ = mode;
        evaluate_at(time_, true);
    }

    /// Length of the selected animation in seconds: frames / fps when looping, (frames - 1) / fps when clamped.
    double duration() const {
        const double n = active_.frame_count;
        return (mode_ == TimeMode::loop ? n : n - 1.0) / active_.fps;
    }

    // AnimatedSurface.
    double time() const { return time_; }
    void set_time(double t) {
        if (!std::isfinite(t)) throw std::invalid_argument("KeyframeSurface::set_time: time is not finite");
        evaluate_at(t, false);
    }

    /// Shows keyframe `k` of the selected animation exactly (time k / fps).
    void set_frame(Index k) {
        if (k >= active_.frame_count)
            throw std::out_of_range("frame " + std::to_string(k) + " is beyond the " +
                                    std::to_string(active_.frame_count) + " frames of '" + active_.name + "'");
        evaluate_at(static_cast<double>(k) / active_.fps, true);
    }

    /// The keys around time t and the fraction between them, within the selected animation.
    struct Sample {
        Index from, to;                      // keyframe indices (into keyframes())
        std::optional<Index> before, after;  // neighbours, absent at a clamped end
        float s;                             // in [0, 1)
    };
    Sample sample(double t) const {
        const Index n = active_.frame_count, first = active_.first_frame;
        double f = t * active_.fps;
        // Times computed as k / fps land within rounding of key k: snap, so a keyframe's time gives that key.
        if (std::abs(f - std::round(f)) < 1e-9 * std::max(1.0, std::abs(f))) f = std::round(f);
        if (n == 1) return {first, first, std::nullopt, std::nullopt, 0.0f};
        if (mode_ == TimeMode::loop) {
            f = std::fmod(f, static_cast<double>(n));
            if (f < 0.0) f += n;
            Index k = static_cast<Index>(std::floor(f));
            if (k >= n) k = n - 1;  // fmod rounding
            const float s = static_cast<float>(f - k);
            return {first + k, first + (k + 1) % n, first + (k + n - 1) % n, first + (k + 2) % n, s};
        }
        f = std::clamp(f, 0.0, static_cast<double>(n - 1));
        const Index k = std::min(static_cast<Index>(std::floor(f)), n - 2);
        const float s = static_cast<float>(f - k);
        Sample out{first + k, first + k + 1, std::nullopt, std::nullopt, s};
        if (k > 0) out.before = first + k - 1;
        if (k + 2 < n) out.after = first + k + 2;
        return out;
    }

private:
    KeySegment segment(const Sample& q, bool normals) const {
        const auto data = [&](Index f) { return normals ? frames_[f].normals.data() : frames_[f].positions.data(); };
        KeySegment k;
        k.from = data(q.from);
        k.to = data(q.to);
        k.before = q.before ? data(*q.before) : nullptr;
        k.after = q.after ? data(*q.after) : nullptr;
        k.size = built_.positions.size();
        return k;
    }

    void evaluate_at(double t, bool force) {
        if (!force && t == time_) return;
        time_ = t;
        const Sample q = sample(t);
        if (q.s == 0.0f) {
            const auto& key = frames_[q.from];
            std::copy(key.positions.begin(), key.positions.end(), built_.positions.begin());
        } else {
            interpolation_.interpolate(segment(q, false), q.s, built_.positions);
        }
        if (q.s == 0.0f && std::is_same_v<Normals, InterpolatedNormals>) {
            const auto& key = frames_[q.from];
            std::copy(key.normals.begin(), key.normals.end(), normals_.begin());
        } else {
            normals_policy_.update(interpolation_, segment(q, true), q.s, built_.positions, built_.triangles, normals_);
        }
        this->invalidate_geometry();
    }

    mesh::BuiltMesh built_;  // its positions are the current ones; its OpenMesh points stay at the first key
    std::vector<Material> materials_;
    std::vector<Keyframe> frames_;
    std::vector<Animation> animations_;
    double fps_;
    [[no_unique_address]] Interp interpolation_;
    [[no_unique_address]] Normals normals_policy_;
    std::vector<FaceNeighbors> neighbors_;
    std::vector<Vec3> normals_;
    Animation active_;
    TimeMode mode_ = TimeMode::loop;
    double time_ = 0.0;
};

static_assert(Surface<KeyframeSurface<>>);
static_assert(TopologicalSurface<KeyframeSurface<>>);
static_assert(MaterialSurface<KeyframeSurface<>>);
static_assert(TexturedSurface<KeyframeSurface<>>);
static_assert(AnimatedSurface<KeyframeSurface<>>);
static_assert(AnimatedSurface<KeyframeSurface<CatmullRomInterpolation, RecomputedNormals>>);

}  // namespace zahir
