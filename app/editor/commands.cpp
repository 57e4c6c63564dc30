#include "commands.h"

#include <algorithm>
#include <set>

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
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    for (const auto& n : nodes_) {
        g.insertNode(n);
        doc_->notifyNodeAdded(n.id);
    }
    edits_.clear();
    for (const auto& w : wires_) {
        if (!g.canConnect(w).ok) continue;  // cannot happen for wires we built; stay safe
        std::size_t at = 0;
        if (auto old = g.connect(w, &at)) {
            edits_.push_back({false, at, *old});
            doc_->notifyConnectionRemoved(*old);
        }
        edits_.push_back({true, g.connections().size() - 1, w});
        doc_->notifyConnectionAdded(w);
    }
}

void InsertNodesCommand::undo() {
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    // Exactly the reverse of redo: each added wire is the last one when its turn comes, and
    // each replaced wire goes back to the index it had.
    for (auto it = edits_.rbegin(); it != edits_.rend(); ++it) {
        if (it->added) {
            if (g.disconnect(it->wire)) doc_->notifyConnectionRemoved(it->wire);
        } else {
            g.insertConnectionUnchecked(it->wire, it->index);
            doc_->notifyConnectionAdded(it->wire);
        }
    }
    for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
        if (!g.findNode(it->id)) continue;
        for (const auto& w : g.removeNode(it->id)) doc_->notifyConnectionRemoved(w);
        doc_->notifyNodeRemoved(it->id);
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
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    removed_.clear();
    removedWires_.clear();
    for (const auto& w : explicitWires_) {
        const std::size_t at = g.indexOfConnection(w);
        if (at == std::size_t(-1)) continue;
        g.disconnect(w);  // removes the first equal wire: the one at `at`
        removedWires_.push_back({false, at, w});
        doc_->notifyConnectionRemoved(w);
    }
    // Remember nodes with their indices so undo restores the original order.
    std::set<std::string> seen;
    for (const auto& id : ids_) {
        const auto idx = g.indexOf(id);
        if (idx == std::size_t(-1) || !seen.insert(id).second) continue;
        removed_.push_back({idx, *g.findNode(id), {}, {}});
    }
    std::sort(removed_.begin(), removed_.end(),
              [](const auto& a, const auto& b) { return a.index < b.index; });
    for (auto it = removed_.rbegin(); it != removed_.rend(); ++it) {
        it->wires = g.removeNode(it->node.id, &it->wireIndices);
        for (const auto& w : it->wires) doc_->notifyConnectionRemoved(w);
        doc_->notifyNodeRemoved(it->node.id);
    }
}

void RemoveItemsCommand::undo() {
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    // The reverse of redo: nodes in ascending index, each with its wires at their indices
    // (ascending, so every index is taken in the list as it was), then the explicit wires.
    for (const auto& r : removed_) {
        g.insertNode(r.node, r.index);
        doc_->notifyNodeAdded(r.node.id);
        for (std::size_t k = 0; k < r.wires.size(); ++k) {
            g.insertConnectionUnchecked(r.wires[k], r.wireIndices[k]);
            doc_->notifyConnectionAdded(r.wires[k]);
        }
    }
    for (auto it = removedWires_.rbegin(); it != removedWires_.rend(); ++it) {
        g.insertConnectionUnchecked(it->wire, it->index);
        doc_->notifyConnectionAdded(it->wire);
    }
}

// ---- Connect / Disconnect ----------------------------------------------------------------

ConnectCommand::ConnectCommand(Document* doc, nodes::Connection c) : doc_(doc), c_(std::move(c)) {
    setText(QObject::tr("Connect %1.%2 to %3.%4")
                .arg(q(c_.fromNode), q(c_.fromPort), q(c_.toNode), q(c_.toPort)));
}

void ConnectCommand::redo() {
    Document::ChangeBatch batch(doc_);
    replacedIndex_ = 0;
    replaced_ = doc_->mutableGraph().connect(c_, &replacedIndex_);
    if (replaced_) doc_->notifyConnectionRemoved(*replaced_);
    doc_->notifyConnectionAdded(c_);
}

void ConnectCommand::undo() {
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    if (g.disconnect(c_)) doc_->notifyConnectionRemoved(c_);
    if (replaced_) {
        g.insertConnectionUnchecked(*replaced_, replacedIndex_);
        doc_->notifyConnectionAdded(*replaced_);
    }
}

DisconnectCommand::DisconnectCommand(Document* doc, nodes::Connection c)
    : doc_(doc), c_(std::move(c)) {
    setText(QObject::tr("Disconnect %1.%2 from %3.%4")
                .arg(q(c_.fromNode), q(c_.fromPort), q(c_.toNode), q(c_.toPort)));
}

void DisconnectCommand::redo() {
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    index_.reset();
    const std::size_t at = g.indexOfConnection(c_);
    if (at == std::size_t(-1)) return;
    g.disconnect(c_);
    index_ = at;
    doc_->notifyConnectionRemoved(c_);
}

void DisconnectCommand::undo() {
    Document::ChangeBatch batch(doc_);
    if (!index_) return;
    doc_->mutableGraph().insertConnectionUnchecked(c_, *index_);
    doc_->notifyConnectionAdded(c_);
}

// ---- Move --------------------------------------------------------------------------------

MoveNodesCommand::MoveNodesCommand(Document* doc, std::map<std::string, Move> moves, int dragId)
    : doc_(doc), moves_(std::move(moves)), dragId_(dragId) {
    setText(moves_.size() == 1 ? QObject::tr("Move %1").arg(q(moves_.begin()->first))
                               : QObject::tr("Move %1 nodes").arg(moves_.size()));
}

void MoveNodesCommand::apply(bool forward) {
    Document::ChangeBatch batch(doc_);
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
    Document::ChangeBatch batch(doc_);
    doc_->mutableGraph().setParam(node_, param_, to_);
    doc_->notifyParamChanged(node_, param_);
}

void SetParamCommand::undo() {
    Document::ChangeBatch batch(doc_);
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
    Document::ChangeBatch batch(doc_);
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
    Document::ChangeBatch batch(doc_);
    auto& g = doc_->mutableGraph();
    const std::size_t index = g.indexOf(from);
    if (index == std::size_t(-1)) return;
    nodes::Node node = *g.findNode(from);
    // Its wires with the indices they had, so each goes back to its place under the new name.
    std::vector<std::size_t> at;
    std::vector<nodes::Connection> wires = g.removeNode(from, &at);
    for (const auto& w : wires) doc_->notifyConnectionRemoved(w);
    doc_->notifyNodeRemoved(from);
    node.id = to;
    g.insertNode(node, index);
    doc_->notifyNodeAdded(to);
    for (std::size_t k = 0; k < wires.size(); ++k) {
        nodes::Connection c = wires[k];
        if (c.fromNode == from) c.fromNode = to;
        if (c.toNode == from) c.toNode = to;
        g.insertConnectionUnchecked(c, at[k]);
        doc_->notifyConnectionAdded(c);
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
