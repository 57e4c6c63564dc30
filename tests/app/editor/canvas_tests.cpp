// GUI tests of the node canvas and inspector, driving real widgets under offscreen Qt.
#include <QApplication>
#include <functional>
#include <limits>
#include <map>
#include <QClipboard>
#include <QComboBox>
#include <QContextMenuEvent>
#include <QMenu>
#include <QPushButton>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <QSettings>
#include <QToolButton>
#include <QTreeWidget>

#include "add_node_popup.h"
#include "document.h"
#include "editor_test_util.h"
#include "inspector.h"
#include "node_canvas.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/declaration.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"

using namespace pyro;
using namespace pyro::editor;

class CanvasTests : public QObject {
    Q_OBJECT
private:
    std::unique_ptr<Document> doc;
    std::unique_ptr<NodeCanvasView> view;

    PortItem* port(const QString& node, const std::string& portId, bool output) {
        NodeItem* n = view->nodeScene()->nodeItem(node.toStdString());
        return n ? n->port(portId, output) : nullptr;
    }
    bool hasWire(const nodes::Connection& c) const {
        const auto& all = doc->graph().connections();
        return std::find(all.begin(), all.end(), c) != all.end();
    }

private Q_SLOTS:
    void init() {
        doc = std::make_unique<Document>();
        view = std::make_unique<NodeCanvasView>(doc.get());
        view->resize(1200, 800);
        view->show();
        QVERIFY(QTest::qWaitForWindowExposed(view.get()));
        view->resetTransform();
        view->centerOn(QPointF(300, 100));
        view->setFocus();
    }
    void cleanup() {
        view.reset();
        doc.reset();
    }

    void aNodeIsAddedFromTheMenu() {
        QTest::keyClick(view.get(), Qt::Key_Tab);
        AddNodePopup* popup = view->addNodePopup();
        QVERIFY(popup->isVisible());
        // Every declared type is offered before filtering.
        QCOMPARE(popup->visibleTypes().size(), qsizetype(nodes::nodeTypes().size()));
        QTest::keyClicks(popup->searchField(), "emitter");
        QVERIFY(popup->visibleTypes().contains("emitter"));
        QVERIFY(!popup->visibleTypes().contains("solver"));
        QTest::keyClick(popup->searchField(), Qt::Key_Return);
        QVERIFY(!popup->isVisible());
        QCOMPARE(doc->graph().nodes().size(), std::size_t(1));
        QCOMPARE(doc->graph().nodes().front().type, std::string("emitter"));
        // The canvas shows it, selected, and the add is one undo step.
        NodeItem* item = view->nodeScene()->nodeItem(doc->graph().nodes().front().id);
        QVERIFY(item);
        QVERIFY(item->isSelected());
        QCOMPARE(doc->undoStack()->count(), 1);
        doc->undoStack()->undo();
        QVERIFY(doc->graph().nodes().empty());
        QVERIFY(view->nodeScene()->items().isEmpty());
    }

    void twoCompatiblePortsConnect() {
        const QString e = doc->addNode("emitter", {0, 0});
        const QString s = doc->addNode("solver", {400, 0});
        PortItem* from = port(e, "source", true);
        PortItem* to = port(s, "sources", false);
        PortItem* bodies = port(s, "bodies", false);
        QVERIFY(from && to && bodies);
        // Mid-drag: the compatible input lights up, an input of another type is dimmed.
        testutil::drag(view.get(), from->anchor(), to->anchor() + QPointF(0, 40), 6, false);
        QVERIFY(view->nodeScene()->isDraggingWire());
        QCOMPARE(to->feedback(), PortItem::Feedback::Compatible);
        QCOMPARE(bodies->feedback(), PortItem::Feedback::Incompatible);
        testutil::release(view.get(), to->anchor());
        QVERIFY(!view->nodeScene()->isDraggingWire());
        const nodes::Connection c{e.toStdString(), "source", s.toStdString(), "sources"};
        QVERIFY(hasWire(c));
        QVERIFY(view->nodeScene()->wireItem(c));
        QCOMPARE(to->feedback(), PortItem::Feedback::None);
    }

    void anInvalidConnectionIsRefused() {
        const QString e = doc->addNode("emitter", {0, 0});
        const QString s = doc->addNode("solver", {400, 0});
        const int before = doc->undoStack()->count();
        PortItem* from = port(e, "source", true);
        PortItem* bodies = port(s, "bodies", false);
        testutil::drag(view.get(), from->anchor(), bodies->anchor());
        QVERIFY(doc->graph().connections().empty());
        QCOMPARE(doc->undoStack()->count(), before);
        // The refusal says why, in the graph's own words.
        const nodes::ConnectCheck check =
            doc->graph().canConnect({e.toStdString(), "source", s.toStdString(), "bodies"});
        QVERIFY(!check.ok);
        QCOMPARE(view->nodeScene()->lastRefusal(), QString::fromStdString(check.reason));
        QVERIFY(!view->nodeScene()->lastRefusal().isEmpty());
        // Output to output is refused too.
        const QString s2 = doc->addNode("emitter", {0, 300});
        testutil::drag(view.get(), from->anchor(), port(s2, "source", true)->anchor());
        QVERIFY(doc->graph().connections().empty());
        QVERIFY(view->nodeScene()->lastRefusal().contains("output"));
    }

