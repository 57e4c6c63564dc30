#include "node_canvas.h"

#include <QApplication>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QGraphicsSceneMouseEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMimeData>
#include <QPainter>
#include <QScrollBar>
#include <QStyleOptionGraphicsItem>
#include <QTimer>
#include <QToolTip>
#include <QWheelEvent>
#include <cmath>

#include "add_node_popup.h"
#include "clipboard.h"
#include "document.h"

namespace pyro::editor {

namespace {
constexpr double kHeader = 26.0;
constexpr double kRow = 22.0;
constexpr double kPortRadius = 6.0;
QString q(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

QColor portColor(nodes::PortType t) {
    switch (t) {
    case nodes::PortType::Source: return QColor(0xf0, 0x9a, 0x2e);
    case nodes::PortType::Physics: return QColor(0x3f, 0xbf, 0xe6);
    case nodes::PortType::Body: return QColor(0x8f, 0xcf, 0x6a);
    case nodes::PortType::Simulation: return QColor(0xb4, 0x78, 0xf2);
    case nodes::PortType::Layer: return QColor(0xf0, 0x5c, 0x9c);
    }
    return Qt::gray;
}

QColor categoryColor(const std::string& c) {
    if (c == "Sources") return QColor(0x8a, 0x4e, 0x1c);
    if (c == "Physics") return QColor(0x1f, 0x5c, 0x78);
    if (c == "Bodies") return QColor(0x3c, 0x6a, 0x34);
    if (c == "Solver") return QColor(0x58, 0x3c, 0x8a);
    if (c == "Render") return QColor(0x86, 0x2c, 0x5a);
    if (c == "Output") return QColor(0x5a, 0x5a, 0x5a);
    return QColor(0x46, 0x46, 0x4c);
}

// ---- PortItem ------------------------------------------------------------------------------

PortItem::PortItem(QGraphicsItem* parent, std::string node, const nodes::PortDecl& decl, bool isOutput)
    : QGraphicsItem(parent), node_(std::move(node)), port_(decl.id), type_(decl.type), output_(isOutput) {
    setAcceptHoverEvents(true);
    setCursor(Qt::CrossCursor);
    QString tip = QStringLiteral("<b>%1</b> (%2 %3)")
                      .arg(q(decl.label), q(nodes::portTypeName(decl.type)),
                           isOutput ? QObject::tr("output") : QObject::tr("input"));
    if (!isOutput && decl.required) tip += QObject::tr(", required");
    if (!isOutput && decl.multiple) tip += QObject::tr(", accepts many wires");
    if (!decl.tooltip.empty()) tip += "<br>" + q(decl.tooltip);
    setToolTip(tip);
    setZValue(2);
}

QRectF PortItem::boundingRect() const {
    const double r = kPortRadius + 3;
    return QRectF(-r, -r, 2 * r, 2 * r);
}

void PortItem::paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) {
    p->setRenderHint(QPainter::Antialiasing);
    QColor c = portColor(type_);
    double r = kPortRadius;
    QPen pen(QColor(20, 20, 20), 1.5);
    switch (feedback_) {
    case Feedback::Compatible:
        r += 2;
        pen = QPen(Qt::white, 2.5);
        break;
    case Feedback::Incompatible:
        c.setAlpha(60);
        pen = QPen(QColor(20, 20, 20, 60), 1.0);
        break;
    case Feedback::Source:
        pen = QPen(Qt::white, 2.0);
        break;
    case Feedback::None:
        if (hovered_) pen = QPen(Qt::white, 1.5);
        break;
    }
    p->setPen(pen);
    p->setBrush(c);
    p->drawEllipse(QPointF(0, 0), r, r);
}

void PortItem::setFeedback(Feedback f) {
    if (f == feedback_) return;
    feedback_ = f;
    update();
}

NodeScene* PortItem::nodeScene() const { return qobject_cast<NodeScene*>(scene()); }

void PortItem::mousePressEvent(QGraphicsSceneMouseEvent* e) {
    if (e->button() != Qt::LeftButton || !nodeScene()) {
        e->ignore();
        return;
    }
    e->accept();
    nodeScene()->beginWireDrag(this);
}

void PortItem::mouseMoveEvent(QGraphicsSceneMouseEvent* e) {
    if (nodeScene()) nodeScene()->updateWireDrag(e->scenePos());
}

void PortItem::mouseReleaseEvent(QGraphicsSceneMouseEvent* e) {
    if (nodeScene() && nodeScene()->isDraggingWire()) nodeScene()->endWireDrag(e->scenePos());
}

void PortItem::hoverEnterEvent(QGraphicsSceneHoverEvent*) {
    hovered_ = true;
    update();
}
void PortItem::hoverLeaveEvent(QGraphicsSceneHoverEvent*) {
    hovered_ = false;
    update();
}

// ---- Error badge ---------------------------------------------------------------------------

namespace {
class BadgeItem : public QGraphicsItem {
public:
    explicit BadgeItem(QGraphicsItem* parent) : QGraphicsItem(parent) {
        setAcceptHoverEvents(true);
        setZValue(3);
    }
    QRectF boundingRect() const override { return QRectF(-10, -10, 20, 20); }
    void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
        p->setRenderHint(QPainter::Antialiasing);
        p->setPen(QPen(QColor(30, 30, 30), 1.5));
        p->setBrush(error ? QColor(0xe0, 0x3a, 0x3a) : QColor(0xe8, 0xb0, 0x20));
        p->drawEllipse(QPointF(0, 0), 9, 9);
        p->setPen(Qt::white);
        QFont f = p->font();
        f.setBold(true);
        f.setPixelSize(13);
        p->setFont(f);
        p->drawText(boundingRect(), Qt::AlignCenter, "!");
    }
    bool error = true;
};
}  // namespace

// ---- NodeItem ------------------------------------------------------------------------------

NodeItem::NodeItem(Document* doc, const std::string& id)
    : doc_(doc), id_(id), decl_(nullptr) {
    setFlag(ItemIsSelectable);
    setAcceptHoverEvents(true);
    setZValue(1);
    const nodes::Node* n = doc_->graph().findNode(id_);
    if (n) decl_ = nodes::findNodeType(n->type);
    const std::size_t rows =
        decl_ ? std::max(decl_->inputs.size(), decl_->outputs.size()) : std::size_t(0);
    height_ = kHeader + std::max<std::size_t>(rows, 1) * kRow + 8;
    if (decl_) {
        for (std::size_t i = 0; i < decl_->inputs.size(); ++i) {
            auto* p = new PortItem(this, id_, decl_->inputs[i], false);
            p->setPos(0, kHeader + (i + 0.5) * kRow + 4);
            ports_.push_back(p);
        }
        for (std::size_t i = 0; i < decl_->outputs.size(); ++i) {
            auto* p = new PortItem(this, id_, decl_->outputs[i], true);
            p->setPos(width_, kHeader + (i + 0.5) * kRow + 4);
            ports_.push_back(p);
        }
        QString tip = QStringLiteral("<b>%1</b> — %2").arg(q(decl_->label), q(id_));
        if (!decl_->description.empty()) tip += "<br>" + q(decl_->description);
        setToolTip(tip);
    }
    auto* badge = new BadgeItem(this);
    badge->setPos(width_ - 4, 2);
    badge->setVisible(false);
    badge_ = badge;
    syncFromModel();
}

QRectF NodeItem::boundingRect() const { return QRectF(-4, -12, width_ + 8, height_ + 16); }

PortItem* NodeItem::port(const std::string& portId, bool output) const {
    for (auto* p : ports_)
        if (p->portId() == portId && p->isOutput() == output) return p;
    return nullptr;
}

void NodeItem::syncFromModel() {
    const nodes::Node* n = doc_->graph().findNode(id_);
    if (!n) return;
    setPos(n->meta.x, n->meta.y);
    muted_ = n->muted;
    update();
}

void NodeItem::setIssues(const std::vector<nodes::Issue>& issues) {
    auto* b = static_cast<BadgeItem*>(badge_);
    if (issues.empty()) {
        b->setVisible(false);
        b->setToolTip({});
        return;
    }
    QStringList lines;
    bool error = false;
    for (const auto& i : issues) {
        error = error || i.severity == nodes::Severity::Error;
        lines << (i.severity == nodes::Severity::Error ? QObject::tr("Error: ") : QObject::tr("Warning: ")) +
                     q(i.message);
    }
    b->error = error;
    b->setToolTip(lines.join('\n'));
    b->setVisible(true);
    b->update();
}

QString NodeItem::badgeToolTip() const { return badge_ ? badge_->toolTip() : QString(); }

void NodeItem::paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) {
    p->setRenderHint(QPainter::Antialiasing);
    const QRectF body(0, 0, width_, height_);
    const double op = muted_ ? 0.45 : 1.0;
    p->setOpacity(op);
    // Body
    p->setPen(isSelected() ? QPen(QColor(0xff, 0xc8, 0x50), 2.5) : QPen(QColor(15, 15, 15), 1.2));
    p->setBrush(QColor(0x30, 0x31, 0x36));
    p->drawRoundedRect(body, 7, 7);
    // Header
    QPainterPath header;
    header.addRoundedRect(QRectF(0, 0, width_, kHeader), 7, 7);
    QPainterPath square;
    square.addRect(QRectF(0, kHeader / 2, width_, kHeader / 2));
    header = header.united(square);
    p->setPen(Qt::NoPen);
    p->setBrush(decl_ ? categoryColor(decl_->category) : QColor(120, 30, 30));
    p->drawPath(header);
    p->setPen(Qt::white);
    QFont f = p->font();
    f.setBold(true);
    f.setPixelSize(13);
    p->setFont(f);
    const QString title = decl_ ? q(decl_->label) : QObject::tr("Unknown");
    p->drawText(QRectF(8, 0, width_ - 16, kHeader), Qt::AlignVCenter | Qt::AlignLeft,
                muted_ ? title + QObject::tr("  (muted)") : title);
    // Port labels
    f.setBold(false);
    f.setPixelSize(11);
    p->setFont(f);
    p->setPen(QColor(0xdd, 0xdd, 0xdd));
    if (decl_) {
        for (std::size_t i = 0; i < decl_->inputs.size(); ++i)
            p->drawText(QRectF(12, kHeader + i * kRow + 4, width_ / 2, kRow),
                        Qt::AlignVCenter | Qt::AlignLeft, q(decl_->inputs[i].label));
        for (std::size_t i = 0; i < decl_->outputs.size(); ++i)
            p->drawText(QRectF(width_ / 2 - 12, kHeader + i * kRow + 4, width_ / 2, kRow),
                        Qt::AlignVCenter | Qt::AlignRight, q(decl_->outputs[i].label));
    }
    // Id under the node
    p->setPen(QColor(0x90, 0x90, 0x98));
    p->drawText(QRectF(0, height_ + 1, width_, 12), Qt::AlignLeft | Qt::AlignTop, q(id_));
    if (muted_) {
        p->setOpacity(1.0);
        p->setPen(QPen(QColor(0xe0, 0x50, 0x50, 180), 2));
        p->drawLine(QPointF(4, kHeader + 2), QPointF(width_ - 4, height_ - 2));
    }
}

