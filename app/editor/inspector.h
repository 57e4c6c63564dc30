// The inspector: a form generated from the selected node's NodeDecl params. Sliders with spin
// boxes in the declared (soft) ranges and units, colour pickers, enum combos, checkboxes and
// Vec3 triples. Every edit is a Document::setParam (an undo command; slider drags merge).
#pragma once

#include <QScrollArea>
#include <QString>
#include <functional>
#include <map>
#include <string>

#include "pyrograph/nodes/declaration.h"

class QFormLayout;
class QLabel;
class QCheckBox;
class QLineEdit;
class QPushButton;

namespace pyro::editor {

class Document;

class Inspector : public QScrollArea {
    Q_OBJECT
public:
    explicit Inspector(Document* doc, QWidget* parent = nullptr);

    // Shows the node's parameters (empty id: the graph's name and its validation issues).
    void setNode(const QString& nodeId);
    QString nodeId() const { return node_; }

    // Slider mapping between the int slider and a declared soft range (public for tests).
    static constexpr int kSliderSteps = 1000;
    static int sliderFromValue(const nodes::ParamDecl& d, double v);
    static double valueFromSlider(const nodes::ParamDecl& d, int s);

private:
    void rebuild();
    void buildGraphPage();
    void refreshParam(const std::string& param);
    QWidget* makeEditor(const nodes::ParamDecl& d);
    QString tooltipFor(const nodes::ParamDecl& d) const;
    // The row's label turns bold while the value differs from its default, and right-clicking
    // the label or the row offers Reset to Default.
    void markDefaults(const nodes::ParamDecl& p, QLabel* label, QWidget* editor);
    void updateResetAll();  // "Reset All" is enabled while some parameter differs from its default

    Document* doc_;
    QString node_;
    QWidget* page_ = nullptr;
    QCheckBox* mute_ = nullptr;
    QPushButton* resetAll_ = nullptr;
    QLineEdit* graphName_ = nullptr;
    std::map<std::string, std::function<void()>> refreshers_;
};

}  // namespace pyro::editor