    void aWireDroppedOnEmptyCanvasOffersOnlyCompatibleNodes() {
        const QString e = doc->addNode("emitter", {0, 0});
        PortItem* from = port(e, "source", true);
        testutil::drag(view.get(), from->anchor(), from->anchor() + QPointF(300, 150));
        AddNodePopup* popup = view->addNodePopup();
        QVERIFY(popup->isVisible());
        const QStringList types = popup->visibleTypes();
        QVERIFY(types.contains("solver"));
        QVERIFY(!types.contains("emitter"));  // no Source input
        QTest::keyClicks(popup->searchField(), "solver");
        QTest::keyClick(popup->searchField(), Qt::Key_Return);
        QCOMPARE(doc->graph().nodes().size(), std::size_t(2));
        const std::string solver = doc->graph().nodes().back().id;
        QVERIFY(hasWire({e.toStdString(), "source", solver, "sources"}));
        // Adding and connecting was a single undo step.
        doc->undoStack()->undo();
        QCOMPARE(doc->graph().nodes().size(), std::size_t(1));
        QVERIFY(doc->graph().connections().empty());
    }

    void undoAndRedoOfEachKindOfEdit() {
        QUndoStack* u = doc->undoStack();
        auto check = [&](const char* what, const std::function<void()>& edit, int expectedSteps = 1) {
            const std::string before = testutil::canonical(doc->graph());
            const int count = u->count();
            edit();
            const std::string after = testutil::canonical(doc->graph());
            QVERIFY2(after != before, what);
            QVERIFY2(u->count() == count + expectedSteps, what);
            for (int i = 0; i < expectedSteps; ++i) u->undo();
            QVERIFY2(testutil::canonical(doc->graph()) == before, what);
            for (int i = 0; i < expectedSteps; ++i) u->redo();
            QVERIFY2(testutil::canonical(doc->graph()) == after, what);
        };
        QString e, s, o;
        check("add", [&] { e = doc->addNode("emitter", {0, 0}); });
        check("add solver", [&] { s = doc->addNode("solver", {400, 0}); });
        check("add output", [&] { o = doc->addNode("output", {800, 0}); });
        const nodes::Connection es{e.toStdString(), "source", s.toStdString(), "sources"};
        check("connect", [&] { testutil::drag(view.get(), port(e, "source", true)->anchor(), port(s, "sources", false)->anchor()); });
        QVERIFY(hasWire(es));
        check("connect 2", [&] { QVERIFY(doc->connectPorts({s.toStdString(), "simulation", o.toStdString(), "simulation"})); });
        // Disconnect: select the wire on the canvas and delete it.
        check("disconnect", [&] {
            view->nodeScene()->clearSelection();
            view->nodeScene()->wireItem(es)->setSelected(true);
            QTest::keyClick(view.get(), Qt::Key_Delete);
        });
        QVERIFY(!hasWire(es));
        check("disconnect via API", [&] { QVERIFY(doc->disconnectPorts({s.toStdString(), "simulation", o.toStdString(), "simulation"})); });
        // A drag of a node through many mouse moves is one undo step.
        check("move merged", [&] {
            NodeItem* item = view->nodeScene()->nodeItem(e.toStdString());
            const QPointF grip = item->scenePos() + QPointF(60, 10);  // header
            testutil::drag(view.get(), grip, grip + QPointF(-120, 90), 10);
        });
        QCOMPARE(doc->graph().findNode(e.toStdString())->meta.x, -120.0);
        QCOMPARE(doc->graph().findNode(e.toStdString())->meta.y, 90.0);
        // A slider drag in the inspector is one undo step.
        Inspector insp(doc.get());
        insp.show();
        insp.setNode(e);
        auto* slider = insp.findChild<QSlider*>("slider_temperature");
        QVERIFY(slider);
        check("param edit merged", [&] {
            slider->setSliderDown(true);
            for (int v : {100, 300, 600, 900}) slider->setValue(v);
            slider->setSliderDown(false);
        });
        const auto* decl = nodes::findNodeType("emitter")->param("temperature");
        QVERIFY(std::abs(doc->graph().findNode(e.toStdString())->getFloat("temperature") -
                         Inspector::valueFromSlider(*decl, 900)) < 1e-9);
        check("param via spin box", [&] {
            insp.findChild<QDoubleSpinBox*>("param_temperature")->setValue(1234.5);
        });
        check("mute", [&] {
            view->nodeScene()->selectNodes({e});
            QTest::keyClick(view.get(), Qt::Key_M);
        });
        QVERIFY(doc->graph().findNode(e.toStdString())->muted);
        check("remove", [&] {
            view->nodeScene()->selectNodes({s});
            QTest::keyClick(view.get(), Qt::Key_Delete);
        });
        QVERIFY(!doc->graph().findNode(s.toStdString()));
        check("paste", [&] {
            view->nodeScene()->selectNodes({e, o});
            view->copySelection();
            view->pasteClipboard();
        });
        QCOMPARE(doc->graph().nodes().size(), std::size_t(4));
        check("duplicate", [&] {
            view->nodeScene()->selectNodes({e});
            view->duplicateSelection();
        });
        check("rename graph", [&] { doc->renameGraph("my fire"); });
        QCOMPARE(doc->graph().name, std::string("my fire"));
        check("rename node", [&] {
            Inspector ins(doc.get());
            ins.setNode(e);
            auto* name = ins.findChild<QLineEdit*>("nodeName");
            QVERIFY(name);
            name->setText("logs");
            Q_EMIT name->editingFinished();
        });
        QVERIFY(doc->graph().findNode("logs"));
        QVERIFY(!doc->graph().findNode(e.toStdString()));
        QVERIFY(view->nodeScene()->nodeItem("logs"));
        QString reason;
        QVERIFY(!doc->renameNode("logs", QString::fromStdString(doc->graph().nodes().back().id), &reason));
        QVERIFY(reason.contains("taken"));
    }