void NodeItem::mousePressEvent(QGraphicsSceneMouseEvent* e) {
    QGraphicsItem::mousePressEvent(e);  // selection handling
    if (e->button() != Qt::LeftButton) return;
    if (!isSelected()) setSelected(true);
    dragId_ = Document::nextMergeId();
    pressScene_ = e->scenePos();
    dragStart_.clear();
    if (auto* s = qobject_cast<NodeScene*>(scene())) {
        for (const QString& id : s->selectedNodeIds()) {
            const nodes::Node* n = doc_->graph().findNode(id.toStdString());
            if (n) dragStart_[n->id] = QPointF(n->meta.x, n->meta.y);
        }
    }
    e->accept();
}

void NodeItem::mouseMoveEvent(QGraphicsSceneMouseEvent* e) {
    if (!(e->buttons() & Qt::LeftButton) || dragStart_.empty()) return;
    const QPointF d = e->scenePos() - pressScene_;
    std::map<std::string, QPointF> to;
    for (const auto& [id, p] : dragStart_) to[id] = p + d;
    doc_->moveNodes(to, dragId_);  // merged into one undo step per drag
}

void NodeItem::mouseReleaseEvent(QGraphicsSceneMouseEvent* e) {
    const bool moved = (e->scenePos() - pressScene_).manhattanLength() > 0.5;
    dragStart_.clear();
    dragId_ = 0;
    if (!moved) QGraphicsItem::mouseReleaseEvent(e);  // click: select just this one
}

