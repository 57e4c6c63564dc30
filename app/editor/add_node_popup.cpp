#include "add_node_popup.h"

#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <map>

#include "pyrograph/nodes/declaration.h"

namespace pyro::editor {

namespace {
constexpr int kTypeRole = Qt::UserRole + 1;
constexpr int kSearchRole = Qt::UserRole + 2;
}  // namespace

AddNodePopup::AddNodePopup(QWidget* parent) : QFrame(parent, Qt::Popup) {
    setFrameShape(QFrame::StyledPanel);
    setObjectName("addNodePopup");
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(4, 4, 4, 4);
    auto* title = new QLabel(tr("Add node"), this);
    QFont f = title->font();
    f.setBold(true);
    title->setFont(f);
    lay->addWidget(title);
    search_ = new QLineEdit(this);
    search_->setPlaceholderText(tr("Search nodes…"));
    search_->setClearButtonEnabled(true);
    lay->addWidget(search_);
    tree_ = new QTreeWidget(this);
    tree_->setHeaderHidden(true);
    tree_->setRootIsDecorated(false);
    tree_->setMinimumSize(260, 320);
    lay->addWidget(tree_);

    connect(search_, &QLineEdit::textChanged, this, &AddNodePopup::applyFilter);
    connect(search_, &QLineEdit::returnPressed, this, &AddNodePopup::chooseCurrent);
    connect(tree_, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem* item) {
        const QString t = item->data(0, kTypeRole).toString();
        if (t.isEmpty()) return;
        hide();
        Q_EMIT typeChosen(t);
    });
    search_->installEventFilter(this);
    rebuild();
}

void AddNodePopup::setAllowedTypes(const std::set<std::string>& types) {
    allowed_ = types;
    rebuild();
}

void AddNodePopup::popupAt(const QPoint& globalPos) {
    search_->clear();
    applyFilter({});
    adjustSize();
    move(globalPos);
    show();
    raise();
    search_->setFocus(Qt::PopupFocusReason);
}

void AddNodePopup::rebuild() {
    tree_->clear();
    std::map<std::string, QTreeWidgetItem*> cats;
    std::vector<std::string> order;
    for (const auto& d : nodes::nodeTypes()) {
        if (!allowed_.empty() && !allowed_.count(d.type)) continue;
        auto it = cats.find(d.category);
        if (it == cats.end()) {
            auto* c = new QTreeWidgetItem(tree_, QStringList(QString::fromStdString(d.category)));
            c->setFlags(Qt::ItemIsEnabled);
            QFont f = c->font(0);
            f.setBold(true);
            c->setFont(0, f);
            it = cats.emplace(d.category, c).first;
        }
        auto* item = new QTreeWidgetItem(it->second, QStringList(QString::fromStdString(d.label)));
        item->setData(0, kTypeRole, QString::fromStdString(d.type));
        item->setData(0, kSearchRole,
                      QString::fromStdString(d.label + " " + d.type + " " + d.category + " " +
                                             d.description));
        item->setToolTip(0, QString::fromStdString(d.description));
    }
    tree_->expandAll();
    applyFilter(search_->text());
}

void AddNodePopup::applyFilter(const QString& text) {
    const QStringList words = text.split(' ', Qt::SkipEmptyParts);
    for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
        QTreeWidgetItem* cat = tree_->topLevelItem(i);
        bool any = false;
        for (int j = 0; j < cat->childCount(); ++j) {
            QTreeWidgetItem* leaf = cat->child(j);
            const QString hay = leaf->data(0, kSearchRole).toString();
            bool match = true;
            for (const auto& w : words) match = match && hay.contains(w, Qt::CaseInsensitive);
            leaf->setHidden(!match);
            any = any || match;
        }
        cat->setHidden(!any);
    }
    if (QTreeWidgetItem* first = firstVisibleLeaf()) tree_->setCurrentItem(first);
}

QTreeWidgetItem* AddNodePopup::firstVisibleLeaf() const {
    for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
        QTreeWidgetItem* cat = tree_->topLevelItem(i);
        if (cat->isHidden()) continue;
        for (int j = 0; j < cat->childCount(); ++j)
            if (!cat->child(j)->isHidden()) return cat->child(j);
    }
    return nullptr;
}

QStringList AddNodePopup::visibleTypes() const {
    QStringList out;
    for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
        QTreeWidgetItem* cat = tree_->topLevelItem(i);
        if (cat->isHidden()) continue;
        for (int j = 0; j < cat->childCount(); ++j)
            if (!cat->child(j)->isHidden()) out << cat->child(j)->data(0, kTypeRole).toString();
    }
    return out;
}

void AddNodePopup::chooseCurrent() {
    QTreeWidgetItem* item = tree_->currentItem();
    if (!item || item->isHidden() || item->data(0, kTypeRole).toString().isEmpty())
        item = firstVisibleLeaf();
    if (!item) return;
    const QString t = item->data(0, kTypeRole).toString();
    hide();
    Q_EMIT typeChosen(t);
}

bool AddNodePopup::eventFilter(QObject* watched, QEvent* event) {
    // Up/down in the search field move through the list, like Blender's search menu.
    if (watched == search_ && event->type() == QEvent::KeyPress) {
        auto* ke = static_cast<QKeyEvent*>(event);
        if (ke->key() == Qt::Key_Down || ke->key() == Qt::Key_Up) {
            QTreeWidgetItem* cur = tree_->currentItem();
            QTreeWidgetItem* next = cur;
            do {
                next = ke->key() == Qt::Key_Down ? tree_->itemBelow(next) : tree_->itemAbove(next);
            } while (next && next->data(0, kTypeRole).toString().isEmpty());
            if (next) tree_->setCurrentItem(next);
            return true;
        }
        if (ke->key() == Qt::Key_Escape) {
            hide();
            return true;
        }
    }
    return QFrame::eventFilter(watched, event);
}

}  // namespace pyro::editor