    // Law: for every command that takes wires away or puts them in, undo gives back the graph
    // byte for byte (graphToString: node and wire order included; Output's layers input is
    // drawn in wire order) and redo the after-state; each execution validates once (one
    // issuesChanged); and the canvas keeps an item per node and wire, with the right badges.
    void undoPutsEveryWireBackAtItsIndex() {
        QUndoStack* u = doc->undoStack();
        const QString e = doc->addNode("emitter", {0, 0});
        const QString s = doc->addNode("solver", {300, 0});
        const QString o = doc->addNode("output", {600, 0});
        QStringList l;
        for (int i = 0; i < 3; ++i) l << doc->addNode("render_layer", {300, 200.0 + 150 * i});
        auto wire = [](const QString& a, const char* ap, const QString& b, const char* bp) {
            return nodes::Connection{a.toStdString(), ap, b.toStdString(), bp};
        };
        const QString c = doc->addNode("combustion", {0, 200});
        QVERIFY(doc->connectPorts(wire(e, "source", s, "sources")));
        QVERIFY(doc->connectPorts(wire(c, "physics", s, "physics")));
        QVERIFY(doc->connectPorts(wire(s, "simulation", o, "simulation")));
        for (const QString& layer : l) QVERIFY(doc->connectPorts(wire(layer, "layer", o, "layers")));
        doc->setParam(l[0], "species", nodes::ParamValue(std::string("flame")));
        doc->setParam(l[1], "species", nodes::ParamValue(std::string("smoke")));
        // Wires: e->s, c->s, s->o.simulation, l1, l2, l3 -> o.layers.
        auto text = [&] { return nodes::graphToString(doc->graph()); };
        auto canvasMatches = [&] {
            if (view->nodeScene()->wireItems().size() != doc->graph().connections().size()) return false;
            for (const auto& c : doc->graph().connections())
                if (!view->nodeScene()->wireItem(c)) return false;
            for (const auto& n : doc->graph().nodes()) {
                NodeItem* item = view->nodeScene()->nodeItem(n.id);
                if (!item || item->hasErrorBadge() != !doc->issuesFor(n.id).empty()) return false;
            }
            return true;
        };
        // After a failure the rest is skipped (a QVERIFY in a lambda only leaves the lambda).
        auto once = [&](const char* what, const std::function<void()>& step) {
            if (QTest::currentTestFailed()) return;
            QSignalSpy issues(doc.get(), &Document::issuesChanged);
            step();
            QVERIFY2(issues.count() == 1, what);
            QVERIFY2(canvasMatches(), what);
        };
        auto check = [&](const char* what, const std::function<void()>& edit) {
            if (QTest::currentTestFailed()) return;
            const std::string before = text();
            const int index = u->index();
            once(what, edit);
            QVERIFY2(u->index() == index + 1, what);  // one undo step
            const std::string after = text();
            QVERIFY2(after != before, what);
            once(what, [&] { u->undo(); });
            QVERIFY2(text() == before, qPrintable(QStringLiteral("undo of '%1' changed the graph").arg(what)));
            once(what, [&] { u->redo(); });
            QVERIFY2(text() == after, qPrintable(QStringLiteral("redo of '%1' is not the edit").arg(what)));
            once(what, [&] { u->undo(); });
            QVERIFY2(text() == before, what);
        };
        const auto layerOrder = [&] {
            std::vector<std::string> names;
            const auto r = nodes::compile(doc->graph());
            if (r.scene)
                for (const auto& layer : r.scene->layers) names.push_back(layer.name);
            return names;
        };
        const auto drawOrder = layerOrder();
        QCOMPARE(drawOrder.size(), std::size_t(3));
        check("delete the middle layer", [&] { doc->removeNodes({l[1]}); });
        QCOMPARE(layerOrder(), drawOrder);
        const QString s2 = doc->addNode("solver", {300, -300});
        check("delete the middle layer's wire", [&] { QVERIFY(doc->disconnectPorts(wire(l[1], "layer", o, "layers"))); });
        check("rename the middle layer", [&] { QVERIFY(doc->renameNode(l[1], "middle")); });
        check("rename the solver (wires 0, 1 and 2)", [&] { QVERIFY(doc->renameNode(s, "main_solver")); });
        check("replace the simulation wire", [&] { QVERIFY(doc->connectPorts(wire(s2, "simulation", o, "simulation"))); });
        check("add a solver onto the simulation input", [&] {
            QVERIFY(!doc->addNodeConnected("solver", {0, -600}, o.toStdString(), "simulation", false).isEmpty());
        });
        check("delete nodes and a wire together", [&] {
            doc->removeItems({l[0], s}, {wire(l[2], "layer", o, "layers")});
        });
        check("delete every node", [&] { doc->removeNodes({o, l[2], e, l[1], s2, c, s, l[0]}); });
        check("duplicate nodes with a wire", [&] { QVERIFY(!doc->duplicate({e, s, l[0]}).isEmpty()); });
        if (QTest::currentTestFailed()) return;
        doc->removeNodes({s2});
        QCOMPARE(layerOrder(), drawOrder);
    }