void NodeItem::mouseDoubleClickEvent(QGraphicsSceneMouseEvent*) {
    if (auto* s = qobject_cast<NodeScene*>(scene())) Q_EMIT s->nodeDoubleClicked(q(id_));
}

// ---- WireItem ------------------------------------------------------------------------------

WireItem::WireItem(const nodes::Connection& c) : c_(c) {
    setFlag(ItemIsSelectable);
    setZValue(0);
    setToolTip(QStringLiteral("%1.%2 → %3.%4").arg(q(c.fromNode), q(c.fromPort), q(c.toNode), q(c.toPort)));
}

QPainterPath WireItem::curve(QPointF a, QPointF b) {
    QPainterPath path(a);
    const double dx = std::max(40.0, std::abs(b.x() - a.x()) * 0.5);
    path.cubicTo(a + QPointF(dx, 0), b - QPointF(dx, 0), b);
    return path;
}

void WireItem::setEnds(QPointF from, QPointF to, nodes::PortType type, bool dimmed) {
    color_ = portColor(type);
    dimmed_ = dimmed;
    setPath(curve(from, to));
}

QPainterPath WireItem::shape() const {
    QPainterPathStroker s;
    s.setWidth(10);
    return s.createStroke(path());
}

void WireItem::paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) {
    p->setRenderHint(QPainter::Antialiasing);
    QColor c = color_;
    if (dimmed_) c.setAlpha(90);
    if (isSelected()) {
        p->setPen(QPen(Qt::white, 5, Qt::SolidLine, Qt::RoundCap));
        p->drawPath(path());
    }
    p->setPen(QPen(c, 2.6, dimmed_ ? Qt::DashLine : Qt::SolidLine, Qt::RoundCap));
    p->setBrush(Qt::NoBrush);
    p->drawPath(path());
}

