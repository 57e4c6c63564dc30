// The editor's document: owns the headless nodes::Graph, the undo stack, the file path and
// the dirty state. Every edit is a QUndoCommand that changes the graph through its API; the
// views (canvas, inspector, viewport) only listen to the signals below.
#pragma once

#include <QObject>
#include <QPointF>
#include <QString>
#include <QStringList>
#include <QUndoStack>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/graph.h"

namespace pyro::editor {

class Document : public QObject {
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    const nodes::Graph& graph() const { return graph_; }
    QUndoStack* undoStack() { return &undo_; }

    QString filePath() const { return path_; }
    void setFilePath(const QString& path);
    bool isDirty() const { return !undo_.isClean() || forcedDirty_; }
    // Marks the document modified without an undoable edit (e.g. after crash recovery).
    void setForcedDirty(bool dirty);
    // Counts every change to the graph (for autosave: "changed since I last wrote?").
    quint64 revision() const { return revision_; }

    // ---- Whole-document operations (not undoable; they clear the undo stack) -------------
    void newGraph();
    void setGraph(const nodes::Graph& graph, const QString& path);
    // Loads `path`. On failure the current graph is untouched and *error holds the
    // PresetError text (file, JSON path, problem).
    bool load(const QString& path, QString* error);
    // Atomic save through nodes::savePresetFile. Marks clean on success.
    bool save(const QString& path, QString* error);

    // ---- Edits (each pushes one undo command) --------------------------------------------
    // Returns the new node id, or empty if the type is unknown.
    QString addNode(const QString& type, QPointF pos);
    void removeNodes(const QStringList& ids);
    // Removes nodes and wires in one undo step.
    void removeItems(const QStringList& nodeIds, const std::vector<nodes::Connection>& wires);
    // Connects after checking nodes::Graph::canConnect. On refusal returns false with reason.
    bool connectPorts(const nodes::Connection& c, QString* reason = nullptr);
    bool disconnectPorts(const nodes::Connection& c);
    // Moves nodes to new positions. Commands with the same non-zero dragId merge (one undo
    // step per drag).
    void moveNodes(const std::map<std::string, QPointF>& positions, int dragId);
    // Sets a parameter. Commands with the same non-zero mergeId on the same node+param merge
    // (one undo step per slider drag). Refuses (returns false with *reason, no undo step, graph
    // unchanged) an unknown node or param, a value of another type than the param's, and a
    // non-finite float, vec3 or colour (nodes::Graph::canSetParam): a preset cannot hold NaN
    // or Inf, so saving it would write a file that does not open again.
    bool setParam(const QString& nodeId, const QString& param, const nodes::ParamValue& value,
                  int mergeId = 0, QString* reason = nullptr);
    // Sets several parameters of one node as one undo step named `text` (a QUndoStack macro),
    // leaving out those that already hold their value; one revalidation for all of them. Each is
    // checked as setParam checks it. Returns how many changed (no undo step when none did).
    int setParams(const QString& nodeId, const std::vector<std::pair<QString, nodes::ParamValue>>& values,
                  const QString& text);
    // Sets the node's named parameters (every one when `params` is empty) back to their declared
    // defaults, as one undo step (a QUndoStack macro, "Reset …"). Parameters already at their
    // default, and names the node does not declare, are left out; returns how many changed.
    int resetParams(const QString& nodeId, const QStringList& params = {});
    // True when the node's parameter holds its declared default (false for an unknown one).
    bool isDefault(const QString& nodeId, const QString& param) const;
    // The viewport's camera, kept in the graph's editor metadata (saved with the next save or
    // autosave). View state, not an edit: no undo step, and the document stays as clean as it was.
    void setCamera(const nodes::ViewportCamera& camera) { graph_.camera = camera; }
    void setMuted(const QStringList& ids, bool muted);
    void toggleMuted(const QStringList& ids);
    void renameGraph(const QString& name);
    // Renames a node (its id). Refuses empty, malformed or taken ids with a reason.
    bool renameNode(const QString& id, const QString& newId, QString* reason = nullptr);
    // Pastes clipboard JSON (see clipboard.h) with positions shifted by offset. Returns new ids.
    QStringList paste(const QString& clipboardJson, QPointF offset, QString* error = nullptr);
    QStringList duplicate(const QStringList& ids, QPointF offset = {40, 40});
    // Adds a node of `type` and connects it to an existing port in one undo step (used when a
    // wire is dropped on empty canvas).
    QString addNodeConnected(const QString& type, QPointF pos, const std::string& otherNode,
                             const std::string& otherPort, bool otherIsOutput);

