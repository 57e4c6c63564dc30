// The timeline under the viewport: a slider over the frames the preview has cached
// (SimulationController::cache()), so the artist can scrub back through the run, step through
// it frame by frame, and play it again without simulating.
//
// The simulation itself only runs forward. While a cached frame is shown ("scrubbed") the live
// simulation is paused and the viewport draws that frame; Play plays the cache from there at the
// preview's frame rate and, at the newest cached frame, goes on simulating live. Step shows the
// next cached frame (simulating one more at the newest), Step Back the previous one; showing a
// cached frame drops the steps still queued. A frame of a new scene revision (a reset, a live
// edit: FrameSnapshot::sceneRevision) brings the view back to the live frame; frames of the same
// run arriving late, or the newest one re-published with its velocity grid, do not.
#pragma once

#include <QTimer>
#include <QWidget>
#include <cstdint>

class QLabel;
class QSlider;

namespace pyro::app {
class SimulationController;
class ViewportWidget;
}  // namespace pyro::app

namespace pyro::editor {

class Timeline : public QWidget {
    Q_OBJECT
public:
    Timeline(app::SimulationController* controller, app::ViewportWidget* viewport, QWidget* parent = nullptr);

    // Playback: of the cache while a cached frame is shown, of the live simulation otherwise.
    void play();
    void pause();
    void togglePlay();
    bool isPlaying() const;
    void step();
    void stepBack();
    // Shows cached frame `frame` (clamped to the cache), pausing the live simulation.
    void showFrame(std::uint64_t frame);
    // Back to the newest frame, the live one (playback paused).
    void goLive();
    // The cache changed outside the simulation's frames (its budget): the range and, if the
    // shown frame was dropped, the frame follow.
    void cacheChanged();

    bool isScrubbed() const { return scrubbed_; }
    std::uint64_t shownFrame() const { return shown_; }
    // The cache is played at this many milliseconds a frame (the Output node's preview rate).
    void setFramePeriodMs(int ms);
    // Looping: the cache's playback starts again at its first frame after its newest, instead
    // of going on live (to judge a looping effect, or a move, over and over).
    void setLoop(bool loop) { loop_ = loop; }
    bool loop() const { return loop_; }
    QSlider* slider() const { return slider_; }

Q_SIGNALS:
    // The frame on screen changed: its number, and whether it comes from the cache (scrubbed).
    void frameShown(quint64 frame, bool cached);
    void playingChanged(bool playing);

private:
    void liveFrameArrived(quint64 frame);
    // Keeps the shown cached frame on screen; if the cache dropped it, its oldest frame.
    void holdShownFrame();
    void updateRange();
    void playbackTick();

    app::SimulationController* controller_;
    app::ViewportWidget* viewport_;
    QSlider* slider_;
    QLabel* label_;
    QTimer playback_;
    bool scrubbed_ = false;
    bool loop_ = false;
    std::uint64_t shown_ = 0;
    // The scene revision (FrameSnapshot::sceneRevision) of the run the timeline shows.
    std::uint64_t knownRevision_ = 0;
};

}  // namespace pyro::editor