// ---- NodeScene -----------------------------------------------------------------------------

NodeScene::NodeScene(Document* doc, QObject* parent) : QGraphicsScene(parent), doc_(doc) {
    setSceneRect(-5000, -5000, 10000, 10000);
    connect(doc_, &Document::graphReset, this, &NodeScene::rebuild);
    connect(doc_, &Document::nodeAdded, this, [this](const QString& id) { addNodeItem(id.toStdString()); });
    connect(doc_, &Document::nodeRemoved, this, [this](const QString& id) { removeNodeItem(id.toStdString()); });
    connect(doc_, &Document::connectionAdded, this,
            [this](const QString& a, const QString& ap, const QString& b, const QString& bp) {
                addWire({a.toStdString(), ap.toStdString(), b.toStdString(), bp.toStdString()});
            });
    connect(doc_, &Document::connectionRemoved, this,
            [this](const QString& a, const QString& ap, const QString& b, const QString& bp) {
                removeWire({a.toStdString(), ap.toStdString(), b.toStdString(), bp.toStdString()});
            });
    connect(doc_, &Document::nodeMoved, this, [this](const QString& id) {
        if (NodeItem* n = nodeItem(id.toStdString())) {
            n->syncFromModel();
            updateWiresOf(id.toStdString());
        }
    });
    connect(doc_, &Document::mutedChanged, this, [this](const QString& id) {
        if (NodeItem* n = nodeItem(id.toStdString())) {
            n->syncFromModel();
            updateWiresOf(id.toStdString());
        }
    });
    connect(doc_, &Document::issuesChanged, this, &NodeScene::refreshIssues);
    rebuild();
}

NodeScene::~NodeScene() {
    blockSignals(true);  // no selectionChanged while the items go
    clear();
}

void NodeScene::rebuild() {
    dragFrom_ = nullptr;
    dragWire_ = nullptr;
    refusal_ = nullptr;
    clear();
    nodes_.clear();
    wires_.clear();
    for (const auto& n : doc_->graph().nodes()) addNodeItem(n.id);
    for (const auto& c : doc_->graph().connections()) addWire(c);
    refreshIssues();
}

void NodeScene::addNodeItem(const std::string& id) {
    if (nodes_.count(id)) return;
    auto* item = new NodeItem(doc_, id);
    addItem(item);
    nodes_[id] = item;
    item->setIssues(doc_->issuesFor(id));
}

void NodeScene::removeNodeItem(const std::string& id) {
    auto it = nodes_.find(id);
    if (it == nodes_.end()) return;
    // Wires go first (the document normally reported them already).
    for (auto* w : wireItems())
        if (w->connection().fromNode == id || w->connection().toNode == id) removeWire(w->connection());
    if (dragFrom_ && dragFrom_->nodeId() == id) {
        dragFrom_ = nullptr;
        if (dragWire_) {
            delete dragWire_;
            dragWire_ = nullptr;
        }
    }
    delete it->second;
    nodes_.erase(it);
}

void NodeScene::addWire(const nodes::Connection& c) {
    if (wireItem(c)) return;
    auto* w = new WireItem(c);
    addItem(w);
    wires_.push_back(w);
    updateWire(w);
}

void NodeScene::removeWire(const nodes::Connection& c) {
    for (auto it = wires_.begin(); it != wires_.end(); ++it) {
        if ((*it)->connection() == c) {
            delete *it;
            wires_.erase(it);
            return;
        }
    }
}

void NodeScene::updateWire(WireItem* w) {
    const auto& c = w->connection();
    NodeItem* a = nodeItem(c.fromNode);
    NodeItem* b = nodeItem(c.toNode);
    if (!a || !b) return;
    PortItem* pa = a->port(c.fromPort, true);
    PortItem* pb = b->port(c.toPort, false);
    if (!pa || !pb) return;
    const nodes::Node* na = doc_->graph().findNode(c.fromNode);
    const nodes::Node* nb = doc_->graph().findNode(c.toNode);
    w->setEnds(pa->anchor(), pb->anchor(), pa->portType(), (na && na->muted) || (nb && nb->muted));
}

void NodeScene::updateWiresOf(const std::string& nodeId) {
    for (auto* w : wires_)
        if (w->connection().fromNode == nodeId || w->connection().toNode == nodeId) updateWire(w);
}

void NodeScene::refreshIssues() {
    for (auto& [id, item] : nodes_) item->setIssues(doc_->issuesFor(id));
}

