// The undo commands of the editor. Each one changes the graph only through nodes::Graph and
// tells the Document, which emits the signals the views listen to.
//
// Law: undo gives back the graph exactly as it was before the command (graphToString byte for
// byte: node order and wire order included, since Output's layers input is drawn in wire
// order), and redo exactly as it was after. Commands that take wires away remember the index
// each had in Graph::connections() and put it back there (Graph::insertConnectionUnchecked).
// Each redo/undo holds a Document::ChangeBatch: one revalidation per execution.
#pragma once

#include <QPointF>
#include <QUndoCommand>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pyrograph/nodes/graph.h"

namespace pyro::editor {

class Document;

enum CommandId { kMoveCommandId = 1001, kSetParamCommandId = 1002 };

// One change to Graph::connections(), with the index the wire had (removed) or got (added).
struct WireEdit {
    bool added = false;
    std::size_t index = 0;
    nodes::Connection wire;
};

// Inserts complete nodes and wires (add node, paste, duplicate, add-and-connect).
class InsertNodesCommand : public QUndoCommand {
public:
    InsertNodesCommand(Document* doc, std::vector<nodes::Node> nodes,
                       std::vector<nodes::Connection> wires, const QString& text);
    void redo() override;
    void undo() override;

private:
    Document* doc_;
    std::vector<nodes::Node> nodes_;
    std::vector<nodes::Connection> wires_;
    // Filled by redo, in order: each wire added, and each single-input wire it replaced.
    std::vector<WireEdit> edits_;
};

// Removes nodes (with every wire touching them) and standalone wires.
class RemoveItemsCommand : public QUndoCommand {
public:
    RemoveItemsCommand(Document* doc, std::vector<std::string> nodeIds,
                       std::vector<nodes::Connection> wires);
    void redo() override;
    void undo() override;

private:
    Document* doc_;
    std::vector<std::string> ids_;
    std::vector<nodes::Connection> explicitWires_;
    // Filled by redo.
    struct RemovedNode {
        std::size_t index = 0;  // in Graph::nodes()
        nodes::Node node;
        // Wires removed with it and their indices in Graph::connections() (ascending), when it went.
        std::vector<nodes::Connection> wires;
        std::vector<std::size_t> wireIndices;
    };
    std::vector<WireEdit> removedWires_;  // the explicit wires, in removal order
    std::vector<RemovedNode> removed_;    // ascending index; removed in descending order
};

class ConnectCommand : public QUndoCommand {
public:
    ConnectCommand(Document* doc, nodes::Connection c);
    void redo() override;
    void undo() override;

private:
    Document* doc_;
    nodes::Connection c_;
    std::optional<nodes::Connection> replaced_;
    std::size_t replacedIndex_ = 0;
};

class DisconnectCommand : public QUndoCommand {
public:
    DisconnectCommand(Document* doc, nodes::Connection c);
    void redo() override;
    void undo() override;

private:
    Document* doc_;
    nodes::Connection c_;
    std::optional<std::size_t> index_;  // where it was, when redo removed it
};

class MoveNodesCommand : public QUndoCommand {
public:
    struct Move {
        QPointF from, to;
    };
    MoveNodesCommand(Document* doc, std::map<std::string, Move> moves, int dragId);
    void redo() override;
    void undo() override;
    int id() const override { return kMoveCommandId; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    void apply(bool forward);
    Document* doc_;
    std::map<std::string, Move> moves_;
    int dragId_;
};

class SetParamCommand : public QUndoCommand {
public:
    SetParamCommand(Document* doc, std::string nodeId, std::string param, nodes::ParamValue from,
                    nodes::ParamValue to, int mergeId);
    void redo() override;
    void undo() override;
    int id() const override { return kSetParamCommandId; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    Document* doc_;
    std::string node_, param_;
    nodes::ParamValue from_, to_;
    int mergeId_;
};

class SetMutedCommand : public QUndoCommand {
public:
    SetMutedCommand(Document* doc, std::map<std::string, std::pair<bool, bool>> states);
    void redo() override;
    void undo() override;

private:
    void apply(bool forward);
    Document* doc_;
    std::map<std::string, std::pair<bool, bool>> states_;  // id -> (before, after)
};

// Gives a node a new id (its name on the canvas, in layer names and in bake files). Done through
// the Graph API: remove, re-insert at the same index with the new id, re-attach its wires at the
// indices they had (so the wire order, e.g. the layers' draw order, does not change).
class RenameNodeCommand : public QUndoCommand {
public:
    RenameNodeCommand(Document* doc, std::string from, std::string to);
    void redo() override;
    void undo() override;

private:
    void rename(const std::string& from, const std::string& to);
    Document* doc_;
    std::string from_, to_;
};

class RenameGraphCommand : public QUndoCommand {
public:
    RenameGraphCommand(Document* doc, std::string from, std::string to);
    void redo() override;
    void undo() override;

private:
    Document* doc_;
    std::string from_, to_;
};

}  // namespace pyro::editor
