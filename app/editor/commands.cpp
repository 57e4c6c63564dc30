#include "commands.h"

#include <algorithm>

#include "document.h"

namespace pyro::editor {

namespace {
QString q(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

// ---- InsertNodesCommand ------------------------------------------------------------------

InsertNodesCommand::InsertNodesCommand(Document* doc, std::vector<nodes::Node> nodes,
                                       std::vector<nodes::Connection> wires, const QString& text)
    : doc_(doc), nodes_(std::move(nodes)), wires_(std::move(wires)) {
    setText(text);
}

void InsertNodesCommand::redo() {
    auto& g = doc_->mutableGraph();
    for (const auto& n : nodes_) {
        g.insertNode(n);
        doc_->notifyNodeAdded(n.id);
    }
    replaced_.clear();
    for (const auto& w : wires_) {
        if (!g.canConnect(w).ok) continue;  // cannot happen for wires we built; stay safe
        if (auto old = g.connect(w)) {
            replaced_.push_back(*old);
            doc_->notifyConnectionRemoved(*old);
        }
        doc_->notifyConnectionAdded(w);
    }
}

void InsertNodesCommand::undo() {
    auto& g = doc_->mutableGraph();
    for (auto it = wires_.rbegin(); it != wires_.rend(); ++it) {
        if (g.disconnect(*it)) doc_->notifyConnectionRemoved(*it);
    }
    for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
        for (const auto& w : g.removeNode(it->id)) doc_->notifyConnectionRemoved(w);
        doc_->notifyNodeRemoved(it->id);
    }
    for (const auto& w : replaced_) {
        if (g.canConnect(w).ok) {
            g.connect(w);
            doc_->notifyConnectionAdded(w);
        }
    }
}

// ---- RemoveItemsCommand ------------------------------------------------------------------

RemoveItemsCommand::RemoveItemsCommand(Document* doc, std::vector<std::string> nodeIds,
                                       std::vector<nodes::Connection> wires)
    : doc_(doc), ids_(std::move(nodeIds)), explicitWires_(std::move(wires)) {
    const int n = int(ids_.size()), w = int(explicitWires_.size());
    if (n == 1 && w == 0)
        setText(QObject::tr("Delete %1").arg(q(ids_.front())));
    else if (n == 0 && w == 1)
        setText(QObject::tr("Delete wire"));
    else
        setText(QObject::tr("Delete %1 node(s), %2 wire(s)").arg(n).arg(w));
}

void RemoveItemsCommand::redo() {
    auto& g = doc_->mutableGraph();
    removed_.clear();
    removedWires_.clear();
    for (const auto& w : explicitWires_) {
        if (g.disconnect(w)) {
            removedWires_.push_back(w);
            doc_->notifyConnectionRemoved(w);
        }
    }
    // Remember nodes with their indices so undo restores the original order.
    for (const auto& id : ids_) {
        const auto idx = g.indexOf(id);
        if (idx == std::size_t(-1)) continue;
        removed_.emplace_back(idx, *g.findNode(id));
    }
    std::sort(removed_.begin(), removed_.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto it = removed_.rbegin(); it != removed_.rend(); ++it) {
        for (const auto& w : g.removeNode(it->second.id)) {
            removedWires_.push_back(w);
            doc_->notifyConnectionRemoved(w);
        }
        doc_->notifyNodeRemoved(it->second.id);
    }
}

void RemoveItemsCommand::undo() {
    auto& g = doc_->mutableGraph();
    for (const auto& [idx, node] : removed_) {
        g.insertNode(node, idx);
        doc_->notifyNodeAdded(node.id);
    }
    for (auto it = removedWires_.rbegin(); it != removedWires_.rend(); ++it) {
        if (g.canConnect(*it).ok) {
            g.connect(*it);
            doc_->notifyConnectionAdded(*it);
        }
    }
}

// ---- Connect / Disconnect ----------------------------------------------------------------

ConnectCommand::ConnectCommand(Document* doc, nodes::Connection c) : doc_(doc), c_(std::move(c)) {
    setText(QObject::tr("Connect %1.%2 to %3.%4")
                .arg(q(c_.fromNode), q(c_.fromPort), q(c_.toNode), q(c_.toPort)));
}

void ConnectCommand::redo() {
    replaced_ = doc_->mutableGraph().connect(c_);
    if (replaced_) doc_->notifyConnectionRemoved(*replaced_);
    doc_->notifyConnectionAdded(c_);
}

void ConnectCommand::undo() {
    auto& g = doc_->mutableGraph();
    if (g.disconnect(c_)) doc_->notifyConnectionRemoved(c_);
    if (replaced_ && g.canConnect(*replaced_).ok) {
        g.connect(*replaced_);
        doc_->notifyConnectionAdded(*replaced_);
    }
}

DisconnectCommand::DisconnectCommand(Document* doc, nodes::Connection c)
    : doc_(doc), c_(std::move(c)) {
    setText(QObject::tr("Disconnect %1.%2 from %3.%4")
                .arg(q(c_.fromNode), q(c_.fromPort), q(c_.toNode), q(c_.toPort)));
}

void DisconnectCommand::redo() {
    if (doc_->mutableGraph().disconnect(c_)) doc_->notifyConnectionRemoved(c_);
}

void DisconnectCommand::undo() {
    auto& g = doc_->mutableGraph();
    if (g.canConnect(c_).ok) {
        g.connect(c_);
        doc_->notifyConnectionAdded(c_);
    }
}

// ---- Move --------------------------------------------------------------------------------

MoveNodesCommand::MoveNodesCommand(Document* doc, std::map<std::string, Move> moves, int dragId)
    : doc_(doc), moves_(std::move(moves)), dragId_(dragId) {
    setText(moves_.size() == 1 ? QObject::tr("Move %1").arg(q(moves_.begin()->first))
                               : QObject::tr("Move %1 nodes").arg(moves_.size()));
}

void MoveNodesCommand::apply(bool forward) {
    auto& g = doc_->mutableGraph();
    for (const auto& [id, m] : moves_) {
        const nodes::Node* n = g.findNode(id);
        if (!n) continue;
        nodes::NodeMeta meta = n->meta;
        const QPointF p = forward ? m.to : m.from;
        meta.x = p.x();
        meta.y = p.y();
        g.setMeta(id, meta);
        doc_->notifyNodeMoved(id);
    }
}

void MoveNodesCommand::redo() { apply(true); }
void MoveNodesCommand::undo() { apply(false); }

bool MoveNodesCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const MoveNodesCommand*>(other);
    if (dragId_ == 0 || o->dragId_ != dragId_) return false;
    for (const auto& [id, m] : o->moves_) {
        auto it = moves_.find(id);
        if (it == moves_.end())
            moves_.emplace(id, m);
        else
            it->second.to = m.to;
    }
    return true;
}

// ---- SetParam ----------------------------------------------------------------------------

SetParamCommand::SetParamCommand(Document* doc, std::string nodeId, std::string param,
                                 nodes::ParamValue from, nodes::ParamValue to, int mergeId)
    : doc_(doc), node_(std::move(nodeId)), param_(std::move(param)), from_(std::move(from)),
      to_(std::move(to)), mergeId_(mergeId) {
    setText(QObject::tr("Set %1.%2").arg(q(node_), q(param_)));
}

void SetParamCommand::redo() {
    doc_->mutableGraph().setParam(node_, param_, to_);
    doc_->notifyParamChanged(node_, param_);
}

void SetParamCommand::undo() {
    doc_->mutableGraph().setParam(node_, param_, from_);
    doc_->notifyParamChanged(node_, param_);
}

bool SetParamCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const SetParamCommand*>(other);
    if (mergeId_ == 0 || o->mergeId_ != mergeId_ || o->node_ != node_ || o->param_ != param_)
        return false;
    to_ = o->to_;
    return true;
}

