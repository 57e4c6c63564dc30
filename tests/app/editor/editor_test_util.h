// Helpers shared by the editor GUI tests.
#pragma once

#include <QAbstractButton>
#include <QApplication>
#include <QDialog>
#include <QElapsedTimer>
#include <QGraphicsView>
#include <QMouseEvent>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "pyrograph/nodes/graph.h"
#include "pyrograph/nodes/preset.h"
#include "main_window.h"

namespace testutil {

// A main window for a test: no autosave timer and no recovery folder of its own (what
// --screenshot runs with).
inline pyro::editor::MainWindow::Options noAutosave() {
    pyro::editor::MainWindow::Options o;
    o.autosave = false;
    return o;
}

// An order-independent picture of a graph: its canonical text with the wires sorted, so that
// "undo gives back the same graph" does not depend on the order wires are re-attached in.
inline std::string canonical(const pyro::nodes::Graph& g) {
    std::string s;
    for (const auto& n : g.nodes()) {
        pyro::nodes::Graph one;
        one.insertNode(n);
        s += pyro::nodes::graphToString(one);
    }
    std::vector<std::string> wires;
    for (const auto& c : g.connections())
        wires.push_back(c.fromNode + "." + c.fromPort + ">" + c.toNode + "." + c.toPort);
    std::sort(wires.begin(), wires.end());
    for (const auto& w : wires) s += w + "\n";
    return s + "name=" + g.name;
}

// Sends a real left-button drag to a graphics view's viewport: press, several moves, release.
inline void drag(QGraphicsView* view, QPointF fromScene, QPointF toScene, int steps = 6,
                 bool release = true) {
    QWidget* vp = view->viewport();
    const QPoint a = view->mapFromScene(fromScene);
    const QPoint b = view->mapFromScene(toScene);
    auto send = [&](QEvent::Type t, QPoint p, Qt::MouseButtons buttons) {
        QMouseEvent e(t, QPointF(p), vp->mapToGlobal(QPointF(p)), Qt::LeftButton, buttons, Qt::NoModifier);
        QApplication::sendEvent(vp, &e);
    };
    send(QEvent::MouseButtonPress, a, Qt::LeftButton);
    for (int i = 1; i <= steps; ++i) {
        const QPoint p = a + (b - a) * (double(i) / steps);
        send(QEvent::MouseMove, p, Qt::LeftButton);
    }
    if (release) send(QEvent::MouseButtonRelease, b, Qt::NoButton);
}

// Sends a real left-button drag with these modifiers to a widget, in widget pixels.
inline void dragWidget(QWidget* w, QPoint a, QPoint b, Qt::KeyboardModifiers modifiers, int steps = 5) {
    auto send = [&](QEvent::Type t, QPoint p, Qt::MouseButtons buttons) {
        QMouseEvent e(t, QPointF(p), w->mapToGlobal(QPointF(p)), Qt::LeftButton, buttons, modifiers);
        QApplication::sendEvent(w, &e);
    };
    send(QEvent::MouseButtonPress, a, Qt::LeftButton);
    for (int i = 1; i <= steps; ++i) send(QEvent::MouseMove, a + (b - a) * (double(i) / steps), Qt::LeftButton);
    send(QEvent::MouseButtonRelease, b, Qt::NoButton);
}

inline void release(QGraphicsView* view, QPointF atScene) {
    QWidget* vp = view->viewport();
    const QPoint p = view->mapFromScene(atScene);
    QMouseEvent e(QEvent::MouseButtonRelease, QPointF(p), vp->mapToGlobal(QPointF(p)), Qt::LeftButton,
                  Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(vp, &e);
}

// The modal widget on top, if it has this object name (dialogs opened with exec()).
template <class T = QWidget>
T* modal(const char* objectName) {
    QWidget* w = QApplication::activeModalWidget();
    return w && w->objectName() == QLatin1String(objectName) ? qobject_cast<T*>(w) : nullptr;
}

// Clicks a button with a real mouse press and release.
inline void click(QAbstractButton* b) {
    QVERIFY(b);
    QVERIFY2(b->isEnabled(), qPrintable(b->objectName() + " is disabled"));
    QTest::mouseClick(b, Qt::LeftButton);
}

// Drives code that blocks in QDialog::exec() (the editor's dialogs): from the event loop the
// blocked code runs, each step waits until its condition holds, then acts; steps run in order.
// A step that waits longer than the timeout fails the script, which then unwinds by cancelling
// or rejecting whatever modal dialog is up, so the blocked call returns and the test can report.
class ModalScript {
public:
    using Condition = std::function<bool()>;
    using Action = std::function<void()>;

    void step(const QString& what, Condition when, Action act) { steps_.push_back({what, std::move(when), std::move(act)}); }
    void start(int stepTimeoutMs = 60000) {
        timeoutMs_ = stepTimeoutMs;
        clock_.start();
        QObject::connect(&timer_, &QTimer::timeout, [this] { tick(); });
        timer_.start(5);
    }
    void stop() { timer_.stop(); }
    bool finished() const { return next_ == steps_.size() && failure_.isEmpty(); }
    std::size_t stepsDone() const { return next_; }
    QString failure() const {
        if (!failure_.isEmpty()) return failure_;
        if (next_ < steps_.size()) return "never reached: " + steps_[next_].what;
        return {};
    }

private:
    struct Step {
        QString what;
        Condition when;
        Action act;
    };
    void tick() {
        if (!failure_.isEmpty()) {
            unwind();
            return;
        }
        if (next_ >= steps_.size()) {
            timer_.stop();
            return;
        }
        Step& s = steps_[next_];
        if (s.when()) {
            ++next_;  // before acting: the action may block in a nested modal loop of its own
            clock_.restart();
            s.act();
            if (QTest::currentTestFailed() && failure_.isEmpty()) failure_ = "a check failed in: " + s.what;
        } else if (clock_.elapsed() > timeoutMs_) {
            failure_ = QStringLiteral("timed out after %1 ms waiting for: %2").arg(timeoutMs_).arg(s.what);
        }
    }
    static void unwind() {
        if (QWidget* popup = QApplication::activePopupWidget()) {  // a context menu in exec()
            popup->close();
            return;
        }
        QWidget* w = QApplication::activeModalWidget();
        if (!w) return;
        for (QAbstractButton* b : w->findChildren<QAbstractButton*>())
            if (b->objectName().endsWith("Cancel") && b->isEnabled() && b->isVisible()) {
                b->click();
                return;
            }
        if (auto* d = qobject_cast<QDialog*>(w)) d->reject();
    }

    std::vector<Step> steps_;
    std::size_t next_ = 0;
    QTimer timer_;
    QElapsedTimer clock_;
    qint64 timeoutMs_ = 60000;
    QString failure_;
};

}  // namespace testutil
