#pragma once
// NullBackend: a GlBackend with no GL behind it. It hands out fake handles, records every call, and checks use
// (unknown or destroyed handles, draws without a framebuffer) so renderers can be tested without a context.

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <vector>

#include <cstring>

#include "zahir/gl/backend.hpp"
#include "zahir/gl/compute.hpp"

namespace zahir::gl {

class NullBackend {
public:
    /// One recorded call: the operation, the handle it made or used (0 if none), and a detail
    /// (a program's name, a uniform's name, a draw's vertex count).
    struct Call {
        std::string op;
        std::uint32_t id = 0;
        std::string detail;
    };

    explicit NullBackend(int max_samples = 8) {
        caps_.max_samples = max_samples;
        caps_.vendor = "zahir";
        caps_.renderer = "null";
        caps_.version = "4.5 (null)";
        caps_.platform = "null";
    }

    BufferId create_buffer(std::span<const float> data) {
        const auto id = make(ResourceKind::buffer, "create_buffer", std::to_string(data.size()));
        buffer_sizes_[id] = data.size();
        return {id};
    }
    void update_buffer(BufferId b, std::span<const float> data) {
        use(b, "update_buffer");
        if (const auto it = buffer_sizes_.find(b.id); it != buffer_sizes_.end() && it->second != data.size())
            error("update_buffer: " + std::to_string(data.size()) + " floats for a buffer of " +
                  std::to_string(it->second));
        calls_.push_back({"update_buffer", b.id, std::to_string(data.size())});
    }
    VertexArrayId create_vertex_array(const VertexLayout& layout) {
        if (layout.buffer) use(layout.buffer, "create_vertex_array");
        return {make(ResourceKind::vertex_array, "create_vertex_array", std::to_string(layout.attributes.size()))};
    }
    TextureId create_texture(const TextureDesc& d, std::span<const std::uint8_t> data) {
        if (d.width <= 0 || d.height <= 0) error("create_texture: empty size");
        if (d.samples > caps_.max_samples) error("create_texture: more samples than the backend allows");
        if (!data.empty() && data.size() != texture_bytes(d))
            error("create_texture: data size does not match the description");
        if (d.levels > 0 && data.empty()) error("create_texture: levels given without their data");
        const auto id =
            make(ResourceKind::texture, "create_texture",
                 std::to_string(d.width) + "x" + std::to_string(d.height) + " samples=" + std::to_string(d.samples));
        textures_[id] = d;
        return {id};
    }
    FramebufferId create_framebuffer(std::span<const TextureId> colors, TextureId depth) {
        int samples = -1;
        for (auto c : colors) {
            use(c, "create_framebuffer");
            if (textures_.count(c.id)) {
                if (samples >= 0 && textures_[c.id].samples != samples) error("create_framebuffer: mixed samples");
                samples = textures_[c.id].samples;
            }
        }
        if (depth) use(depth, "create_framebuffer");
        return {make(ResourceKind::framebuffer, "create_framebuffer", std::to_string(colors.size()))};
    }
    ProgramId create_program(std::string_view name, std::string_view vertex, std::string_view fragment) {
        if (vertex.find("#version") == std::string_view::npos || fragment.find("#version") == std::string_view::npos)
            throw ShaderError(std::string(name), "link", "no #version line (null backend check)");
        const auto id = make(ResourceKind::program, "create_program", std::string(name));
        program_names_[id] = std::string(name);
        return {id};
    }

    void destroy(BufferId h) { release(h.kind, h.id), buffer_sizes_.erase(h.id), storage_.erase(h.id); }
    void destroy(QueryId h) { release(h.kind, h.id); }

