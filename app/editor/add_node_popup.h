// The searchable add-node menu (Tab, right click, or a wire dropped on empty canvas).
#pragma once

#include <QFrame>
#include <QString>
#include <set>
#include <string>

class QLineEdit;
class QTreeWidget;
class QTreeWidgetItem;

namespace pyro::editor {

class AddNodePopup : public QFrame {
    Q_OBJECT
public:
    explicit AddNodePopup(QWidget* parent = nullptr);

    // Restricts the menu to these types (empty set = every type).
    void setAllowedTypes(const std::set<std::string>& types);
    // Shows the popup at a global position with the search field focused and cleared.
    void popupAt(const QPoint& globalPos);

    QLineEdit* searchField() const { return search_; }
    QTreeWidget* list() const { return tree_; }
    // Types currently listed (after the search filter), in menu order.
    QStringList visibleTypes() const;

Q_SIGNALS:
    void typeChosen(const QString& type);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void rebuild();
    void applyFilter(const QString& text);
    void chooseCurrent();
    QTreeWidgetItem* firstVisibleLeaf() const;

    QLineEdit* search_;
    QTreeWidget* tree_;
    std::set<std::string> allowed_;
};

}  // namespace pyro::editor
