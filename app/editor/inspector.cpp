#include "inspector.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalBlocker>
#include <QSlider>
#include <QTimer>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <vector>

#include "document.h"
#include "pyrograph/nodes/graph.h"

namespace pyro::editor {

namespace {
QString q(const std::string& s) { return QString::fromStdString(s); }

bool useLog(const nodes::ParamDecl& d) { return d.logarithmic && d.softMin > 0 && d.softMax > d.softMin; }

int decimalsFor(const nodes::ParamDecl& d) {
    const double span = std::max(1e-9, d.softMax - d.softMin);
    const int dec = int(std::ceil(-std::log10(span / 1000.0)));
    return std::clamp(dec + 1, 2, 6);
}

QString unitSuffix(const nodes::ParamDecl& d) { return d.unit.empty() ? QString() : " " + q(d.unit); }

// Parameters whose useful values are too small for six decimals (a radiative cooling of 2e-11):
// their spin box writes and reads them in scientific notation.
bool needsScientific(const nodes::ParamDecl& d) {
    if (d.type != nodes::ParamType::Float) return false;
    const double def = std::fabs(std::get<double>(d.defaultValue));
    return d.softMax - d.softMin < 0.01 || (def > 0.0 && def < 1e-3);
}

// A QDoubleSpinBox that shows "2e-11" instead of "0.000000": four significant digits, any
// exponent, and it keeps the value exactly (no rounding to a number of decimals). Steps adapt to
// the value's magnitude (a tenth of its leading digit).
//
// With fixedDecimals >= 0 it shows that many decimals, as a plain QDoubleSpinBox would, except for
// a value those decimals would show as 0 (a valid 1e-9 component of a vector), which it writes in
// scientific notation; its steps are then the caller's.
class ScientificSpinBox : public QDoubleSpinBox {
public:
    explicit ScientificSpinBox(int fixedDecimals = -1) : fixedDecimals_(fixedDecimals) {
        setDecimals(323);  // Qt's most: the value is not rounded
        if (fixedDecimals_ < 0) setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    }
    QString textFromValue(double v) const override {
        if (fixedDecimals_ >= 0 && (v == 0.0 || std::fabs(v) >= 0.5 * std::pow(10.0, -fixedDecimals_)))
            return locale().toString(v, 'f', fixedDecimals_);
        return locale().toString(v, 'g', 4);
    }
    double valueFromText(const QString& text) const override {
        bool ok = false;
        const double v = locale().toDouble(strip(text), &ok);
        return ok ? v : value();
    }
    QValidator::State validate(QString& text, int&) const override {
        const QString t = strip(text);
        if (t.isEmpty() || t == QLatin1String("-") || t == QLatin1String("+")) return QValidator::Intermediate;
        bool ok = false;
        const double v = locale().toDouble(t, &ok);
        if (ok) return v >= minimum() && v <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
        // A number being typed: "1e", "1e-", "2." are on their way.
        static const QRegularExpression partial(QStringLiteral("^[+-]?(\\d+[.,]?\\d*|[.,]\\d*)([eE][+-]?\\d*)?$"));
        return partial.match(t).hasMatch() ? QValidator::Intermediate : QValidator::Invalid;
    }

private:
    int fixedDecimals_;
    QString strip(QString t) const {
        if (!prefix().isEmpty() && t.startsWith(prefix())) t.remove(0, prefix().size());
        if (!suffix().isEmpty() && t.endsWith(suffix())) t.chop(suffix().size());
        return t.trimmed();
    }
};

// A parameter's value as the inspector writes it in a menu or a tooltip: "0.08 m", "on",
// an option's label, "(0.4, 0.8, 0.3)".
QString valueText(const nodes::ParamDecl& d, const nodes::ParamValue& v) {
    auto triple = [](float a, float b, float c) {
        return QStringLiteral("(%1, %2, %3)").arg(QString::number(a, 'g', 4), QString::number(b, 'g', 4), QString::number(c, 'g', 4));
    };
    if (const auto* x = std::get_if<double>(&v)) return QString::number(*x, 'g', 6) + unitSuffix(d);
    if (const auto* i = std::get_if<long long>(&v)) return QString::number(*i) + unitSuffix(d);
    if (const auto* b = std::get_if<bool>(&v)) return *b ? Inspector::tr("on") : Inspector::tr("off");
    if (const auto* e = std::get_if<std::string>(&v)) {
        for (const auto& o : d.options)
            if (o.id == *e) return q(o.label);
        return q(*e);
    }
    if (const auto* c = std::get_if<nodes::Color>(&v)) return triple(c->r, c->g, c->b);
    if (const auto* w = std::get_if<pyro::Vec3>(&v)) return triple(w->x, w->y, w->z) + unitSuffix(d);
    return {};
}

QString swatchStyle(const nodes::Color& c) {
    auto to8 = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
    return QStringLiteral("background-color: rgb(%1,%2,%3); border: 1px solid #222; min-width: 40px;")
        .arg(to8(c.r)).arg(to8(c.g)).arg(to8(c.b));
}
}  // namespace

int Inspector::sliderFromValue(const nodes::ParamDecl& d, double v) {
    double t;
    if (useLog(d))
        t = (std::log(std::max(v, d.softMin)) - std::log(d.softMin)) / (std::log(d.softMax) - std::log(d.softMin));
    else
        t = d.softMax > d.softMin ? (v - d.softMin) / (d.softMax - d.softMin) : 0.0;
    return int(std::lround(std::clamp(t, 0.0, 1.0) * kSliderSteps));
}

double Inspector::valueFromSlider(const nodes::ParamDecl& d, int s) {
    const double t = double(s) / kSliderSteps;
    if (useLog(d)) return std::exp(std::log(d.softMin) + t * (std::log(d.softMax) - std::log(d.softMin)));
    return d.softMin + t * (d.softMax - d.softMin);
}

Inspector::Inspector(Document* doc, QWidget* parent) : QScrollArea(parent), doc_(doc) {
    setObjectName("inspector");
    setWidgetResizable(true);
    setMinimumWidth(420);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    connect(doc_, &Document::paramChanged, this, [this](const QString& id, const QString& param) {
        if (id != node_) return;
        refreshParam(param.toStdString());
        updateResetAll();
    });
    connect(doc_, &Document::mutedChanged, this, [this](const QString& id) {
        if (id == node_ && mute_) {
            QSignalBlocker b(mute_);
            if (const nodes::Node* n = doc_->graph().findNode(id.toStdString())) mute_->setChecked(n->muted);
        }
    });
    connect(doc_, &Document::nodeRemoved, this, [this](const QString& id) {
        if (id == node_) setNode({});
    });
    connect(doc_, &Document::graphReset, this, [this] { setNode({}); });
    connect(doc_, &Document::graphRenamed, this, [this] {
        if (graphName_) {
            QSignalBlocker b(graphName_);
            graphName_->setText(q(doc_->graph().name));
        }
    });
    connect(doc_, &Document::issuesChanged, this, [this] {
        if (node_.isEmpty()) rebuild();
    });
    rebuild();
}

void Inspector::setNode(const QString& nodeId) {
    if (nodeId == node_ && page_) return;
    node_ = nodeId;
    rebuild();
}

QString Inspector::tooltipFor(const nodes::ParamDecl& d) const {
    QString t = d.tooltip.empty() ? q(d.label) : q(d.tooltip);
    if (d.type == nodes::ParamType::Float || d.type == nodes::ParamType::Int || d.type == nodes::ParamType::Vec3)
        t += tr("\nRange: %1 to %2%3 (slider %4 to %5)")
                 .arg(QString::number(d.min, 'g', 12), QString::number(d.max, 'g', 12), unitSuffix(d),
                      QString::number(d.softMin, 'g', 12), QString::number(d.softMax, 'g', 12));
    if (d.requiresReset) t += tr("\nChanging this restarts the simulation.");
    t += tr("\nId: %1").arg(q(d.id));
    return t;
}

void Inspector::rebuild() {
    refreshers_.clear();
    mute_ = nullptr;
    resetAll_ = nullptr;
    graphName_ = nullptr;
    // The old page may be the sender of the signal that got us here: delete it later.
    if (QWidget* old = takeWidget()) old->deleteLater();
    page_ = new QWidget;
    setWidget(page_);
    const nodes::Node* n = node_.isEmpty() ? nullptr : doc_->graph().findNode(node_.toStdString());
    if (!n) {
        node_.clear();
        buildGraphPage();
        return;
    }
    const nodes::NodeDecl* decl = nodes::findNodeType(n->type);
    auto* outer = new QVBoxLayout(page_);
    auto* title = new QLabel(QStringLiteral("<b>%1</b> <span style='color:gray'>%2</span>")
                                 .arg(decl ? q(decl->label) : q(n->type), node_));
    outer->addWidget(title);
    if (decl && !decl->description.empty()) {
        auto* desc = new QLabel(q(decl->description));
        desc->setWordWrap(true);
        desc->setStyleSheet("color: #a0a0a8;");
        outer->addWidget(desc);
    }
    auto* nameRow = new QFormLayout;
    auto* nameEdit = new QLineEdit(node_);
    nameEdit->setObjectName("nodeName");
    nameEdit->setToolTip(tr("The node's name: shown on the canvas, used for render layer names and bake files"));
    connect(nameEdit, &QLineEdit::editingFinished, this, [this, nameEdit] {
        const QString newId = nameEdit->text().trimmed();
        if (newId == node_) return;
        QString reason;
        const QString old = node_;
        if (!doc_->renameNode(old, newId, &reason)) {
            nameEdit->setText(old);
            nameEdit->setToolTip(tr("Not renamed: %1").arg(reason));
            return;
        }
        QTimer::singleShot(0, this, [this, newId] { setNode(newId); });
    });
    nameRow->addRow(tr("Name"), nameEdit);
    outer->addLayout(nameRow);
    mute_ = new QCheckBox(tr("Muted (bypassed)"));
    mute_->setObjectName("mute");
    mute_->setChecked(n->muted);
    connect(mute_, &QCheckBox::toggled, this, [this](bool on) { doc_->setMuted({node_}, on); });
    auto* muteRow = new QHBoxLayout;
    muteRow->addWidget(mute_);
    muteRow->addStretch(1);
    if (decl && !decl->params.empty()) {
        resetAll_ = new QPushButton(tr("Reset All"));
        resetAll_->setObjectName("resetAllParams");
        resetAll_->setToolTip(tr("Sets every parameter of this node back to its default, in one undo step. The "
                                 "parameters in bold differ from their defaults; right-click one to reset it alone."));
        connect(resetAll_, &QPushButton::clicked, this, [this] { doc_->resetParams(node_); });
        muteRow->addWidget(resetAll_);
    }
    outer->addLayout(muteRow);
    for (const auto& issue : doc_->issuesFor(n->id)) {
        auto* l = new QLabel((issue.severity == nodes::Severity::Error ? tr("⚠ Error: ") : tr("⚠ Warning: ")) +
                             q(issue.message));
        l->setWordWrap(true);
        l->setStyleSheet(issue.severity == nodes::Severity::Error ? "color: #ff7070;" : "color: #e8b020;");
        outer->addWidget(l);
    }
    // The parameters in their declared sections: the untitled first one, then each group under a
    // header that folds it (remembered per node type and group).
    QFormLayout* form = nullptr;
    QString section;
    std::vector<QLabel*> labels;  // one width for all, so the sections' columns line up
    auto startSection = [&](const QString& group) {
        auto* body = new QWidget;
        form = new QFormLayout(body);
        form->setContentsMargins(0, 0, 0, 0);
        form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
        section = group;
        if (!group.isEmpty()) {
            auto* header = new QToolButton;
            header->setObjectName(QStringLiteral("inspectorGroup_") + group);
            header->setText(group);
            header->setCheckable(true);
            header->setAutoRaise(true);
            header->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
            header->setStyleSheet(QStringLiteral("font-weight: bold;"));
            const QString key = QStringLiteral("inspector/collapsed/%1/%2").arg(q(n->type), group);
            const bool open = !QSettings().value(key, false).toBool();
            header->setChecked(open);
            header->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
            header->setToolTip(tr("Show or hide the %1 parameters").arg(group));
            body->setVisible(open);
            connect(header, &QToolButton::toggled, body, [header, body, key](bool shown) {
                body->setVisible(shown);
                header->setArrowType(shown ? Qt::DownArrow : Qt::RightArrow);
                QSettings().setValue(key, !shown);
            });
            outer->addWidget(header);
        }
        outer->addWidget(body);
    };
    if (decl) {
        for (const auto& p : decl->params) {
            if (!form || q(p.group) != section) startSection(q(p.group));
            auto* label = new QLabel(p.unit.empty() ? q(p.label) : QStringLiteral("%1 (%2)").arg(q(p.label), q(p.unit)));
            label->setObjectName(QStringLiteral("paramLabel_") + q(p.id));
            label->setToolTip(tooltipFor(p));
            QWidget* editor = makeEditor(p);
            editor->setToolTip(tooltipFor(p));
            for (QWidget* child : editor->findChildren<QWidget*>())
                if (child->toolTip().isEmpty()) child->setToolTip(tooltipFor(p));
            form->addRow(label, editor);
            labels.push_back(label);
            markDefaults(p, label, editor);
        }
    }
    // One width for the labels, bold ones included (a label turns bold when its value is edited).
    int labelWidth = 0;
    for (QLabel* l : labels) {
        QFont bold = l->font();
        bold.setBold(true);
        labelWidth = std::max({labelWidth, l->sizeHint().width(),
                               QFontMetrics(bold).horizontalAdvance(l->text()) + l->sizeHint().width() -
                                   QFontMetrics(l->font()).horizontalAdvance(l->text())});
    }
    for (QLabel* l : labels) l->setMinimumWidth(labelWidth);
    updateResetAll();
    outer->addStretch(1);
}

void Inspector::markDefaults(const nodes::ParamDecl& p, QLabel* label, QWidget* editor) {
    const QString pid = q(p.id), tip = tooltipFor(p), def = valueText(p, p.defaultValue);
    // A parameter that differs from its default has a bold label that says so.
    auto mark = [this, label, pid, tip, def] {
        const bool changed = !doc_->isDefault(node_, pid);
        QFont f = label->font();
        f.setBold(changed);
        label->setFont(f);
        label->setToolTip(changed ? tip + tr("\nChanged from its default, %1: right-click to reset it.").arg(def) : tip);
    };
    mark();
    std::function<void()>& refresh = refreshers_[p.id];
    refresh = [previous = refresh, mark] {
        if (previous) previous();
        mark();
    };
    // Right-click on the label, or on the row where its widgets have no menu of their own (a
    // slider, a swatch): Reset to Default.
    for (QWidget* w : {static_cast<QWidget*>(label), editor}) {
        w->setContextMenuPolicy(Qt::CustomContextMenu);
        connect(w, &QWidget::customContextMenuRequested, this, [this, w, pid, def](QPoint at) {
            QMenu menu;
            menu.setObjectName("paramMenu");
            QAction* reset = menu.addAction(tr("Reset to Default (%1)").arg(def));
            reset->setObjectName("resetParam");
            reset->setEnabled(!doc_->isDefault(node_, pid));
            if (menu.exec(w->mapToGlobal(at)) == reset) doc_->resetParams(node_, {pid});
        });
    }
}

void Inspector::updateResetAll() {
    if (!resetAll_) return;
    const nodes::Node* n = doc_->graph().findNode(node_.toStdString());
    bool any = false;
    if (n)
        for (const auto& d : n->decl().params) any = any || !doc_->isDefault(node_, q(d.id));
    resetAll_->setEnabled(any);
}

void Inspector::buildGraphPage() {
    auto* outer = new QVBoxLayout(page_);
    outer->addWidget(new QLabel(tr("<b>Graph</b>")));
    auto* form = new QFormLayout;
    graphName_ = new QLineEdit(q(doc_->graph().name));
    graphName_->setObjectName("graphName");
    connect(graphName_, &QLineEdit::editingFinished, this, [this] { doc_->renameGraph(graphName_->text()); });
    form->addRow(tr("Name"), graphName_);
    outer->addLayout(form);
    auto* hint = new QLabel(tr("Select a node to edit its parameters. Tab or right-click on the canvas adds nodes."));
    hint->setWordWrap(true);
    hint->setStyleSheet("color: #a0a0a8;");
    outer->addWidget(hint);
    const auto& issues = doc_->issues();
    if (!issues.empty()) {
        outer->addWidget(new QLabel(tr("<b>Problems</b>")));
        for (const auto& i : issues) {
            auto* l = new QLabel(q(i.toString()));
            l->setWordWrap(true);
            l->setStyleSheet(i.severity == nodes::Severity::Error ? "color: #ff7070;" : "color: #e8b020;");
            outer->addWidget(l);
        }
    }
    outer->addStretch(1);
}

void Inspector::refreshParam(const std::string& param) {
    auto it = refreshers_.find(param);
    if (it != refreshers_.end()) it->second();
}

QWidget* Inspector::makeEditor(const nodes::ParamDecl& d) {
    const std::string nodeId = node_.toStdString();
    const QString pid = q(d.id);
    auto current = [this, nodeId, id = d.id]() -> nodes::ParamValue {
        const nodes::Node* n = doc_->graph().findNode(nodeId);
        if (!n) return {};
        auto it = n->params.find(id);
        return it == n->params.end() ? nodes::ParamValue{} : it->second;
    };
    auto set = [this, pid](const nodes::ParamValue& v, int merge) { doc_->setParam(node_, pid, v, merge); };

    switch (d.type) {
    case nodes::ParamType::Float:
    case nodes::ParamType::Int: {
        const bool isInt = d.type == nodes::ParamType::Int;
        auto* w = new QWidget;
        auto* h = new QHBoxLayout(w);
        h->setContentsMargins(0, 0, 0, 0);
        auto* slider = new QSlider(Qt::Horizontal);
        slider->setObjectName("slider_" + pid);
        slider->setRange(0, kSliderSteps);
        QAbstractSpinBox* spinBase = nullptr;
        QDoubleSpinBox* dspin = nullptr;
        QSpinBox* ispin = nullptr;
        // QSpinBox holds an int: an integer parameter declared beyond its range (a seed, up to
        // 2^53 - 1) is edited in a QDoubleSpinBox without decimals, whose double holds every
        // integer of that range exactly.
        if (isInt && d.min >= double(INT_MIN) && d.max <= double(INT_MAX)) {
            ispin = new QSpinBox;
            ispin->setRange(int(d.min), int(d.max));
            ispin->setSuffix(unitSuffix(d));
            spinBase = ispin;
        } else {
            dspin = needsScientific(d) ? new ScientificSpinBox : new QDoubleSpinBox;
            if (!needsScientific(d)) dspin->setDecimals(isInt ? 0 : decimalsFor(d));
            dspin->setRange(d.min, d.max);
            dspin->setSingleStep(isInt ? 1.0 : (d.softMax - d.softMin) / 100.0);
            dspin->setSuffix(unitSuffix(d));
            spinBase = dspin;
        }
        spinBase->setObjectName("param_" + pid);
        spinBase->setKeyboardTracking(false);
        spinBase->setMinimumWidth(96);
        h->addWidget(slider, 1);
        h->addWidget(spinBase);
        auto refresh = [=] {
            const nodes::ParamValue v = current();
            double x = 0;
            if (auto* f = std::get_if<double>(&v)) x = *f;
            if (auto* i = std::get_if<long long>(&v)) x = double(*i);
            QSignalBlocker b1(slider);
            slider->setValue(sliderFromValue(d, x));
            if (ispin) {
                QSignalBlocker b2(ispin);
                ispin->setValue(int(std::clamp(x, double(INT_MIN), double(INT_MAX))));  // the model may hold an out-of-range value
            } else {
                QSignalBlocker b2(dspin);
                dspin->setValue(x);
            }
        };
        refresh();
        refreshers_[d.id] = refresh;
        auto mergeId = std::make_shared<int>(0);
        connect(slider, &QSlider::sliderPressed, this, [mergeId] { *mergeId = Document::nextMergeId(); });
        connect(slider, &QSlider::sliderReleased, this, [mergeId] { *mergeId = 0; });
        connect(slider, &QSlider::valueChanged, this, [=](int s) {
            const double v = valueFromSlider(d, s);
            // While the slider is held, all values merge into one undo step.
            const int merge = slider->isSliderDown() ? *mergeId : 0;
            if (isInt)
                set(nodes::ParamValue(static_cast<long long>(std::llround(v))), merge);
            else
                set(nodes::ParamValue(v), merge);
        });
        if (ispin)
            connect(ispin, qOverload<int>(&QSpinBox::valueChanged), this,
                    [=](int v) { set(nodes::ParamValue(static_cast<long long>(v)), 0); });
        else
            connect(dspin, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [=](double v) {
                set(isInt ? nodes::ParamValue(static_cast<long long>(std::llround(v))) : nodes::ParamValue(v), 0);
            });
        return w;
    }
    case nodes::ParamType::Bool: {
        auto* c = new QCheckBox;
        c->setObjectName("param_" + pid);
        auto refresh = [=] {
            QSignalBlocker b(c);
            const auto v = current();
            c->setChecked(std::holds_alternative<bool>(v) && std::get<bool>(v));
        };
        refresh();
        refreshers_[d.id] = refresh;
        connect(c, &QCheckBox::toggled, this, [=](bool on) { set(nodes::ParamValue(on), 0); });
        return c;
    }
    case nodes::ParamType::Enum: {
        auto* combo = new QComboBox;
        combo->setObjectName("param_" + pid);
        for (const auto& o : d.options) combo->addItem(q(o.label), q(o.id));
        auto refresh = [=] {
            QSignalBlocker b(combo);
            const auto v = current();
            if (auto* s = std::get_if<std::string>(&v)) combo->setCurrentIndex(combo->findData(q(*s)));
        };
        refresh();
        refreshers_[d.id] = refresh;
        connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [=](int i) {
            if (i >= 0) set(nodes::ParamValue(combo->itemData(i).toString().toStdString()), 0);
        });
        return combo;
    }
    case nodes::ParamType::Color: {
        auto* w = new QWidget;
        w->setObjectName("param_" + pid);
        auto* h = new QHBoxLayout(w);
        h->setContentsMargins(0, 0, 0, 0);
        auto* swatch = new QPushButton;
        swatch->setObjectName("swatch_" + pid);
        swatch->setToolTip(tr("Pick a colour"));
        h->addWidget(swatch);
        QDoubleSpinBox* comps[3];
        const char* names[3] = {"R ", "G ", "B "};
        for (int i = 0; i < 3; ++i) {
            comps[i] = new QDoubleSpinBox;
            comps[i]->setPrefix(names[i]);
            comps[i]->setDecimals(3);
            comps[i]->setRange(std::max(0.0, d.min), std::max(1.0, d.max));
            comps[i]->setSingleStep(0.01);
            comps[i]->setKeyboardTracking(false);
            h->addWidget(comps[i], 1);
        }
        auto get = [=] {
            const auto v = current();
            return std::holds_alternative<nodes::Color>(v) ? std::get<nodes::Color>(v) : nodes::Color{};
        };
        auto refresh = [=] {
            const nodes::Color c = get();
            swatch->setStyleSheet(swatchStyle(c));
            const float vals[3] = {c.r, c.g, c.b};
            for (int i = 0; i < 3; ++i) {
                QSignalBlocker b(comps[i]);
                comps[i]->setValue(vals[i]);
            }
        };
        refresh();
        refreshers_[d.id] = refresh;
        for (int i = 0; i < 3; ++i) {
            connect(comps[i], qOverload<double>(&QDoubleSpinBox::valueChanged), this, [=](double v) {
                nodes::Color c = get();
                (i == 0 ? c.r : i == 1 ? c.g : c.b) = float(v);
                set(nodes::ParamValue(c), 0);
            });
        }
        connect(swatch, &QPushButton::clicked, this, [=, this] {
            const nodes::Color c = get();
            // Colours above 1 (emissive gains) keep their intensity: pick the hue, keep the scale.
            const float peak = std::max({c.r, c.g, c.b, 1.0f});
            const QColor initial = QColor::fromRgbF(c.r / peak, c.g / peak, c.b / peak);
            const QColor chosen = QColorDialog::getColor(initial, this, tr("Choose %1").arg(q(d.label)));
            if (!chosen.isValid()) return;
            set(nodes::ParamValue(nodes::Color{float(chosen.redF() * peak), float(chosen.greenF() * peak),
                                               float(chosen.blueF() * peak)}),
                0);
        });
        return w;
    }
    case nodes::ParamType::Vec3: {
        auto* w = new QWidget;
        w->setObjectName("param_" + pid);
        auto* h = new QHBoxLayout(w);
        h->setContentsMargins(0, 0, 0, 0);
        QDoubleSpinBox* comps[3];
        const char* names[3] = {"x ", "y ", "z "};
        for (int i = 0; i < 3; ++i) {
            comps[i] = new ScientificSpinBox(decimalsFor(d));  // a tiny component is not shown as 0
            comps[i]->setObjectName(QStringLiteral("param_%1_%2").arg(pid).arg(i));
            comps[i]->setPrefix(names[i]);
            comps[i]->setRange(d.min, d.max);
            comps[i]->setSingleStep((d.softMax - d.softMin) / 100.0);
            comps[i]->setSuffix(unitSuffix(d));
            comps[i]->setKeyboardTracking(false);
            h->addWidget(comps[i], 1);
        }
        auto get = [=] {
            const auto v = current();
            return std::holds_alternative<pyro::Vec3>(v) ? std::get<pyro::Vec3>(v) : pyro::Vec3{};
        };
        auto refresh = [=] {
            const pyro::Vec3 v = get();
            for (int i = 0; i < 3; ++i) {
                QSignalBlocker b(comps[i]);
                comps[i]->setValue(v[i]);
            }
        };
        refresh();
        refreshers_[d.id] = refresh;
        for (int i = 0; i < 3; ++i) {
            connect(comps[i], qOverload<double>(&QDoubleSpinBox::valueChanged), this, [=](double x) {
                pyro::Vec3 v = get();
                v[i] = float(x);
                set(nodes::ParamValue(v), 0);
            });
        }
        return w;
    }
    }
    return new QLabel(tr("(unsupported)"));
}

}  // namespace pyro::editor