NodeItem* NodeScene::nodeItem(const std::string& id) const {
    auto it = nodes_.find(id);
    return it == nodes_.end() ? nullptr : it->second;
}

WireItem* NodeScene::wireItem(const nodes::Connection& c) const {
    for (auto* w : wires_)
        if (w->connection() == c) return w;
    return nullptr;
}

std::vector<WireItem*> NodeScene::wireItems() const { return wires_; }

QStringList NodeScene::selectedNodeIds() const {
    QStringList out;
    for (const auto& n : doc_->graph().nodes()) {  // graph order, deterministic
        NodeItem* it = nodeItem(n.id);
        if (it && it->isSelected()) out << q(n.id);
    }
    return out;
}

std::vector<nodes::Connection> NodeScene::selectedWires() const {
    std::vector<nodes::Connection> out;
    for (auto* w : wires_)
        if (w->isSelected()) out.push_back(w->connection());
    return out;
}

void NodeScene::selectNodes(const QStringList& ids) {
    clearSelection();
    for (const auto& id : ids)
        if (NodeItem* n = nodeItem(id.toStdString())) n->setSelected(true);
}

// ---- Wire dragging -------------------------------------------------------------------------

namespace {
nodes::Connection makeConnection(const PortItem* a, const std::string& bNode, const std::string& bPort) {
    return a->isOutput() ? nodes::Connection{a->nodeId(), a->portId(), bNode, bPort}
                         : nodes::Connection{bNode, bPort, a->nodeId(), a->portId()};
}
}  // namespace

void NodeScene::beginWireDrag(PortItem* from) {
    clearFeedback();
    dragFrom_ = from;
    from->setFeedback(PortItem::Feedback::Source);
    if (!dragWire_) {
        dragWire_ = new QGraphicsPathItem;
        dragWire_->setZValue(5);
        addItem(dragWire_);
    }
    QPen pen(portColor(from->portType()), 2.6, Qt::DashLine, Qt::RoundCap);
    dragWire_->setPen(pen);
    dragWire_->setPath(WireItem::curve(from->anchor(), from->anchor()));
    // Highlight every port the wire could legally end on; dim the others.
    for (auto& [id, item] : nodes_) {
        for (PortItem* p : item->ports()) {
            if (p == from) continue;
            if (p->isOutput() == from->isOutput()) {
                p->setFeedback(PortItem::Feedback::Incompatible);
                continue;
            }
            const auto c = makeConnection(from, p->nodeId(), p->portId());
            p->setFeedback(doc_->graph().canConnect(c).ok ? PortItem::Feedback::Compatible
                                                          : PortItem::Feedback::Incompatible);
        }
    }
    Q_EMIT statusMessage(tr("Drag to a highlighted port, or release on empty canvas to add a node"));
}

void NodeScene::updateWireDrag(QPointF pos) {
    if (!dragFrom_ || !dragWire_) return;
    QPointF end = pos;
    if (PortItem* p = portAt(pos); p && p->feedback() == PortItem::Feedback::Compatible) end = p->anchor();
    if (dragFrom_->isOutput())
        dragWire_->setPath(WireItem::curve(dragFrom_->anchor(), end));
    else
        dragWire_->setPath(WireItem::curve(end, dragFrom_->anchor()));
    // Say why a hovered port is refused while dragging.
    if (PortItem* p = portAt(pos); p && p != dragFrom_ && p->feedback() == PortItem::Feedback::Incompatible) {
        QString reason;
        if (p->isOutput() == dragFrom_->isOutput())
            reason = p->isOutput() ? tr("cannot connect an output to an output")
                                   : tr("cannot connect an input to an input");
        else
            reason = q(doc_->graph().canConnect(makeConnection(dragFrom_, p->nodeId(), p->portId())).reason);
        Q_EMIT statusMessage(tr("Refused: %1").arg(reason));
    }
}

PortItem* NodeScene::portAt(QPointF pos) const {
    PortItem* best = nullptr;
    double bestD = 14.0;  // generous pick radius, scene units
    for (const auto& [id, item] : nodes_) {
        for (PortItem* p : item->ports()) {
            const double d = QLineF(p->anchor(), pos).length();
            if (d < bestD) {
                bestD = d;
                best = p;
            }
        }
    }
    return best;
}

void NodeScene::clearFeedback() {
    for (auto& [id, item] : nodes_)
        for (PortItem* p : item->ports()) p->setFeedback(PortItem::Feedback::None);
}

