// The node canvas: a QGraphicsScene/QGraphicsView VIEW of the Document's graph. Items are
// built and updated from the document's signals and never hold state of their own beyond
// what is drawn; every user gesture becomes a Document edit (an undo command).
#pragma once

#include <QColor>
#include <QGraphicsItem>
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QPointer>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/graph.h"

namespace pyro::editor {

class Document;
class AddNodePopup;
class NodeScene;

QColor portColor(nodes::PortType t);
QColor categoryColor(const std::string& category);

class PortItem : public QGraphicsItem {
public:
    enum class Feedback { None, Compatible, Incompatible, Source };
    PortItem(QGraphicsItem* parent, std::string node, const nodes::PortDecl& decl, bool isOutput);
    enum { Type = UserType + 2 };
    int type() const override { return Type; }
    QRectF boundingRect() const override;
    void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override;

    const std::string& nodeId() const { return node_; }
    const std::string& portId() const { return port_; }
    nodes::PortType portType() const { return type_; }
    bool isOutput() const { return output_; }
    QPointF anchor() const { return scenePos(); }
    void setFeedback(Feedback f);
    Feedback feedback() const { return feedback_; }

protected:
    void mousePressEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseMoveEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseReleaseEvent(QGraphicsSceneMouseEvent* e) override;
    void hoverEnterEvent(QGraphicsSceneHoverEvent* e) override;
    void hoverLeaveEvent(QGraphicsSceneHoverEvent* e) override;

private:
    NodeScene* nodeScene() const;
    std::string node_, port_;
    nodes::PortType type_;
    bool output_;
    bool hovered_ = false;
    Feedback feedback_ = Feedback::None;
};

class NodeItem : public QGraphicsItem {
public:
    NodeItem(Document* doc, const std::string& id);
    enum { Type = UserType + 1 };
    int type() const override { return Type; }
    QRectF boundingRect() const override;
    void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override;

    const std::string& nodeId() const { return id_; }
    // Re-reads position, mute state and validation issues from the document.
    void syncFromModel();
    void setIssues(const std::vector<nodes::Issue>& issues);
    PortItem* port(const std::string& portId, bool output) const;
    const std::vector<PortItem*>& ports() const { return ports_; }
    bool hasErrorBadge() const { return badge_ != nullptr && badge_->isVisible(); }
    QString badgeToolTip() const;

protected:
    void mousePressEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseMoveEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseReleaseEvent(QGraphicsSceneMouseEvent* e) override;
    void mouseDoubleClickEvent(QGraphicsSceneMouseEvent* e) override;

private:
    Document* doc_;
    std::string id_;
    const nodes::NodeDecl* decl_;
    std::vector<PortItem*> ports_;
    QGraphicsItem* badge_ = nullptr;
    double width_ = 190, height_ = 60;
    bool muted_ = false;
    nodes::Severity worst_ = nodes::Severity::Warning;
    // Drag state
    int dragId_ = 0;
    QPointF pressScene_;
    std::map<std::string, QPointF> dragStart_;
};

class WireItem : public QGraphicsPathItem {
public:
    explicit WireItem(const nodes::Connection& c);
    enum { Type = UserType + 3 };
    int type() const override { return Type; }
    const nodes::Connection& connection() const { return c_; }
    void setEnds(QPointF from, QPointF to, nodes::PortType type, bool dimmed);
    void paint(QPainter* p, const QStyleOptionGraphicsItem* o, QWidget* w) override;
    QPainterPath shape() const override;
    static QPainterPath curve(QPointF from, QPointF to);

private:
    nodes::Connection c_;
    QColor color_;
    bool dimmed_ = false;
};

class NodeScene : public QGraphicsScene {
    Q_OBJECT
public:
    explicit NodeScene(Document* doc, QObject* parent = nullptr);
    ~NodeScene() override;
    Document* document() const { return doc_; }

    NodeItem* nodeItem(const std::string& id) const;
    WireItem* wireItem(const nodes::Connection& c) const;
    std::vector<WireItem*> wireItems() const;
    QStringList selectedNodeIds() const;
    std::vector<nodes::Connection> selectedWires() const;
    void selectNodes(const QStringList& ids);

    // Wire dragging (driven by PortItem; public so tests and the view can drive it too).
    void beginWireDrag(PortItem* from);
    void updateWireDrag(QPointF scenePos);
    // Finishes the drag at scenePos: connects, refuses with a reason, or (on empty canvas)
    // asks for the add-node menu filtered to compatible types.
    void endWireDrag(QPointF scenePos);
    bool isDraggingWire() const { return dragFrom_ != nullptr; }
    PortItem* portAt(QPointF scenePos) const;
    // The node types that have a port compatible with (nodeId, portId, isOutput).
    std::set<std::string> compatibleTypes(const std::string& nodeId, const std::string& portId,
                                          bool isOutput) const;
    QString lastRefusal() const { return lastRefusal_; }

Q_SIGNALS:
    void statusMessage(const QString& message);
    // A wire from (node, port) was dropped on empty canvas at scenePos.
    void wireDroppedOnEmpty(QPointF scenePos, const QString& nodeId, const QString& portId,
                            bool isOutput);
    void nodeDoubleClicked(const QString& id);

private:
    void rebuild();
    void addNodeItem(const std::string& id);
    void removeNodeItem(const std::string& id);
    void addWire(const nodes::Connection& c);
    void removeWire(const nodes::Connection& c);
    void updateWiresOf(const std::string& nodeId);
    void updateWire(WireItem* w);
    void refreshIssues();
    void showRefusal(const QString& reason, QPointF at);
    void clearFeedback();
    friend class NodeItem;

    Document* doc_;
    std::map<std::string, NodeItem*> nodes_;
    std::vector<WireItem*> wires_;
    PortItem* dragFrom_ = nullptr;
    QGraphicsPathItem* dragWire_ = nullptr;
    QGraphicsSimpleTextItem* refusal_ = nullptr;
    QString lastRefusal_;
};

class NodeCanvasView : public QGraphicsView {
    Q_OBJECT
public:
    explicit NodeCanvasView(Document* doc, QWidget* parent = nullptr);
    NodeScene* nodeScene() const { return scene_; }
    AddNodePopup* addNodePopup() const { return popup_; }

    // Opens the add-node menu; the new node goes to scenePos (or the view centre).
    void openAddMenu(std::optional<QPointF> scenePos = std::nullopt);
    void frameAll();
    void frameSelected();
    void deleteSelection();
    void copySelection();
    void cutSelection();
    void pasteClipboard();
    void duplicateSelection();
    void toggleMuteSelection();
    void zoomBy(double factor);
    double zoom() const;

Q_SIGNALS:
    void statusMessage(const QString& message);

protected:
    bool event(QEvent* e) override;
    void keyPressEvent(QKeyEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void contextMenuEvent(QContextMenuEvent* e) override;
    void drawBackground(QPainter* p, const QRectF& rect) override;

private:
    void fitRect(QRectF r);
    Document* doc_;
    NodeScene* scene_;
    AddNodePopup* popup_;
    QPointF addPos_;
    // Pending "connect the new node to this port" from a dropped wire.
    std::optional<std::pair<std::string, std::string>> pendingPort_;
    bool pendingIsOutput_ = false;
    bool panning_ = false;
    QPoint panLast_;
};

}  // namespace pyro::editor