    // A fresh merge id for a drag or slider session.
    static int nextMergeId();

    // ---- Validation (cached, recomputed on change) ---------------------------------------
    const std::vector<nodes::Issue>& issues() const { return issues_; }
    std::vector<nodes::Issue> issuesFor(const std::string& nodeId) const;

    // How many times the graph has been validated (issues() recomputed, issuesChanged emitted).
    // One edit validates once however many nodes and wires it touches (see ChangeBatch).
    quint64 validationCount() const { return validations_; }

    // ---- Low-level mutators used by the undo commands (emit the signals) -----------------
    // While a ChangeBatch lives (every command's redo and undo holds one), the notify* calls
    // still emit their specific signals (nodeAdded, connectionRemoved, ...) at once, so views
    // add and remove their items as before; but the revision bump, the revalidation
    // (issuesChanged), graphChanged and dirtyChanged happen once, when the outermost batch
    // ends. Until then issues() describes the graph as it was before the batch.
    class ChangeBatch {
    public:
        explicit ChangeBatch(Document* doc);
        ~ChangeBatch();
        ChangeBatch(const ChangeBatch&) = delete;
        ChangeBatch& operator=(const ChangeBatch&) = delete;

    private:
        Document* doc_;
    };
    nodes::Graph& mutableGraph() { return graph_; }
    void notifyNodeAdded(const std::string& id);
    void notifyNodeRemoved(const std::string& id);
    void notifyConnectionAdded(const nodes::Connection& c);
    void notifyConnectionRemoved(const nodes::Connection& c);
    void notifyNodeMoved(const std::string& id);
    void notifyParamChanged(const std::string& id, const std::string& param);
    void notifyMutedChanged(const std::string& id);
    void notifyGraphRenamed();

    static QString toQ(const std::string& s) { return QString::fromStdString(s); }

Q_SIGNALS:
    // The whole graph was replaced (new/open/recovery): rebuild views, reset the simulation.
    void graphReset();
    void nodeAdded(const QString& id);
    void nodeRemoved(const QString& id);
    void connectionAdded(const QString& fromNode, const QString& fromPort, const QString& toNode,
                         const QString& toPort);
    void connectionRemoved(const QString& fromNode, const QString& fromPort,
                           const QString& toNode, const QString& toPort);
    void nodeMoved(const QString& id);
    void paramChanged(const QString& id, const QString& param);
    void mutedChanged(const QString& id);
    void graphRenamed();
    // Any change to the graph (after the specific signal). needsReset: a changed parameter
    // declares requiresReset, or the graph was replaced.
    void graphChanged(bool needsReset);
    void issuesChanged();
    void filePathChanged(const QString& path);
    void dirtyChanged(bool dirty);

private:
    void changed(bool needsReset);
    void revalidate();

    nodes::Graph graph_;
    QUndoStack undo_;
    QString path_;
    bool forcedDirty_ = false;
    bool lastDirty_ = false;
    quint64 revision_ = 0;
    std::vector<nodes::Issue> issues_;
    quint64 validations_ = 0;
    // ChangeBatch state: nesting depth, and the changes deferred to the end of the batch.
    int batchDepth_ = 0;
    bool pendingChange_ = false;
    bool pendingReset_ = false;
};

}  // namespace pyro::editor