void NodeScene::endWireDrag(QPointF pos) {
    PortItem* from = dragFrom_;
    dragFrom_ = nullptr;
    if (dragWire_) {
        delete dragWire_;
        dragWire_ = nullptr;
    }
    clearFeedback();
    if (!from) return;
    PortItem* target = portAt(pos);
    if (target == from) return;
    if (target) {
        QString reason;
        if (target->isOutput() == from->isOutput()) {
            reason = target->isOutput() ? tr("cannot connect an output to an output")
                                        : tr("cannot connect an input to an input");
        } else {
            const auto c = makeConnection(from, target->nodeId(), target->portId());
            if (doc_->connectPorts(c, &reason)) {
                lastRefusal_.clear();
                Q_EMIT statusMessage(tr("Connected %1.%2 → %3.%4")
                                         .arg(q(c.fromNode), q(c.fromPort), q(c.toNode), q(c.toPort)));
                return;
            }
        }
        showRefusal(reason, pos);
        return;
    }
    // Dropped on empty canvas (or on a node body): offer compatible node types.
    bool onNode = false;
    for (QGraphicsItem* it : items(pos))
        if (it->type() == NodeItem::Type) onNode = true;
    if (onNode) return;
    Q_EMIT wireDroppedOnEmpty(pos, q(from->nodeId()), q(from->portId()), from->isOutput());
}

void NodeScene::showRefusal(const QString& reason, QPointF at) {
    lastRefusal_ = reason;
    Q_EMIT statusMessage(tr("Connection refused: %1").arg(reason));
    if (!refusal_) {
        refusal_ = new QGraphicsSimpleTextItem;
        refusal_->setZValue(10);
        refusal_->setBrush(QColor(0xff, 0x70, 0x70));
        QFont f = refusal_->font();
        f.setBold(true);
        refusal_->setFont(f);
        addItem(refusal_);
    }
    refusal_->setText(tr("✕ %1").arg(reason));
    refusal_->setPos(at + QPointF(12, -18));
    refusal_->setVisible(true);
    QGraphicsSimpleTextItem* shown = refusal_;
    QTimer::singleShot(3500, this, [this, shown] {
        if (refusal_ == shown) refusal_->setVisible(false);
    });
}

std::set<std::string> NodeScene::compatibleTypes(const std::string& nodeId, const std::string& portId,
                                                 bool isOutput) const {
    std::set<std::string> out;
    const nodes::Node* n = doc_->graph().findNode(nodeId);
    if (!n) return out;
    const nodes::NodeDecl* d = nodes::findNodeType(n->type);
    if (!d) return out;
    const nodes::PortDecl* port = isOutput ? d->output(portId) : d->input(portId);
    if (!port) return out;
    for (const auto& t : nodes::nodeTypes()) {
        const auto& ports = isOutput ? t.inputs : t.outputs;
        for (const auto& p : ports)
            if (p.type == port->type) {
                out.insert(t.type);
                break;
            }
    }
    return out;
}

// ---- NodeCanvasView ------------------------------------------------------------------------

NodeCanvasView::NodeCanvasView(Document* doc, QWidget* parent)
    : QGraphicsView(parent), doc_(doc), scene_(new NodeScene(doc, this)), popup_(new AddNodePopup(this)) {
    setObjectName("nodeCanvas");
    setScene(scene_);
    setRenderHint(QPainter::Antialiasing);
    setDragMode(QGraphicsView::RubberBandDrag);
    setRubberBandSelectionMode(Qt::IntersectsItemShape);
    setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
    setViewportUpdateMode(QGraphicsView::FullViewportUpdate);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(320, 200);
    connect(scene_, &NodeScene::statusMessage, this, &NodeCanvasView::statusMessage);
    connect(popup_, &AddNodePopup::typeChosen, this, [this](const QString& type) {
        QString id;
        if (pendingPort_) {
            id = doc_->addNodeConnected(type, addPos_, pendingPort_->first, pendingPort_->second,
                                        pendingIsOutput_);
        } else {
            id = doc_->addNode(type, addPos_);
        }
        pendingPort_.reset();
        popup_->setAllowedTypes({});
        if (!id.isEmpty()) scene_->selectNodes({id});
        setFocus();
    });
    connect(scene_, &NodeScene::wireDroppedOnEmpty, this,
            [this](QPointF pos, const QString& node, const QString& port, bool isOutput) {
                pendingPort_ = std::make_pair(node.toStdString(), port.toStdString());
                pendingIsOutput_ = isOutput;
                popup_->setAllowedTypes(scene_->compatibleTypes(node.toStdString(), port.toStdString(), isOutput));
                // New node: to the right of an output, to the left of an input.
                addPos_ = isOutput ? pos : pos - QPointF(190, 0);
                popup_->popupAt(viewport()->mapToGlobal(mapFromScene(pos)));
            });
}