    // NaN and Inf cannot be saved (JSON null, the file would not open again): the Document
    // refuses them with a reason, without an undo step, leaving the graph as it was.
    void aNonFiniteParameterIsRefusedWithAReason() {
        const QString e = doc->addNode("emitter", {0, 0});
        const QString l = doc->addNode("render_layer", {0, 300});
        const std::string before = nodes::graphToString(doc->graph());
        const int steps = doc->undoStack()->count();
        const float inf = std::numeric_limits<float>::infinity();
        const std::pair<QString, std::pair<QString, nodes::ParamValue>> refused[] = {
            {e, {"temperature", nodes::ParamValue(std::numeric_limits<double>::quiet_NaN())}},
            {e, {"temperature", nodes::ParamValue(-std::numeric_limits<double>::infinity())}},
            {e, {"velocity", nodes::ParamValue(pyro::Vec3{0, inf, 0})}},
            {l, {"color", nodes::ParamValue(nodes::Color{inf, 0, 0})}},
        };
        for (const auto& [node, pv] : refused) {
            QString reason;
            QVERIFY(!doc->setParam(node, pv.first, pv.second, 0, &reason));
            QVERIFY2(reason.contains("not finite") && reason.contains(pv.first), qPrintable(reason));
        }
        QString reason;
        QVERIFY(!doc->setParam(e, "temperature", nodes::ParamValue(std::string("hot")), 0, &reason));
        QVERIFY2(reason.contains("expected a float"), qPrintable(reason));
        QCOMPARE(doc->undoStack()->count(), steps);
        QCOMPARE(nodes::graphToString(doc->graph()), before);
        QVERIFY(doc->setParam(e, "temperature", nodes::ParamValue(900.0)));
        QCOMPARE(doc->undoStack()->count(), steps + 1);
    }

    void aPasteKeepsTheWiresBetweenCopiedNodes() {
        const QString e = doc->addNode("emitter", {0, 0});
        const QString s = doc->addNode("solver", {400, 0});
        QVERIFY(doc->connectPorts({e.toStdString(), "source", s.toStdString(), "sources"}));
        doc->setParam(e, "temperature", nodes::ParamValue(777.0));
        view->nodeScene()->selectNodes({e, s});
        view->copySelection();
        view->pasteClipboard();
        QCOMPARE(doc->graph().nodes().size(), std::size_t(4));
        QCOMPARE(doc->graph().connections().size(), std::size_t(2));
        const QStringList pasted = view->nodeScene()->selectedNodeIds();
        QCOMPARE(pasted.size(), 2);
        QVERIFY(!pasted.contains(e) && !pasted.contains(s));
        const nodes::Node* pe = doc->graph().findNode(pasted.front().toStdString());
        QCOMPARE(pe->getFloat("temperature"), 777.0);
    }

    // The clipboard holds anyone's text: 100,000 nested arrays are refused (a plain parse of
    // them overflowed the stack) and the graph is left as it was.
    void pastingDeeplyNestedTextIsRefusedAndKeepsTheGraph() {
        const QString e = doc->addNode("emitter", {0, 0});
        const std::size_t before = doc->graph().nodes().size();
        const QString deep = QStringLiteral(R"({"format": "pyrograph-clipboard", "nodes": )") +
                             QString(100000, '[') + QString(100000, ']') + "}";
        QString error;
        QVERIFY(doc->paste(deep, {10, 10}, &error).isEmpty());
        QVERIFY2(!error.isEmpty(), "no message for the refused paste");
        QCOMPARE(doc->graph().nodes().size(), before);
        QVERIFY(doc->graph().findNode(e.toStdString()));
    }

