#pragma once
// GPU time of a stretch of commands, from a GL timer query (the time the GPU spent, not the CPU's).

#include <cstdint>

#include "zahir/gl/compute.hpp"
#include "zahir/gl/resources.hpp"

namespace zahir::gpu {

/// Measures the GPU work submitted between start() and stop(); nanoseconds() waits for it. One timer runs at a
/// time on a backend (GL_TIME_ELAPSED queries do not nest).
template <gl::ComputeBackend B>
class GpuTimer {
public:
    explicit GpuTimer(B& b) : b_(&b), query_(b, b.create_timer()) {}
    void start() { b_->begin_timer(query_.get()); }
    void stop() { b_->end_timer(query_.get()); }
    std::uint64_t nanoseconds() { return b_->timer_ns(query_.get()); }

private:
    B* b_;
    gl::Query<B> query_;
};

}  // namespace zahir::gpu
