// Helpers shared by the editor GUI tests.
#pragma once

#include <QApplication>
#include <QGraphicsView>
#include <QMouseEvent>
#include <QTest>
#include <algorithm>
#include <string>
#include <vector>

#include "pyrograph/nodes/graph.h"
#include "pyrograph/nodes/preset.h"

namespace testutil {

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

inline void release(QGraphicsView* view, QPointF atScene) {
    QWidget* vp = view->viewport();
    const QPoint p = view->mapFromScene(atScene);
    QMouseEvent e(QEvent::MouseButtonRelease, QPointF(p), vp->mapToGlobal(QPointF(p)), Qt::LeftButton,
                  Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(vp, &e);
}

}  // namespace testutil