    void theInspectorShowsTheDeclaredRangeAndUnit() {
        const QString e = doc->addNode("emitter", {0, 0});
        Inspector insp(doc.get());
        insp.show();
        insp.setNode(e);
        const nodes::ParamDecl* d = nodes::findNodeType("emitter")->param("temperature");
        QVERIFY(d);
        auto* spin = insp.findChild<QDoubleSpinBox*>("param_temperature");
        QVERIFY(spin);
        QCOMPARE(spin->minimum(), d->min);
        QCOMPARE(spin->maximum(), d->max);
        QVERIFY(spin->suffix().contains(QString::fromStdString(d->unit)));
        QCOMPARE(spin->value(), std::get<double>(d->defaultValue));
        QVERIFY(spin->toolTip().contains(QString::number(d->max, 'g', 12)));
        // The slider spans the soft range: its ends set exactly softMin and softMax.
        auto* slider = insp.findChild<QSlider*>("slider_temperature");
        slider->setValue(slider->maximum());
        QCOMPARE(doc->graph().findNode(e.toStdString())->getFloat("temperature"), d->softMax);
        slider->setValue(slider->minimum());
        QCOMPARE(doc->graph().findNode(e.toStdString())->getFloat("temperature"), d->softMin);
        QCOMPARE(spin->value(), d->softMin);  // the spin box follows the model
        // The row label names the unit.
        bool labelled = false;
        for (auto* l : insp.findChildren<QLabel*>())
            labelled = labelled || l->text() == QStringLiteral("%1 (%2)").arg(QString::fromStdString(d->label),
                                                                           QString::fromStdString(d->unit));
        QVERIFY(labelled);
        // An undo elsewhere updates the inspector.
        doc->undoStack()->undo();
        QCOMPARE(spin->value(), d->softMax);
    }

    // A valid but tiny component of a vector (a light direction of (-1e-9, 0.8, 0.3)) is shown as
    // that number, not as 0.0000; ordinary components keep their decimals.
    void aTinyVectorComponentShowsAsANumberNotAsZero() {
        const QString o = doc->addNode("output", {0, 0});
        QVERIFY(doc->setParam(o, "key_light_direction", nodes::ParamValue(pyro::Vec3{-1e-9f, 0.8f, 0.3f})));
        Inspector insp(doc.get());
        insp.show();
        insp.setNode(o);
        auto* x = insp.widget()->findChild<QDoubleSpinBox*>("param_key_light_direction_0");
        auto* y = insp.widget()->findChild<QDoubleSpinBox*>("param_key_light_direction_1");
        QVERIFY(x && y);
        QVERIFY2(x->text().contains("e-09"), qPrintable(x->text()));
        QCOMPARE(x->value(), double(-1e-9f));  // not rounded away
        QCOMPARE(y->text(), QStringLiteral("y 0.8000"));
    }