void NodeCanvasView::openAddMenu(std::optional<QPointF> scenePos) {
    pendingPort_.reset();
    popup_->setAllowedTypes({});
    if (scenePos) {
        addPos_ = *scenePos;
    } else {
        const QPoint local = viewport()->mapFromGlobal(QCursor::pos());
        addPos_ = viewport()->rect().contains(local) ? mapToScene(local)
                                                     : mapToScene(viewport()->rect().center());
    }
    popup_->popupAt(viewport()->mapToGlobal(mapFromScene(addPos_)));
}

void NodeCanvasView::fitRect(QRectF r) {
    if (r.isEmpty()) r = QRectF(-200, -150, 400, 300);
    r.adjust(-60, -60, 60, 60);
    fitInView(r, Qt::KeepAspectRatio);
    if (zoom() > 1.25) {  // do not blow a single small node up
        const double f = 1.25 / zoom();
        scale(f, f);
        centerOn(r.center());
    }
}

void NodeCanvasView::frameAll() {
    QRectF r;
    for (QGraphicsItem* it : scene_->items())
        if (it->type() == NodeItem::Type) r = r.united(it->sceneBoundingRect());
    fitRect(r);
}

void NodeCanvasView::frameSelected() {
    QRectF r;
    for (QGraphicsItem* it : scene_->selectedItems()) r = r.united(it->sceneBoundingRect());
    if (r.isEmpty())
        frameAll();
    else
        fitRect(r);
}

void NodeCanvasView::deleteSelection() {
    doc_->removeItems(scene_->selectedNodeIds(), scene_->selectedWires());
}

void NodeCanvasView::copySelection() {
    std::vector<std::string> ids;
    for (const auto& id : scene_->selectedNodeIds()) ids.push_back(id.toStdString());
    if (ids.empty()) return;
    const QString json = bundleToJson(bundleFromGraph(doc_->graph(), ids));
    auto* mime = new QMimeData;
    mime->setText(json);
    mime->setData(kClipboardMime, json.toUtf8());
    QApplication::clipboard()->setMimeData(mime);
    Q_EMIT statusMessage(tr("Copied %1 node(s)").arg(ids.size()));
}

void NodeCanvasView::cutSelection() {
    copySelection();
    deleteSelection();
}

void NodeCanvasView::pasteClipboard() {
    const QMimeData* mime = QApplication::clipboard()->mimeData();
    if (!mime) return;
    const QString json = mime->hasFormat(kClipboardMime) ? QString::fromUtf8(mime->data(kClipboardMime))
                                                         : mime->text();
    // Place the pasted nodes under the cursor when it is over the canvas, else offset them.
    QPointF offset(40, 40);
    const QPoint local = viewport()->mapFromGlobal(QCursor::pos());
    try {
        NodeBundle b = bundleFromJson(json);
        if (!b.nodes.empty() && viewport()->rect().contains(local)) {
            QPointF tl(b.nodes.front().meta.x, b.nodes.front().meta.y);
            for (const auto& n : b.nodes) tl = QPointF(std::min(tl.x(), n.meta.x), std::min(tl.y(), n.meta.y));
            offset = mapToScene(local) - tl;
        }
    } catch (const ClipboardError&) {
    }
    QString error;
    const QStringList ids = doc_->paste(json, offset, &error);
    if (!error.isEmpty()) Q_EMIT statusMessage(tr("Cannot paste: %1").arg(error));
    if (!ids.isEmpty()) scene_->selectNodes(ids);
}

void NodeCanvasView::duplicateSelection() {
    const QStringList ids = doc_->duplicate(scene_->selectedNodeIds());
    if (!ids.isEmpty()) scene_->selectNodes(ids);
}

void NodeCanvasView::toggleMuteSelection() { doc_->toggleMuted(scene_->selectedNodeIds()); }

double NodeCanvasView::zoom() const { return transform().m11(); }

void NodeCanvasView::zoomBy(double factor) {
    const double z = zoom() * factor;
    if (z < 0.1 || z > 4.0) return;
    scale(factor, factor);
}

bool NodeCanvasView::event(QEvent* e) {
    if (e->type() == QEvent::KeyPress) {
        auto* ke = static_cast<QKeyEvent*>(e);
        if (ke->key() == Qt::Key_Tab && ke->modifiers() == Qt::NoModifier) {
            openAddMenu();
            return true;
        }
    }
    return QGraphicsView::event(e);
}

