// The preview's playback cache: the frames the live simulation has published, kept so that the
// artist can scrub back through them on the timeline and play them again without simulating.
//
// It holds one run of consecutive frames of one simulation, newest last, within a budget of
// bytes; when a frame would pass the budget the oldest go first. A frame that does not follow
// the newest (a reset to frame 0, a new simulation) starts a new run; the newest frame published
// again (after a live parameter change, or with the velocity grid) replaces it, so the frames
// that led up to it stay: they are this run's history.
//
// Thread-safe: the simulation's worker adds frames while the GUI reads them. Snapshots are
// immutable and shared, so a frame on screen stays valid after the cache has dropped it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>

namespace pyro::app {

struct FrameSnapshot;

class FrameCache {
public:
    static constexpr std::size_t kDefaultBudgetBytes = std::size_t(2) << 30;  // 2 GiB

    explicit FrameCache(std::size_t budgetBytes = kDefaultBudgetBytes) : budget_(budgetBytes) {}

    // Adds a published frame (see above for runs and replacement); drops the oldest frames
    // while the cache holds more than its budget, though never the newest.
    void add(std::shared_ptr<const FrameSnapshot> frame);
    void clear();
    // Drops the oldest frames until the cache fits `bytes` (the newest stays).
    void setBudget(std::size_t bytes);
    std::size_t budget() const;

    // The cached frame of that number, or null.
    std::shared_ptr<const FrameSnapshot> at(std::uint64_t frame) const;
    struct Range {
        bool empty = true;
        std::uint64_t first = 0, last = 0;  // frame numbers, inclusive
        std::size_t bytes = 0;
    };
    Range range() const;

    // Memory a snapshot holds: its arrays' elements (what the budget counts).
    static std::size_t bytesOf(const FrameSnapshot& s);

private:
    void evictLocked();

    mutable std::mutex m_;
    std::deque<std::shared_ptr<const FrameSnapshot>> frames_;  // consecutive frame numbers
    std::size_t bytes_ = 0;
    std::size_t budget_;
};

}  // namespace pyro::app
