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
    // Holding the handle holds the frame: the cache's playback stops under the mouse.
    connect(slider_, &QSlider::sliderPressed, this, [this] {
        if (!playback_.isActive()) return;
        playback_.stop();
        Q_EMIT playingChanged(controller_->isPlaying());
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
    const auto latest = controller_->latest();
    const std::uint64_t revision = latest ? latest->sceneRevision : knownRevision_;
    if (scrubbed_ && revision == knownRevision_) {
        // The same scene and run: frames published before the pause (signals are queued), a
        // step that was in flight, or the newest frame again with its velocity grid. The scrub
        // (and the cache's playback) stays; only a reset or an edit, which raise the scene
        // revision, bring the view back.
        holdShownFrame();
        return;
    }
    const bool wasPlaying = playback_.isActive();
    playback_.stop();
    scrubbed_ = false;
    shown_ = frame;
    knownRevision_ = revision;
    updateRange();
    Q_EMIT frameShown(frame, false);
    if (wasPlaying) Q_EMIT playingChanged(controller_->isPlaying());
}

void Timeline::holdShownFrame() {
    const app::FrameCache::Range r = controller_->cache().range();
    auto shown = controller_->cache().at(shown_);
    if (!shown && !r.empty) {
        // The cache dropped the frame on screen (its budget): the oldest frame left takes its place.
        shown_ = r.first;
        shown = controller_->cache().at(shown_);
        scrubbed_ = shown_ < r.last;
        Q_EMIT frameShown(shown_, scrubbed_);
    }
    if (shown && viewport_->snapshot() != shown) viewport_->setSnapshot(std::move(shown));
    updateRange();
}

void Timeline::cacheChanged() {
    if (scrubbed_) holdShownFrame();
    else updateRange();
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
    controller_->cancelQueuedSteps();  // Step pressed ahead must not go on behind the scrub
    if (const auto latest = controller_->latest()) knownRevision_ = latest->sceneRevision;
    viewport_->setSnapshot(std::move(snapshot));
    shown_ = frame;
    // The newest cached frame is the live one, except to a looping playback, which stays on the
    // cache.
    scrubbed_ = frame < r.last || (loop_ && playback_.isActive() && r.first < r.last);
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
    if (loop_) {
        showFrame(shown_ >= r.last ? r.first : shown_ + 1);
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
    const app::FrameCache::Range r = controller_->cache().range();
    if (scrubbed_ && !r.empty && shown_ < r.last) {
        showFrame(shown_ + 1);
        return;
    }
    scrubbed_ = false;  // at the newest frame: the next one is simulated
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
