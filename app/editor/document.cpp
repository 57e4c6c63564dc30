#include "document.h"

#include <atomic>
#include <cctype>
#include <set>

#include "clipboard.h"
#include "commands.h"
#include "pyrograph/nodes/preset.h"

namespace pyro::editor {

Document::Document(QObject* parent) : QObject(parent) {
    connect(&undo_, &QUndoStack::cleanChanged, this, [this](bool) {
        const bool d = isDirty();
        if (d != lastDirty_) {
            lastDirty_ = d;
            Q_EMIT dirtyChanged(d);
        }
    });
    revalidate();
}

Document::~Document() {
    // The stack's commands hold a pointer to us; drop them before the graph goes.
    undo_.clear();
}

void Document::setFilePath(const QString& path) {
    if (path == path_) return;
    path_ = path;
    Q_EMIT filePathChanged(path_);
}

void Document::setForcedDirty(bool dirty) {
    forcedDirty_ = dirty;
    const bool d = isDirty();
    if (d != lastDirty_) {
        lastDirty_ = d;
        Q_EMIT dirtyChanged(d);
    }
}

void Document::newGraph() { setGraph(nodes::Graph{}, QString()); }

void Document::setGraph(const nodes::Graph& graph, const QString& path) {
    undo_.clear();
    graph_ = graph;
    forcedDirty_ = false;
    undo_.setClean();
    setFilePath(path);
    ++revision_;
    revalidate();
    Q_EMIT graphReset();
    Q_EMIT graphChanged(true);
    setForcedDirty(false);
}

bool Document::load(const QString& path, QString* error) {
    try {
        nodes::Graph g = nodes::loadPresetFile(std::filesystem::path(path.toStdString()));
        setGraph(g, path);
        return true;
    } catch (const nodes::PresetError& e) {
        if (error) *error = QString::fromStdString(e.what());
    } catch (const std::exception& e) {
        if (error) *error = QStringLiteral("%1: %2").arg(path, QString::fromStdString(e.what()));
    }
    return false;
}

bool Document::save(const QString& path, QString* error) {
    try {
        nodes::savePresetFile(graph_, std::filesystem::path(path.toStdString()));
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
    setFilePath(path);
    undo_.setClean();
    setForcedDirty(false);
    return true;
}

int Document::nextMergeId() {
    static std::atomic<int> next{1};
    return next++;
}

// ---- Edits ---------------------------------------------------------------------------------

QString Document::addNode(const QString& type, QPointF pos) {
    const std::string t = type.toStdString();
    const nodes::NodeDecl* decl = nodes::findNodeType(t);
    if (!decl) return {};
    // Build the node on a scratch graph so the real one changes only inside the command.
    nodes::Graph scratch = graph_;
    const std::string id = scratch.addNode(t, {}, nodes::NodeMeta{pos.x(), pos.y(), false});
    nodes::Node node = *scratch.findNode(id);
    undo_.push(new InsertNodesCommand(this, {node}, {}, tr("Add %1").arg(toQ(decl->label))));
    return toQ(id);
}

QString Document::addNodeConnected(const QString& type, QPointF pos, const std::string& otherNode,
                                   const std::string& otherPort, bool otherIsOutput) {
    const std::string t = type.toStdString();
    const nodes::NodeDecl* decl = nodes::findNodeType(t);
    const nodes::Node* other = graph_.findNode(otherNode);
    if (!decl || !other) return {};
    nodes::Graph scratch = graph_;
    const std::string id = scratch.addNode(t, {}, nodes::NodeMeta{pos.x(), pos.y(), false});
    std::vector<nodes::Connection> wires;
    const auto& ports = otherIsOutput ? decl->inputs : decl->outputs;
    for (const auto& p : ports) {
        nodes::Connection c = otherIsOutput ? nodes::Connection{otherNode, otherPort, id, p.id}
                                            : nodes::Connection{id, p.id, otherNode, otherPort};
        if (scratch.canConnect(c).ok) {
            wires.push_back(c);
            break;
        }
    }
    nodes::Node node = *scratch.findNode(id);
    undo_.push(new InsertNodesCommand(this, {node}, wires,
                                      tr("Add %1 and connect").arg(toQ(decl->label))));
    return toQ(id);
}

void Document::removeNodes(const QStringList& ids) { removeItems(ids, {}); }

void Document::removeItems(const QStringList& nodeIds, const std::vector<nodes::Connection>& wires) {
    std::vector<std::string> ids;
    for (const auto& id : nodeIds)
        if (graph_.findNode(id.toStdString())) ids.push_back(id.toStdString());
    std::vector<nodes::Connection> ws;
    for (const auto& w : wires) {
        const auto& all = graph_.connections();
        if (std::find(all.begin(), all.end(), w) != all.end()) ws.push_back(w);
    }
    if (ids.empty() && ws.empty()) return;
    undo_.push(new RemoveItemsCommand(this, std::move(ids), std::move(ws)));
}

bool Document::connectPorts(const nodes::Connection& c, QString* reason) {
    const nodes::ConnectCheck check = graph_.canConnect(c);
    if (!check.ok) {
        if (reason) *reason = toQ(check.reason);
        return false;
    }
    const auto& all = graph_.connections();
    if (std::find(all.begin(), all.end(), c) != all.end()) {
        if (reason) *reason = tr("already connected");
        return false;
    }
    undo_.push(new ConnectCommand(this, c));
    return true;
}

bool Document::disconnectPorts(const nodes::Connection& c) {
    const auto& all = graph_.connections();
    if (std::find(all.begin(), all.end(), c) == all.end()) return false;
    undo_.push(new DisconnectCommand(this, c));
    return true;
}

void Document::moveNodes(const std::map<std::string, QPointF>& positions, int dragId) {
    std::map<std::string, MoveNodesCommand::Move> moves;
    for (const auto& [id, p] : positions) {
        const nodes::Node* n = graph_.findNode(id);
        if (!n) continue;
        const QPointF from(n->meta.x, n->meta.y);
        if (from == p) continue;
        moves.emplace(id, MoveNodesCommand::Move{from, p});
    }
    if (moves.empty()) return;
    undo_.push(new MoveNodesCommand(this, std::move(moves), dragId));
}

bool Document::setParam(const QString& nodeId, const QString& param, const nodes::ParamValue& value,
                        int mergeId, QString* reason) {
    auto fail = [&](const QString& why) {
        if (reason) *reason = why;
        return false;
    };
    const nodes::ParamCheck check = graph_.canSetParam(nodeId.toStdString(), param.toStdString(), value);
    if (!check.ok) return fail(toQ(check.reason));
    const nodes::Node* n = graph_.findNode(nodeId.toStdString());
    auto it = n->params.find(param.toStdString());
    if (it == n->params.end()) return fail(tr("node '%1': no value for param '%2'").arg(nodeId, param));
    // The command keeps the value as given: it must have the stored value's type exactly (a
    // whole number for a float param is refused here, not converted).
    if (it->second.index() != value.index())
        return fail(tr("node '%1', param '%2': expected a %3 value")
                        .arg(nodeId, param, QString::fromLatin1(nodes::paramTypeName(n->decl().param(it->first)->type))));
    if (it->second == value) return true;
    undo_.push(new SetParamCommand(this, n->id, it->first, it->second, value, mergeId));
    return true;
}

bool Document::isDefault(const QString& nodeId, const QString& param) const {
    const nodes::Node* n = graph_.findNode(nodeId.toStdString());
    const nodes::ParamDecl* d = n ? n->decl().param(param.toStdString()) : nullptr;
    if (!d) return false;
    const auto it = n->params.find(d->id);
    return it != n->params.end() && it->second == d->defaultValue;
}

int Document::setParams(const QString& nodeId, const std::vector<std::pair<QString, nodes::ParamValue>>& values,
                        const QString& text) {
    const nodes::Node* n = graph_.findNode(nodeId.toStdString());
    if (!n) return 0;
    std::vector<std::pair<QString, nodes::ParamValue>> changes;
    for (const auto& [param, value] : values) {
        const auto it = n->params.find(param.toStdString());
        if (it != n->params.end() && !(it->second == value)) changes.emplace_back(param, value);
    }
    if (changes.empty()) return 0;
    const ChangeBatch batch(this);  // its first execution revalidates once
    undo_.beginMacro(text);
    int changed = 0;
    for (const auto& [param, value] : changes) changed += setParam(nodeId, param, value) ? 1 : 0;
    undo_.endMacro();
    return changed;
}

int Document::resetParams(const QString& nodeId, const QStringList& params) {
    const nodes::Node* n = graph_.findNode(nodeId.toStdString());
    if (!n) return 0;
    std::vector<std::pair<QString, nodes::ParamValue>> defaults;
    QString label;
    for (const nodes::ParamDecl& d : n->decl().params)
        if ((params.isEmpty() || params.contains(toQ(d.id))) && !isDefault(nodeId, toQ(d.id))) {
            defaults.emplace_back(toQ(d.id), d.defaultValue);
            label = toQ(d.label);
        }
    return setParams(nodeId, defaults, defaults.size() == 1 ? tr("Reset %1").arg(label) : tr("Reset %1's parameters").arg(nodeId));
}

void Document::setMuted(const QStringList& ids, bool muted) {
    std::map<std::string, std::pair<bool, bool>> states;
    for (const auto& id : ids) {
        const nodes::Node* n = graph_.findNode(id.toStdString());
        if (n && n->muted != muted) states[n->id] = {n->muted, muted};
    }
    if (states.empty()) return;
    undo_.push(new SetMutedCommand(this, std::move(states)));
}

void Document::toggleMuted(const QStringList& ids) {
    bool allMuted = !ids.isEmpty();
    for (const auto& id : ids) {
        const nodes::Node* n = graph_.findNode(id.toStdString());
        if (n && !n->muted) allMuted = false;
    }
    setMuted(ids, !allMuted);
}

void Document::renameGraph(const QString& name) {
    const std::string to = name.toStdString();
    if (to == graph_.name) return;
    undo_.push(new RenameGraphCommand(this, graph_.name, to));
}

bool Document::renameNode(const QString& id, const QString& newId, QString* reason) {
    auto fail = [&](const QString& why) {
        if (reason) *reason = why;
        return false;
    };
    const std::string from = id.toStdString(), to = newId.trimmed().toStdString();
    if (!graph_.findNode(from)) return fail(tr("no node '%1'").arg(id));
    if (to == from) return true;
    if (to.empty()) return fail(tr("a name cannot be empty"));
    for (char ch : to)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
            return fail(tr("use letters, digits, '_' and '-' only"));
    if (graph_.findNode(to)) return fail(tr("'%1' is already taken").arg(newId.trimmed()));
    undo_.push(new RenameNodeCommand(this, from, to));
    return true;
}

QStringList Document::paste(const QString& clipboardJson, QPointF offset, QString* error) {
    NodeBundle b;
    try {
        b = bundleFromJson(clipboardJson);
    } catch (const ClipboardError& e) {
        if (error) *error = QString::fromStdString(e.what());
        return {};
    }
    if (b.nodes.empty()) return {};
    rebaseBundle(b, graph_, offset.x(), offset.y());
    QStringList ids;
    for (const auto& n : b.nodes) ids << toQ(n.id);
    undo_.push(new InsertNodesCommand(this, b.nodes, b.connections,
                                      tr("Paste %1 node(s)").arg(b.nodes.size())));
    return ids;
}

QStringList Document::duplicate(const QStringList& ids, QPointF offset) {
    std::vector<std::string> v;
    for (const auto& id : ids) v.push_back(id.toStdString());
    NodeBundle b = bundleFromGraph(graph_, v);
    if (b.nodes.empty()) return {};
    rebaseBundle(b, graph_, offset.x(), offset.y());
    QStringList out;
    for (const auto& n : b.nodes) out << toQ(n.id);
    undo_.push(new InsertNodesCommand(this, b.nodes, b.connections,
                                      tr("Duplicate %1 node(s)").arg(b.nodes.size())));
    return out;
}

// ---- Validation ----------------------------------------------------------------------------

std::vector<nodes::Issue> Document::issuesFor(const std::string& nodeId) const {
    std::vector<nodes::Issue> out;
    for (const auto& i : issues_)
        if (i.nodeId == nodeId) out.push_back(i);
    return out;
}

void Document::revalidate() {
    ++validations_;
    try {
        // compile() runs validate() and then each node's own checks (a zero axis, fractions over
        // 1) and the solver's: the badges and the status show every reason the graph would not run.
        issues_ = nodes::compile(graph_).issues;
    } catch (const std::exception& e) {
        issues_ = {nodes::Issue{nodes::Severity::Error, {}, {}, e.what()}};
    }
    Q_EMIT issuesChanged();
}

Document::ChangeBatch::ChangeBatch(Document* doc) : doc_(doc) { ++doc_->batchDepth_; }

Document::ChangeBatch::~ChangeBatch() {
    if (--doc_->batchDepth_ > 0 || !doc_->pendingChange_) return;
    const bool reset = doc_->pendingReset_;
    doc_->pendingChange_ = doc_->pendingReset_ = false;
    doc_->changed(reset);
}

void Document::changed(bool needsReset) {
    if (batchDepth_ > 0) {  // once, when the batch ends
        pendingChange_ = true;
        pendingReset_ = pendingReset_ || needsReset;
        return;
    }
    ++revision_;
    revalidate();
    Q_EMIT graphChanged(needsReset);
    const bool d = isDirty();
    if (d != lastDirty_) {
        lastDirty_ = d;
        Q_EMIT dirtyChanged(d);
    }
}

// ---- Notifications from commands -----------------------------------------------------------

void Document::notifyNodeAdded(const std::string& id) {
    Q_EMIT nodeAdded(toQ(id));
    changed(false);
}
void Document::notifyNodeRemoved(const std::string& id) {
    Q_EMIT nodeRemoved(toQ(id));
    changed(false);
}
void Document::notifyConnectionAdded(const nodes::Connection& c) {
    Q_EMIT connectionAdded(toQ(c.fromNode), toQ(c.fromPort), toQ(c.toNode), toQ(c.toPort));
    changed(false);
}
void Document::notifyConnectionRemoved(const nodes::Connection& c) {
    Q_EMIT connectionRemoved(toQ(c.fromNode), toQ(c.fromPort), toQ(c.toNode), toQ(c.toPort));
    changed(false);
}
void Document::notifyNodeMoved(const std::string& id) {
    Q_EMIT nodeMoved(toQ(id));
    ++revision_;  // positions do not affect validation or the simulation
    const bool d = isDirty();
    if (d != lastDirty_) {
        lastDirty_ = d;
        Q_EMIT dirtyChanged(d);
    }
}
void Document::notifyParamChanged(const std::string& id, const std::string& param) {
    Q_EMIT paramChanged(toQ(id), toQ(param));
    bool reset = false;
    if (const nodes::Node* n = graph_.findNode(id))
        if (const nodes::NodeDecl* d = nodes::findNodeType(n->type))
            if (const nodes::ParamDecl* p = d->param(param)) reset = p->requiresReset;
    changed(reset);
}
void Document::notifyMutedChanged(const std::string& id) {
    Q_EMIT mutedChanged(toQ(id));
    changed(false);
}
void Document::notifyGraphRenamed() {
    Q_EMIT graphRenamed();
    ++revision_;
}

}  // namespace pyro::editor