    // ComputeBackend: storage buffers keep their bytes (read_buffer returns what was written); dispatches are
    // recorded, checked (live program and buffers) and compute nothing.
    BufferId create_storage_buffer(std::size_t bytes) {
        const auto id = make(ResourceKind::buffer, "create_storage_buffer", std::to_string(bytes));
        storage_[id].assign(bytes, std::byte{0});
        return {id};
    }
    std::size_t buffer_bytes(BufferId b) const {
        if (const auto it = storage_.find(b.id); it != storage_.end()) return it->second.size();
        if (const auto it = buffer_sizes_.find(b.id); it != buffer_sizes_.end()) return it->second * sizeof(float);
        return 0;
    }
    void write_buffer(BufferId b, std::size_t offset, std::span<const std::byte> data) {
        use(b, "write_buffer");
        calls_.push_back({"write_buffer", b.id, std::to_string(data.size())});
        if (std::byte* at = range("write_buffer", b, offset, data.size()); at && !data.empty())
            std::memcpy(at, data.data(), data.size());
    }
    void read_buffer(BufferId b, std::size_t offset, std::span<std::byte> out) {
        use(b, "read_buffer");
        calls_.push_back({"read_buffer", b.id, std::to_string(out.size())});
        if (const std::byte* at = range("read_buffer", b, offset, out.size()); at && !out.empty())
            std::memcpy(out.data(), at, out.size());
    }
    ProgramId create_compute_program(std::string_view name, std::string_view source) {
        if (source.find("#version") == std::string_view::npos)
            throw ShaderError(std::string(name), "compute", "no #version line (null backend check)");
        const auto id = make(ResourceKind::program, "create_compute_program", std::string(name));
        program_names_[id] = std::string(name);
        return {id};
    }
    void bind_storage_buffer(int binding, BufferId b) {
        use(b, "bind_storage_buffer");
        calls_.push_back({"bind_storage_buffer", b.id, std::to_string(binding)});
    }
    void dispatch(ProgramId p, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
        use(p, "dispatch");
        calls_.push_back({"dispatch", p.id, std::to_string(x) + "x" + std::to_string(y) + "x" + std::to_string(z)});
    }
    void dispatch_indirect(ProgramId p, BufferId args, std::size_t offset) {
        use(p, "dispatch_indirect");
        use(args, "dispatch_indirect");
        range("dispatch_indirect", args, offset, 12);
        calls_.push_back({"dispatch_indirect", p.id, std::to_string(offset)});
    }
    void memory_barrier(Barrier bits) {
        calls_.push_back({"memory_barrier", 0, std::to_string(static_cast<std::uint32_t>(bits))});
    }
    QueryId create_timer() { return {make(ResourceKind::query, "create_timer", {})}; }
    void begin_timer(QueryId q) {
        use(q, "begin_timer");
        if (timing_) error("begin_timer: a timer is already running");
        timing_ = true;
        calls_.push_back({"begin_timer", q.id, {}});
    }
    void end_timer(QueryId q) {
        use(q, "end_timer");
        if (!timing_) error("end_timer: no timer running");
        timing_ = false;
        calls_.push_back({"end_timer", q.id, {}});
    }
    std::uint64_t timer_ns(QueryId q) {
        use(q, "timer_ns");
        return 0;
    }
    void destroy(VertexArrayId h) { release(h.kind, h.id); }
    void destroy(TextureId h) { release(h.kind, h.id), textures_.erase(h.id); }
    void destroy(FramebufferId h) { release(h.kind, h.id); }
    void destroy(ProgramId h) { release(h.kind, h.id); }

    template <class T>
    void set_uniform(ProgramId p, std::string_view name, const T&) {
        use(p, "set_uniform");
        calls_.push_back({"set_uniform", p.id, std::string(name)});
    }

    void bind_framebuffer(FramebufferId fb, int width, int height) {
        if (fb) use(fb, "bind_framebuffer");
        bound_ = fb;
        calls_.push_back({"bind_framebuffer", fb.id, std::to_string(width) + "x" + std::to_string(height)});
    }
    void clear(const ClearValue&) { calls_.push_back({"clear", bound_.id, {}}); }
    void bind_texture(int unit, TextureId t) {
        if (t) use(t, "bind_texture");
        calls_.push_back({"bind_texture", t.id, std::to_string(unit)});
    }
    void draw(ProgramId p, VertexArrayId vao, int first, int count, const DrawState&) {
        use(p, "draw");
        use(vao, "draw");
        if (!bound_) error("draw: no framebuffer bound (Zahir renders offscreen only)");
        if (first < 0 || count <= 0) error("draw: empty range");
        calls_.push_back({"draw", p.id, std::to_string(count)});
        ++draws_;
    }
    void draw_indirect(ProgramId p, VertexArrayId vao, BufferId args, std::size_t offset, const DrawState&) {
        use(p, "draw_indirect");
        use(vao, "draw_indirect");
        use(args, "draw_indirect");
        if (!bound_) error("draw_indirect: no framebuffer bound (Zahir renders offscreen only)");
        range("draw_indirect", args, offset, 16);
        calls_.push_back({"draw_indirect", p.id, std::to_string(offset)});
        ++draws_;
    }
    void resolve(FramebufferId from, FramebufferId to, int, int) {
        use(from, "resolve");
        use(to, "resolve");
        calls_.push_back({"resolve", from.id, std::to_string(to.id)});
    }
    std::vector<std::uint8_t> read_rgba8(FramebufferId fb, int attachment, int width, int height) {
        use(fb, "read_rgba8");
        calls_.push_back({"read_rgba8", fb.id, std::to_string(attachment)});
        return std::vector<std::uint8_t>(std::size_t(width) * height * 4, 0);
    }
    std::vector<float> read_rgba32f(FramebufferId fb, int attachment, int width, int height) {
        use(fb, "read_rgba32f");
        calls_.push_back({"read_rgba32f", fb.id, std::to_string(attachment)});
        return std::vector<float>(std::size_t(width) * height * 4, 0.0f);
    }
    void check_error(std::string_view) {}