    // A parameter that differs from its declared default has a bold label that names the
    // default; right-clicking it offers Reset to Default, which sets that one parameter back as one
    // undo step. Reset All sets every parameter back as one undo step, and is disabled when there
    // is nothing to reset. Undo gives the edited values back.
    void anEditedParameterIsMarkedAndResetsToItsDefaultAsOneUndoStep() {
        const QString e = doc->addNode("emitter", {0, 0});
        const nodes::ParamDecl* temperature = nodes::findNodeType("emitter")->param("temperature");
        QVERIFY(temperature);
        Inspector insp(doc.get());
        insp.resize(420, 1400);
        insp.show();
        insp.setNode(e);
        QApplication::processEvents();
        auto label = [&](const char* id) { return insp.widget()->findChild<QLabel*>(QStringLiteral("paramLabel_") + id); };
        auto* all = insp.widget()->findChild<QPushButton*>("resetAllParams");
        QVERIFY(label("temperature") && label("jitter") && all);
        QVERIFY(!label("temperature")->font().bold());
        QVERIFY(!all->isEnabled());

        const double defaultTemperature = std::get<double>(temperature->defaultValue);
        QVERIFY(doc->setParam(e, "temperature", nodes::ParamValue(defaultTemperature + 250.0)));
        QVERIFY(doc->setParam(e, "jitter", nodes::ParamValue(0.77)));
        QVERIFY(doc->setParam(e, "center", nodes::ParamValue(pyro::Vec3{0.5f, 0.25f, -1.0f})));
        const std::string edited = nodes::graphToString(doc->graph());
        QVERIFY(label("temperature")->font().bold() && label("jitter")->font().bold() && label("center")->font().bold());
        QVERIFY(!label("fuel")->font().bold());
        const QString defaultText = QString::number(defaultTemperature, 'g', 6) + " K";
        QVERIFY2(label("temperature")->toolTip().contains("Changed from its default, " + defaultText),
                 qPrintable(label("temperature")->toolTip()));
        QVERIFY(all->isEnabled());

        // Right-click the label: the menu names the default, and choosing it resets that one.
        const int before = doc->undoStack()->count();
        testutil::ModalScript script;
        QString offered;
        script.step("the parameter's menu", [] { return qobject_cast<QMenu*>(QApplication::activePopupWidget()) != nullptr; },
                    [&] {
                        auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
                        QAction* reset = menu->findChild<QAction*>("resetParam");
                        QVERIFY(reset && reset->isEnabled());
                        offered = reset->text();
                        menu->setActiveAction(reset);
                        QTest::keyClick(menu, Qt::Key_Return);
                    });
        script.start();
        QLabel* t = label("temperature");
        QContextMenuEvent menuEvent(QContextMenuEvent::Mouse, QPoint(5, 5), t->mapToGlobal(QPoint(5, 5)));
        QApplication::sendEvent(t, &menuEvent);
        QTRY_VERIFY2(script.finished(), qPrintable(script.failure()));
        QVERIFY2(offered.contains(defaultText), qPrintable(offered));
        const nodes::Node* n = doc->graph().findNode(e.toStdString());
        QCOMPARE(n->getFloat("temperature"), defaultTemperature);
        QCOMPARE(n->getFloat("jitter"), 0.77);  // only that one
        QCOMPARE(doc->undoStack()->count(), before + 1);
        QVERIFY(!label("temperature")->font().bold());
        QVERIFY(label("jitter")->font().bold());

        // Reset All: every parameter at its default, in one step; nothing left to reset.
        testutil::click(all);
        QCOMPARE(doc->undoStack()->count(), before + 2);
        for (const auto& d : n->decl().params) QVERIFY2(n->params.at(d.id) == d.defaultValue, d.id.c_str());
        QVERIFY(!all->isEnabled());
        QVERIFY(!label("jitter")->font().bold() && !label("center")->font().bold());
        QCOMPARE(doc->resetParams(e), 0);  // no empty undo step either
        QCOMPARE(doc->undoStack()->count(), before + 2);

        doc->undoStack()->undo();
        doc->undoStack()->undo();
        QCOMPARE(nodes::graphToString(doc->graph()), edited);
        QVERIFY(label("temperature")->font().bold() && all->isEnabled());
    }

    // A node's parameter groups are sections under headers, in declared order; a click folds or
    // opens one, and a folded section stays folded when the node is shown again.
    void theInspectorFoldsEachParameterGroupUnderItsHeader() {
        QSettings().remove("inspector/collapsed");
        const QString o = doc->addNode("output", {0, 0});
        Inspector insp(doc.get());
        insp.resize(400, 1200);
        insp.show();
        insp.setNode(o);
        QApplication::processEvents();  // a visible layout shows the widgets added to it on the next pass
        // In the page shown now (a page replaced by setNode is deleted later).
        auto header = [&](const QString& group) { return insp.widget()->findChild<QToolButton*>("inspectorGroup_" + group); };
        auto spin = [&](const QString& id) { return insp.widget()->findChild<QDoubleSpinBox*>("param_" + id); };
        QToolButton* bake = header("OpenVDB bake");
        QToolButton* lighting = header("Lighting");
        QDoubleSpinBox* ambient = spin("ambient");
        QDoubleSpinBox* voxel = spin("voxel_size");
        auto shown = [&](QWidget* w) { return w->isVisibleTo(insp.widget()); };
        QVERIFY(bake && lighting && ambient && voxel);
        QVERIFY(shown(ambient) && shown(voxel));
        auto y = [&](QWidget* w) { return w->mapTo(insp.widget(), QPoint()).y(); };
        QVERIFY(y(bake) < y(voxel) && y(voxel) < y(lighting) && y(lighting) < y(ambient));
        QTest::mouseClick(lighting, Qt::LeftButton);
        QVERIFY(!shown(ambient));
        QVERIFY(shown(voxel));  // the other sections stay open
        insp.setNode(QString());
        insp.setNode(o);
        QApplication::processEvents();
        lighting = header("Lighting");
        ambient = spin("ambient");
        QVERIFY(lighting && ambient);
        QVERIFY(!lighting->isChecked() && !shown(ambient));
        QTest::mouseClick(lighting, Qt::LeftButton);
        QVERIFY(shown(ambient));
        QSettings().remove("inspector/collapsed");
    }

