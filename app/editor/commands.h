// The undo commands of the editor. Each one changes the graph only through nodes::Graph and
// tells the Document, which emits the signals the views listen to.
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
    std::vector<nodes::Connection> replaced_;  // single-input wires replaced by wires_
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
    std::vector<std::pair<std::size_t, nodes::Node>> removed_;  // ascending index
    std::vector<nodes::Connection> removedWires_;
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
};

class DisconnectCommand : public QUndoCommand {
public:
    DisconnectCommand(Document* doc, nodes::Connection c);
    void redo() override;
    void undo() override;

private:
    Document* doc_;
    nodes::Connection c_;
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
// the Graph API: remove, re-insert at the same index with the new id, re-attach its wires.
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