// ---- Mute --------------------------------------------------------------------------------

SetMutedCommand::SetMutedCommand(Document* doc, std::map<std::string, std::pair<bool, bool>> states)
    : doc_(doc), states_(std::move(states)) {
    const bool anyOn = std::any_of(states_.begin(), states_.end(),
                                   [](const auto& s) { return s.second.second; });
    setText(anyOn ? QObject::tr("Mute") : QObject::tr("Unmute"));
}

void SetMutedCommand::apply(bool forward) {
    auto& g = doc_->mutableGraph();
    for (const auto& [id, s] : states_) {
        if (!g.findNode(id)) continue;
        g.setMuted(id, forward ? s.second : s.first);
        doc_->notifyMutedChanged(id);
    }
}

void SetMutedCommand::redo() { apply(true); }
void SetMutedCommand::undo() { apply(false); }

// ---- Rename ------------------------------------------------------------------------------

RenameNodeCommand::RenameNodeCommand(Document* doc, std::string from, std::string to)
    : doc_(doc), from_(std::move(from)), to_(std::move(to)) {
    setText(QObject::tr("Rename %1 to %2").arg(q(from_), q(to_)));
}

void RenameNodeCommand::rename(const std::string& from, const std::string& to) {
    auto& g = doc_->mutableGraph();
    const std::size_t index = g.indexOf(from);
    if (index == std::size_t(-1)) return;
    nodes::Node node = *g.findNode(from);
    // Wires in their graph order, so single inputs get the same wire back.
    std::vector<nodes::Connection> wires;
    for (const auto& c : g.connections())
        if (c.fromNode == from || c.toNode == from) wires.push_back(c);
    for (const auto& w : g.removeNode(from)) doc_->notifyConnectionRemoved(w);
    doc_->notifyNodeRemoved(from);
    node.id = to;
    g.insertNode(node, index);
    doc_->notifyNodeAdded(to);
    for (auto c : wires) {
        if (c.fromNode == from) c.fromNode = to;
        if (c.toNode == from) c.toNode = to;
        if (g.canConnect(c).ok) {
            g.connect(c);
            doc_->notifyConnectionAdded(c);
        }
    }
}

void RenameNodeCommand::redo() { rename(from_, to_); }
void RenameNodeCommand::undo() { rename(to_, from_); }

RenameGraphCommand::RenameGraphCommand(Document* doc, std::string from, std::string to)
    : doc_(doc), from_(std::move(from)), to_(std::move(to)) {
    setText(QObject::tr("Rename to %1").arg(q(to_)));
}

void RenameGraphCommand::redo() {
    doc_->mutableGraph().name = to_;
    doc_->notifyGraphRenamed();
}

void RenameGraphCommand::undo() {
    doc_->mutableGraph().name = from_;
    doc_->notifyGraphRenamed();
}

}  // namespace pyro::editor
