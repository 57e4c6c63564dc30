#include "frame_cache.h"

#include "simulation_controller.h"

namespace pyro::app {

namespace {
template <class V>
std::size_t elementBytes(const V& v) {
    return v.size() * sizeof(typename V::value_type);
}
}  // namespace

std::size_t FrameCache::bytesOf(const FrameSnapshot& s) {
    return sizeof(FrameSnapshot) + elementBytes(s.tracerPosition) + elementBytes(s.tracerFuel) +
           elementBytes(s.tracerFlame) + elementBytes(s.tracerSmoke) + elementBytes(s.tracerTemperature) +
           elementBytes(s.tracerVelocity) +
           elementBytes(s.vortonPosition) + elementBytes(s.vortonVorticity) + elementBytes(s.bodies) +
           elementBytes(s.velocity.values()) + elementBytes(s.layers) + elementBytes(s.diagnostics.warnings);
}

void FrameCache::add(std::shared_ptr<const FrameSnapshot> frame) {
    if (!frame) return;
    std::lock_guard lk(m_);
    if (!frames_.empty()) {
        const std::uint64_t newest = frames_.back()->frame;
        if (frame->frame == newest) {
            bytes_ -= bytesOf(*frames_.back());
            frames_.pop_back();
        } else if (frame->frame != newest + 1) {
            frames_.clear();
            bytes_ = 0;
        }
    }
    bytes_ += bytesOf(*frame);
    frames_.push_back(std::move(frame));
    evictLocked();
}

void FrameCache::clear() {
    std::lock_guard lk(m_);
    frames_.clear();
    bytes_ = 0;
}

void FrameCache::setBudget(std::size_t bytes) {
    std::lock_guard lk(m_);
    budget_ = bytes;
    evictLocked();
}

std::size_t FrameCache::budget() const {
    std::lock_guard lk(m_);
    return budget_;
}

void FrameCache::evictLocked() {
    while (frames_.size() > 1 && bytes_ > budget_) {
        bytes_ -= bytesOf(*frames_.front());
        frames_.pop_front();
    }
}

std::shared_ptr<const FrameSnapshot> FrameCache::at(std::uint64_t frame) const {
    std::lock_guard lk(m_);
    if (frames_.empty()) return nullptr;
    const std::uint64_t first = frames_.front()->frame;
    if (frame < first || frame - first >= frames_.size()) return nullptr;
    return frames_[std::size_t(frame - first)];
}

FrameCache::Range FrameCache::range() const {
    std::lock_guard lk(m_);
    Range r;
    r.bytes = bytes_;
    if (frames_.empty()) return r;
    r.empty = false;
    r.first = frames_.front()->frame;
    r.last = frames_.back()->frame;
    return r;
}

}  // namespace pyro::app