    // Every parameter of every node type, as declared, has its editor in the inspector, showing
    // the default; an edit through it is one undo command on the document, and its undo brings
    // the default back. (Adding a node type needs nothing in the inspector.)
    void everyParameterOfEveryNodeTypeHasAnEditorThatEditsThroughTheDocument() {
        // A spin box shows a value to its decimals.
        auto shows = [](const QDoubleSpinBox* spin, double v) { return std::fabs(spin->value() - v) <= 0.5 * std::pow(10.0, -spin->decimals()); };
        int edited = 0;
        for (const nodes::NodeDecl& type : nodes::nodeTypes()) {
            doc->newGraph();
            const QString id = doc->addNode(QString::fromStdString(type.type), {0, 0});
            QVERIFY(!id.isEmpty());
            Inspector insp(doc.get());
            insp.show();
            insp.setNode(id);
            for (const nodes::ParamDecl& d : type.params) {
                const QString pid = QString::fromStdString(d.id);
                const QString where = QString::fromStdString(type.type + "." + d.id);
                QWidget* w = insp.findChild<QWidget*>("param_" + pid);
                QVERIFY2(w && w->isEnabled(), qPrintable("no editor for " + where));
                const nodes::ParamValue before = doc->graph().findNode(id.toStdString())->params.at(d.id);
                const int commands = doc->undoStack()->index();
                bool changed = true;
                switch (d.type) {
                    case nodes::ParamType::Float: {
                        auto* spin = qobject_cast<QDoubleSpinBox*>(w);
                        QVERIFY2(spin, qPrintable(where));
                        QVERIFY2(shows(spin, std::get<double>(d.defaultValue)), qPrintable(where));
                        spin->setValue(d.softMin + 0.375 * (d.softMax - d.softMin));
                        break;
                    }
                    case nodes::ParamType::Int: {
                        auto* spin = qobject_cast<QAbstractSpinBox*>(w);
                        QVERIFY2(spin, qPrintable(where));
                        const bool up = double(std::get<long long>(d.defaultValue)) < d.max;
                        spin->stepBy(up ? 1 : -1);
                        break;
                    }
                    case nodes::ParamType::Bool: {
                        auto* box = qobject_cast<QCheckBox*>(w);
                        QVERIFY2(box, qPrintable(where));
                        QCOMPARE(box->isChecked(), std::get<bool>(d.defaultValue));
                        box->click();
                        break;
                    }
                    case nodes::ParamType::Enum: {
                        auto* combo = qobject_cast<QComboBox*>(w);
                        QVERIFY2(combo && combo->count() == int(d.options.size()), qPrintable(where));
                        combo->setCurrentIndex(combo->currentIndex() == 0 ? 1 : 0);
                        break;
                    }
                    case nodes::ParamType::Vec3: {
                        auto* x = insp.findChild<QDoubleSpinBox*>(QStringLiteral("param_%1_0").arg(pid));
                        QVERIFY2(x && insp.findChild<QDoubleSpinBox*>(QStringLiteral("param_%1_2").arg(pid)), qPrintable(where));
                        QVERIFY2(shows(x, double(std::get<pyro::Vec3>(d.defaultValue).x)), qPrintable(where));
                        x->setValue(x->value() == d.softMax ? d.softMin : d.softMax);
                        break;
                    }
                    case nodes::ParamType::Color:
                        QVERIFY2(insp.findChild<QWidget*>("swatch_" + pid), qPrintable(where));
                        changed = false;  // edited through a colour dialog (theInspectorShowsTheDeclaredRangeAndUnit's sibling tests)
                        break;
                }
                if (!changed) continue;
                QVERIFY2(!(doc->graph().findNode(id.toStdString())->params.at(d.id) == before),
                         qPrintable("the editor did not change " + where));
                QCOMPARE(doc->undoStack()->index(), commands + 1);
                doc->undoStack()->undo();
                QVERIFY2(doc->graph().findNode(id.toStdString())->params.at(d.id) == before,
                         qPrintable("undo did not restore " + where));
                ++edited;
            }
        }
        QVERIFY(edited > 60);
    }

    // A parameter whose values are far below a millionth (radiative cooling, 2e-11 in the
    // campfire) shows them in scientific notation, and takes what is typed so, exactly.
    // DEFECT (before): six decimals showed "0.000000", and typing a value rounded it to 0.
    void aTinyParameterIsShownAndTypedInScientificNotation() {
        const QString h = doc->addNode("heat", {0, 0});
        Inspector insp(doc.get());
        insp.show();
        insp.setNode(h);
        auto* spin = insp.findChild<QDoubleSpinBox*>("param_radiative_cooling");
        QVERIFY(spin);
        QVERIFY2(spin->text().startsWith("2e-11"), qPrintable(spin->text()));
        spin->selectAll();
        QTest::keyClicks(spin, "3.5e-10");
        QTest::keyClick(spin, Qt::Key_Return);
        QCOMPARE(doc->graph().findNode(h.toStdString())->getFloat("radiative_cooling"), 3.5e-10);
        QVERIFY2(spin->text().startsWith("3.5e-10"), qPrintable(spin->text()));
        // Letters are refused; a number on its way ("1e-") is not.
        spin->selectAll();
        QTest::keyClicks(spin, "x");
        QCOMPARE(doc->graph().findNode(h.toStdString())->getFloat("radiative_cooling"), 3.5e-10);
        int pos = 0;
        QString typing = QStringLiteral("1e-");
        QCOMPARE(spin->validate(typing, pos), QValidator::Intermediate);
    }