void NodeCanvasView::keyPressEvent(QKeyEvent* e) {
    const auto mods = e->modifiers();
    const bool ctrl = mods & Qt::ControlModifier;
    switch (e->key()) {
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
        deleteSelection();
        return;
    case Qt::Key_X:  // Blender: X deletes; Ctrl+X cuts
        if (ctrl)
            cutSelection();
        else
            deleteSelection();
        return;
    case Qt::Key_C:
        if (ctrl) {
            copySelection();
            return;
        }
        break;
    case Qt::Key_V:
        if (ctrl) {
            pasteClipboard();
            return;
        }
        break;
    case Qt::Key_D:
        if (ctrl || (mods & Qt::ShiftModifier)) {
            duplicateSelection();
            return;
        }
        break;
    case Qt::Key_M:
        toggleMuteSelection();
        return;
    case Qt::Key_F:
        frameSelected();
        return;
    case Qt::Key_Home:
        frameAll();
        return;
    case Qt::Key_A:
        if (ctrl) {
            for (QGraphicsItem* it : scene_->items())
                if (it->type() == NodeItem::Type) it->setSelected(true);
            return;
        }
        if (mods & Qt::ShiftModifier) {
            openAddMenu();
            return;
        }
        break;
    case Qt::Key_Plus:
    case Qt::Key_Equal:
        zoomBy(1.2);
        return;
    case Qt::Key_Minus:
        zoomBy(1 / 1.2);
        return;
    default:
        break;
    }
    QGraphicsView::keyPressEvent(e);
}

void NodeCanvasView::wheelEvent(QWheelEvent* e) {
    const double steps = e->angleDelta().y() / 120.0;
    if (steps != 0) zoomBy(std::pow(1.15, steps));
    e->accept();
}

void NodeCanvasView::mousePressEvent(QMouseEvent* e) {
    if (e->button() == Qt::MiddleButton ||
        (e->button() == Qt::LeftButton && (e->modifiers() & Qt::AltModifier))) {
        panning_ = true;
        panLast_ = e->position().toPoint();
        setCursor(Qt::ClosedHandCursor);
        e->accept();
        return;
    }
    QGraphicsView::mousePressEvent(e);
}

void NodeCanvasView::mouseMoveEvent(QMouseEvent* e) {
    if (panning_) {
        const QPoint d = e->position().toPoint() - panLast_;
        panLast_ = e->position().toPoint();
        horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
        verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
        e->accept();
        return;
    }
    QGraphicsView::mouseMoveEvent(e);
}

void NodeCanvasView::mouseReleaseEvent(QMouseEvent* e) {
    if (panning_) {
        panning_ = false;
        unsetCursor();
        e->accept();
        return;
    }
    QGraphicsView::mouseReleaseEvent(e);
}

void NodeCanvasView::contextMenuEvent(QContextMenuEvent* e) {
    const QPointF sp = mapToScene(e->pos());
    QGraphicsItem* hit = nullptr;
    for (QGraphicsItem* it : scene_->items(sp)) {
        if (it->type() == NodeItem::Type || it->type() == WireItem::Type) {
            hit = it;
            break;
        }
        if (it->parentItem() && it->parentItem()->type() == NodeItem::Type) {
            hit = it->parentItem();
            break;
        }
    }
    if (!hit) {
        openAddMenu(sp);
        return;
    }
    if (!hit->isSelected()) {
        scene_->clearSelection();
        hit->setSelected(true);
    }
    QMenu menu(this);
    if (hit->type() == NodeItem::Type) {
        menu.addAction(tr("Mute / unmute"), this, &NodeCanvasView::toggleMuteSelection);
        menu.addAction(tr("Duplicate"), this, &NodeCanvasView::duplicateSelection);
        menu.addAction(tr("Copy"), this, &NodeCanvasView::copySelection);
        menu.addSeparator();
        menu.addAction(tr("Delete"), this, &NodeCanvasView::deleteSelection);
    } else {
        menu.addAction(tr("Delete wire"), this, &NodeCanvasView::deleteSelection);
    }
    menu.exec(e->globalPos());
}

void NodeCanvasView::drawBackground(QPainter* p, const QRectF& rect) {
    p->fillRect(rect, QColor(0x1d, 0x1e, 0x22));
    const double step = 25.0;
    const double left = std::floor(rect.left() / step) * step;
    const double top = std::floor(rect.top() / step) * step;
    QPen minor(QColor(0x28, 0x29, 0x2e), 0);
    QPen major(QColor(0x32, 0x33, 0x3a), 0);
    for (double x = left; x < rect.right(); x += step) {
        p->setPen(std::fmod(std::abs(x), step * 5) < 0.5 ? major : minor);
        p->drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()));
    }
    for (double y = top; y < rect.bottom(); y += step) {
        p->setPen(std::fmod(std::abs(y), step * 5) < 0.5 ? major : minor);
        p->drawLine(QPointF(rect.left(), y), QPointF(rect.right(), y));
    }
    if (doc_->graph().nodes().empty()) {
        p->save();
        p->resetTransform();
        p->setPen(QColor(0x90, 0x90, 0x98));
        p->drawText(viewport()->rect(), Qt::AlignCenter,
                    tr("Empty graph — press Tab or right-click to add a node"));
        p->restore();
    }
}

}  // namespace pyro::editor
