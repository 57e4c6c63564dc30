#include "timeline.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <algorithm>

#include "simulation_controller.h"
#include "viewport_widget.h"

namespace pyro::editor {

namespace {
QString megabytes(std::size_t bytes) { return QString::number(double(bytes) / (1024.0 * 1024.0), 'f', 0); }
}  // namespace

Timeline::Timeline(app::SimulationController* controller, app::ViewportWidget* viewport, QWidget* parent)
    : QWidget(parent), controller_(controller), viewport_(viewport) {
    setObjectName("timeline");
    slider_ = new QSlider(Qt::Horizontal);
    slider_->setObjectName("timelineSlider");
    slider_->setToolTip(tr("Drag to scrub back through the cached frames; Ctrl+Left and Ctrl+Right step"));
    slider_->setFocusPolicy(Qt::StrongFocus);
    label_ = new QLabel;
    label_->setObjectName("cacheLabel");
    auto* row = new QHBoxLayout(this);
    row->setContentsMargins(6, 2, 6, 2);
    row->addWidget(slider_, 1);
    row->addWidget(label_);
    playback_.setInterval(1000 / 60);
    connect(&playback_, &QTimer::timeout, this, &Timeline::playbackTick);
    connect(slider_, &QSlider::valueChanged, this, [this](int v) {
        // Only the user moves the slider with signals on (updateRange blocks them).
        const bool wasPlaying = playback_.isActive();
        playback_.stop();
        showFrame(std::uint64_t(std::max(v, 0)));
        if (wasPlaying) Q_EMIT playingChanged(controller_->isPlaying());
    });
    connect(controller_, &app::SimulationController::frameReady, this, &Timeline::liveFrameArrived);
    connect(controller_, &app::SimulationController::playingChanged, this,
            [this](bool playing) { Q_EMIT playingChanged(playing || playback_.isActive()); });
    updateRange();
}

void Timeline::setFramePeriodMs(int ms) { playback_.setInterval(std::max(ms, 1)); }

void Timeline::liveFrameArrived(quint64 frame) {
    // The viewport has taken the live frame already (it listens to the same signal, and was
    // connected first).
    auto latest = controller_->latest();
    if (scrubbed_) {
        // Frames the worker published before the pause, or a step that was in flight, arrive
        // after the scrub: signals are queued. Those keep the scrub (the cache grows by the
        // next frame); a new run (reset) or the newest frame published again (a live edit)
        // brings the view back.
        const bool stale = latest == knownLatest_;
        const bool continues = latest && latest->frame == knownLast_ + 1;
        if (stale || continues) {
            knownLatest_ = latest;
            if (latest) knownLast_ = latest->frame;
            if (auto shown = controller_->cache().at(shown_)) viewport_->setSnapshot(std::move(shown));
            updateRange();
            return;
        }
    }
    const bool wasPlaying = playback_.isActive();
    playback_.stop();
    scrubbed_ = false;
    shown_ = frame;
    knownLatest_ = latest;
    knownLast_ = latest ? latest->frame : frame;
    updateRange();
    Q_EMIT frameShown(frame, false);
    if (wasPlaying) Q_EMIT playingChanged(controller_->isPlaying());
}

void Timeline::updateRange() {
    const app::FrameCache::Range r = controller_->cache().range();
    const QSignalBlocker block(slider_);
    if (r.empty) {
        slider_->setRange(0, 0);
        slider_->setEnabled(false);
        label_->setText(tr("no frames cached"));
        return;
    }
    slider_->setEnabled(true);
    slider_->setRange(int(r.first), int(r.last));
    slider_->setValue(int(scrubbed_ ? shown_ : r.last));
    label_->setText(tr("cached %1–%2 · %3 MB").arg(r.first).arg(r.last).arg(megabytes(r.bytes)));
    label_->setToolTip(tr("The preview keeps the frames it has simulated, %1 MB of a %2 MB budget "
                          "(Simulation ▸ Cache Budget…); the oldest go first. A reset starts a new run.")
                           .arg(megabytes(r.bytes), megabytes(controller_->cache().budget())));
}

void Timeline::showFrame(std::uint64_t frame) {
    const app::FrameCache::Range r = controller_->cache().range();
    if (r.empty) return;
    frame = std::clamp(frame, r.first, r.last);
    auto snapshot = controller_->cache().at(frame);
    if (!snapshot) return;
    controller_->pause();
    knownLatest_ = controller_->latest();
    knownLast_ = knownLatest_ ? knownLatest_->frame : r.last;
    viewport_->setSnapshot(std::move(snapshot));
    shown_ = frame;
    scrubbed_ = frame < r.last;  // the newest cached frame is the live one
    updateRange();
    Q_EMIT frameShown(frame, scrubbed_);
}

void Timeline::play() {
    if (isPlaying()) return;
    if (scrubbed_) {
        playback_.start();
        Q_EMIT playingChanged(true);
    } else {
        controller_->play();
    }
}

void Timeline::pause() {
    const bool cachePlaying = playback_.isActive();
    playback_.stop();
    controller_->pause();
    if (cachePlaying) Q_EMIT playingChanged(false);
}

void Timeline::togglePlay() {
    if (isPlaying()) pause();
    else play();
}

bool Timeline::isPlaying() const { return playback_.isActive() || controller_->isPlaying(); }

void Timeline::playbackTick() {
    const app::FrameCache::Range r = controller_->cache().range();
    if (r.empty || !scrubbed_) {
        playback_.stop();
        Q_EMIT playingChanged(controller_->isPlaying());
        return;
    }
    showFrame(shown_ + 1);
    if (!scrubbed_) {
        // The newest cached frame: from here the simulation goes on, live.
        playback_.stop();
        controller_->play();
    }
}

void Timeline::step() {
    if (playback_.isActive()) pause();
    if (scrubbed_) {
        showFrame(shown_ + 1);
        return;
    }
    controller_->stepOnce();
}

void Timeline::stepBack() {
    const app::FrameCache::Range r = controller_->cache().range();
    if (r.empty) return;
    const std::uint64_t from = scrubbed_ ? shown_ : r.last;
    if (from <= r.first) return;
    pause();
    showFrame(from - 1);
}

void Timeline::goLive() {
    pause();
    const app::FrameCache::Range r = controller_->cache().range();
    if (!r.empty) showFrame(r.last);
}

}  // namespace pyro::editor