    const Capabilities& capabilities() const { return caps_; }
    std::size_t live_resources() const {
        std::size_t n = 0;
        for (const auto& l : live_) n += l.size();
        return n;
    }
    std::size_t live(ResourceKind k) const { return live_[static_cast<int>(k)].size(); }

    // What tests inspect.
    const std::vector<Call>& calls() const { return calls_; }
    /// Misuse seen so far (unknown handles, double destroys, draws with nothing bound), as messages.
    const std::vector<std::string>& errors() const { return errors_; }
    std::size_t count(std::string_view op) const {
        return std::count_if(calls_.begin(), calls_.end(), [&](const Call& c) { return c.op == op; });
    }
    std::size_t draws() const { return draws_; }
    std::vector<std::string> program_names() const {
        std::vector<std::string> out;
        for (const auto& [id, name] : program_names_) out.push_back(name);
        return out;
    }

private:
    std::uint32_t make(ResourceKind k, const char* op, std::string detail) {
        const std::uint32_t id = next_++;
        live_[static_cast<int>(k)].push_back(id);
        calls_.push_back({op, id, std::move(detail)});
        return id;
    }
    void release(ResourceKind k, std::uint32_t id) {
        auto& l = live_[static_cast<int>(k)];
        const auto it = std::find(l.begin(), l.end(), id);
        if (it == l.end()) error("destroy: " + std::string(to_string(k)) + " " + std::to_string(id) + " is not live");
        else l.erase(it);
        calls_.push_back({"destroy_" + std::string(to_string(k)), id, {}});
    }
    template <ResourceKind K>
    void use(Handle<K> h, const char* op) {
        const auto& l = live_[static_cast<int>(K)];
        if (std::find(l.begin(), l.end(), h.id) == l.end())
            error(std::string(op) + ": " + std::string(to_string(K)) + " " + std::to_string(h.id) + " is not live");
    }
    void error(std::string message) { errors_.push_back(std::move(message)); }
    /// Where bytes [offset, offset + bytes) of storage buffer b start, or nullptr (an error recorded) outside it.
    std::byte* range(const char* op, BufferId b, std::size_t offset, std::size_t bytes) {
        const auto it = storage_.find(b.id);
        if (it == storage_.end())
            return error(std::string(op) + ": buffer " + std::to_string(b.id) + " is not a storage buffer"), nullptr;
        if (offset > it->second.size() || bytes > it->second.size() - offset)
            return error(std::string(op) + ": bytes outside a buffer of " + std::to_string(it->second.size())), nullptr;
        return it->second.data() + offset;
    }

    Capabilities caps_;
    std::uint32_t next_ = 1;
    std::array<std::vector<std::uint32_t>, resource_kinds> live_;
    std::map<std::uint32_t, TextureDesc> textures_;
    std::map<std::uint32_t, std::size_t> buffer_sizes_;  // floats
    std::map<std::uint32_t, std::string> program_names_;
    std::map<std::uint32_t, std::vector<std::byte>> storage_;
    bool timing_ = false;
    std::vector<Call> calls_;
    std::vector<std::string> errors_;
    FramebufferId bound_{};
    std::size_t draws_ = 0;
};

template <>
struct BackendTraits<NullBackend> {
    static constexpr std::string_view name = "null";
    static constexpr bool draws_pixels = false;
    static constexpr bool computes = false;
};

static_assert(GlBackend<NullBackend>);
static_assert(ComputeBackend<NullBackend>);

}  // namespace zahir::gl