    // A node's own checks (a vortex's axis too short to give a direction, an emitter's fractions
    // over 1) are issues of the document, on the node and the parameter, as range errors are:
    // the badge and the issue count show them, not "Graph OK".
    // DEFECT (before): the document listed validate()'s issues only, so these said "Graph OK"
    // while the preview refused the graph.
    void aNodesOwnCheckIsAnIssueOnTheNode() {
        QString error;
        QVERIFY2(doc->load(PYROGRAPH_SOURCE_DIR "/presets/fire-whirl.json", &error), qPrintable(error));
        QVERIFY(!nodes::hasErrors(doc->issues()));
        auto errorOn = [&](const char* node, const char* field) {
            for (const auto& i : doc->issues())
                if (i.severity == nodes::Severity::Error && i.nodeId == node && i.field == field) return true;
            return false;
        };
        QVERIFY(doc->setParam("whirl", "axis", nodes::ParamValue(pyro::Vec3{0, 0, 0})));
        QVERIFY2(errorOn("whirl", "axis"), "a zero axis is not an issue on the vortex");
        doc->undoStack()->undo();
        QVERIFY(!nodes::hasErrors(doc->issues()));
        QVERIFY(doc->setParam("pool", "flame", nodes::ParamValue(0.5)));  // fuel 0.8 + flame 0.5
        QVERIFY2(errorOn("pool", "fuel"), "fractions over 1 are not an issue on the emitter");
        doc->undoStack()->undo();
        QVERIFY(!nodes::hasErrors(doc->issues()));
    }

    void theSeedSceneCanBeBuiltFromAnEmptyGraph() {
        // Rebuild presets/seed-ball.json with the editor's own edits (add, set, connect),
        // as an artist would in the canvas and inspector, and check it compiles to the same scene.
        const nodes::Graph target = nodes::loadPresetFile(PYROGRAPH_SOURCE_DIR "/presets/seed-ball.json");
        std::map<std::string, std::string> ids;
        doc->renameGraph(QString::fromStdString(target.name));
        for (const auto& n : target.nodes()) {
            QString id = doc->addNode(QString::fromStdString(n.type), {n.meta.x, n.meta.y});
            QVERIFY(!id.isEmpty());
            // Names matter (layer names come from them): rename like the artist would.
            if (doc->graph().findNode(n.id) == nullptr) {
                QString reason;
                QVERIFY2(doc->renameNode(id, QString::fromStdString(n.id), &reason), qPrintable(reason));
                id = QString::fromStdString(n.id);
            }
            ids[n.id] = id.toStdString();
            for (const auto& [param, value] : n.params)
                doc->setParam(id, QString::fromStdString(param), value);
            if (n.muted) doc->setMuted({id}, true);
        }
        for (const auto& c : target.connections()) {
            QString reason;
            QVERIFY2(doc->connectPorts({ids[c.fromNode], c.fromPort, ids[c.toNode], c.toPort}, &reason),
                     qPrintable(reason));
        }
        const nodes::CompileResult built = nodes::compile(doc->graph());
        const nodes::CompileResult want = nodes::compile(target);
        QVERIFY(want.scene.has_value());
        QVERIFY(built.scene.has_value());
        const std::string a = nodes::exportRuntime(*built.scene), b = nodes::exportRuntime(*want.scene);
        if (a != b) {
            std::size_t i = 0;
            while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
            qWarning("differs at %zu: built '%s' want '%s'", i, a.substr(i > 80 ? i - 80 : 0, 200).c_str(),
                     b.substr(i > 80 ? i - 80 : 0, 200).c_str());
        }
        QVERIFY(a == b);
        QVERIFY(!nodes::hasErrors(doc->issues()));
        QCOMPARE(view->nodeScene()->wireItems().size(), target.connections().size());
    }

    void errorBadgesShowTheValidationMessage() {
        const QString s = doc->addNode("solver", {0, 0});  // required Sources input unconnected
        NodeItem* item = view->nodeScene()->nodeItem(s.toStdString());
        const auto issues = doc->issuesFor(s.toStdString());
        QVERIFY(!issues.empty());
        QVERIFY(item->hasErrorBadge());
        QVERIFY(item->badgeToolTip().contains(QString::fromStdString(issues.front().message)));
        const std::size_t before = issues.size();
        const QString e = doc->addNode("emitter", {-400, 0});
        QVERIFY(doc->connectPorts({e.toStdString(), "source", s.toStdString(), "sources"}));
        // Connecting the required input removes that problem, and the badge follows.
        const auto now = doc->issuesFor(s.toStdString());
        QVERIFY(now.size() < before);
        QCOMPARE(item->hasErrorBadge(), !now.empty());
    }
};

QTEST_MAIN(CanvasTests)
#include "canvas_tests.moc"
