#include "app/gui/param_panel.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QKeyEvent>
#include <QPushButton>
#include <QToolButton>
#include <QHBoxLayout>
#include <QLabel>
#include <QFileInfo>
#include <QLineEdit>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <functional>
#include <memory>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "nodes/color_swatch.h"
#include "nodes/graph.h"
#include "nodes/paths.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

/// Spin boxes need finite bounds; "unbounded" becomes ±1e9.
double finite(double v) { return std::isfinite(v) ? v : (v < 0 ? -1e9 : 1e9); }

/// A spin box as wide as a typical value, not as its range: Qt sizes a spin box for the
/// text of its extreme values (±1e9 with four decimals), which pushed a colour's third box
/// out of the panel. It grows with the panel and shrinks to a 5-digit value.
template <class Base>
class CompactSpinBox : public Base {
public:
    QSize sizeHint() const override { return {std::min(Base::sizeHint().width(), compactWidth() + 24), Base::sizeHint().height()}; }
    QSize minimumSizeHint() const override {
        return {std::min(Base::minimumSizeHint().width(), compactWidth()), Base::minimumSizeHint().height()};
    }

private:
    /// A 5-digit value, the frame, and the arrows if shown.
    int compactWidth() const {
        return this->fontMetrics().horizontalAdvance("-0.0000") + (this->buttonSymbols() == QAbstractSpinBox::NoButtons ? 12 : 30);
    }
};

/// Escape in a field puts back the graph's value instead of applying what was typed.
class EscapeReverts : public QObject {
public:
    EscapeReverts(QWidget* field, std::function<void()> revert) : QObject(field), revert_(std::move(revert)) {
        field->installEventFilter(this);
    }
    bool eventFilter(QObject*, QEvent* e) override {
        if (e->type() == QEvent::ShortcutOverride || e->type() == QEvent::KeyPress) {
            if (static_cast<QKeyEvent*>(e)->key() != Qt::Key_Escape) return false;
            if (e->type() == QEvent::KeyPress) revert_();
            e->accept();  // the field's, not a dialog's or the window's
            return e->type() == QEvent::KeyPress;
        }
        return false;
    }

private:
    std::function<void()> revert_;
};

/// The widgets in \p w (itself included) that take typed text: spin boxes (which get the keys
/// of their inner line edit) and line edits of their own.
std::vector<QWidget*> typedFields(QWidget* w) {
    std::vector<QWidget*> out;
    auto take = [&](QWidget* c) {
        if (qobject_cast<QAbstractSpinBox*>(c)) out.push_back(c);
        else if (qobject_cast<QLineEdit*>(c) && !qobject_cast<QAbstractSpinBox*>(c->parentWidget())) out.push_back(c);
    };
    take(w);
    for (QWidget* c : w->findChildren<QWidget*>()) take(c);
    return out;
}

QDoubleSpinBox* floatBox(double min, double max) {
    auto* b = new CompactSpinBox<QDoubleSpinBox>;
    b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    b->setRange(finite(min), finite(max));
    b->setDecimals(4);
    b->setSingleStep(std::isfinite(max - min) && max - min <= 2 ? 0.01 : 0.1);
    b->setKeyboardTracking(false);  // one edit per Enter / focus change / arrow, not per digit
    return b;
}

/// Three spin boxes in a row; \p changed gets their values after any of them changes.
struct Triple {
    QWidget* widget = nullptr;
    std::array<QDoubleSpinBox*, 3> boxes{};

    Triple(double min, double max, double step, const std::function<void(glm::dvec3)>& changed) {
        widget = new QWidget;
        auto* h = new QHBoxLayout(widget);
        h->setContentsMargins(0, 0, 0, 0);
        for (auto& b : boxes) {
            b = floatBox(min, max);
            b->setSingleStep(step);
            // Three boxes share a row: no arrows (the arrow keys and the wheel still step).
            b->setButtonSymbols(QAbstractSpinBox::NoButtons);
            h->addWidget(b);
        }
        const auto all = boxes;
        for (auto* b : boxes)
            QObject::connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), widget, [all, changed](double) {
                changed(glm::dvec3(all[0]->value(), all[1]->value(), all[2]->value()));
            });
    }
    /// Shows \p v without sending a change.
    static void show(const std::array<QDoubleSpinBox*, 3>& boxes, const glm::dvec3& v) {
        for (int i = 0; i < 3; ++i) {
            QSignalBlocker block(boxes[size_t(i)]);
            boxes[size_t(i)]->setValue(v[i]);
        }
    }
};

}  // namespace

QString summarizeParam(const ParamSpec& spec, const ParamValue& v) {
    if (spec.type == ParamType::Strokes) {
        const nlohmann::json& j = std::get<JsonBlob>(v).json();
        QStringList parts;
        for (auto it = j.begin(); it != j.end(); ++it)
            parts << QString("%1 %2").arg(it->is_array() ? it->size() : 0).arg(qs(it.key()));
        return parts.isEmpty() ? QString("no strokes") : parts.join(", ") + " strokes";
    }
    return qs(describeParamValue(v));
}

ParamPanel::ParamPanel(Document& doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* outer = new QVBoxLayout(this);
    title_ = new QLabel("No node selected");
    title_->setWordWrap(true);
    outer->addWidget(title_);
    form_ = new QFormLayout;
    form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form_->setRowWrapPolicy(QFormLayout::WrapLongRows);
    outer->addLayout(form_);
    outer->addStretch(1);
}

QWidget* ParamPanel::editor(const std::string& name) const {
    auto it = rows_.find(name);
    return it == rows_.end() ? nullptr : it->second.editor;
}

void ParamPanel::showNode(const std::string& id) {
    const Node* same = doc_.graph().data().findNode(id);
    if (same && id == node_ && same->type == shownType_) {
        // The same node again (an undo re-announces the selection): the widgets stay, so the
        // focus stays in the field the user typed in.
        refresh();
        return;
    }
    while (form_->rowCount() > 0) form_->removeRow(0);
    rows_.clear();
    const Node* n = doc_.graph().data().findNode(id);
    node_ = n ? id : std::string();
    shownType_ = n ? n->type : nullptr;
    if (!n) {
        title_->setText("No node selected");
        return;
    }
    title_->setText(QString("<b>%1</b> — %2<br><small>%3</small>").arg(qs(n->id), qs(n->type->id), qs(n->type->doc).toHtmlEscaped()));
    for (const ParamSpec& spec : n->type->params) {
        Row row;
        const std::string name = spec.name;
        switch (spec.type) {
            case ParamType::Float: {
                auto* b = floatBox(spec.min, spec.max);
                connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this, name](double v) { apply(name, v); });
                row.set = [b](const ParamValue& v) { b->setValue(std::get<double>(v)); };
                row.editor = b;
                break;
            }
            case ParamType::Int: {
                auto* b = new CompactSpinBox<QSpinBox>;
                b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
                b->setRange(int(std::max(finite(spec.min), double(INT_MIN))), int(std::min(finite(spec.max), double(INT_MAX))));
                b->setKeyboardTracking(false);
                connect(b, qOverload<int>(&QSpinBox::valueChanged), this, [this, name](int v) { apply(name, v); });
                row.set = [b](const ParamValue& v) { b->setValue(std::get<int>(v)); };
                row.editor = b;
                break;
            }
            case ParamType::Bool: {
                auto* b = new QCheckBox;
                connect(b, &QCheckBox::toggled, this, [this, name](bool v) { apply(name, v); });
                row.set = [b](const ParamValue& v) { b->setChecked(std::get<bool>(v)); };
                row.editor = b;
                break;
            }
            case ParamType::Enum: {
                auto* b = new QComboBox;
                for (const std::string& c : spec.choices) b->addItem(qs(c));
                connect(b, qOverload<int>(&QComboBox::activated), this,
                        [this, name, b](int) { apply(name, b->currentText().toStdString()); });
                row.set = [b](const ParamValue& v) { b->setCurrentText(qs(std::get<std::string>(v))); };
                row.editor = b;
                break;
            }
            case ParamType::Color: {
                Triple t(spec.min, spec.max, 0.01, [this, name](glm::dvec3 c) { apply(name, c); });
                // A swatch of the colour (nodes/color_swatch.h); clicking it opens a picker.
                auto* swatch = new QToolButton;
                swatch->setObjectName("swatch");
                swatch->setToolTip("pick a colour (keeps an intensity above 1; type values above 1 in the boxes)");
                swatch->setFixedSize(26, 22);
                t.widget->layout()->addWidget(swatch);
                auto shown = std::make_shared<glm::dvec3>(1.0);
                connect(swatch, &QToolButton::clicked, this, [this, name, shown] {
                    auto* dialog = new QColorDialog(this);
                    dialog->setObjectName("colour-picker");
                    dialog->setOption(QColorDialog::DontUseNativeDialog);
                    dialog->setAttribute(Qt::WA_DeleteOnClose);
                    dialog->setWindowTitle(QString("%1.%2").arg(qs(node_), qs(name)));
                    const auto sw = swatchOf(*shown);
                    dialog->setCurrentColor(QColor(sw[0], sw[1], sw[2]));
                    const double scale = swatchScale(*shown);
                    connect(dialog, &QColorDialog::colorSelected, this, [this, name, scale](const QColor& c) {
                        apply(name, colourFromPicked({c.red(), c.green(), c.blue()}, scale));
                    });
                    dialog->open();
                });
                row.set = [boxes = t.boxes, swatch, shown](const ParamValue& v) {
                    const glm::dvec3 c = std::get<glm::dvec3>(v);
                    Triple::show(boxes, c);
                    *shown = c;
                    const auto sw = swatchOf(c);
                    swatch->setStyleSheet(QString("background-color: rgb(%1, %2, %3); border: 1px solid #555;").arg(sw[0]).arg(sw[1]).arg(sw[2]));
                };
                row.editor = t.widget;
                break;
            }
            case ParamType::Rotation: {
                // X, Y, Z Euler degrees, applied X first (nodes/param.h); a quaternion given in
                // the file is shown as its angles and saved as angles once edited.
                Triple t(-360.0, 360.0, 1.0, [this, name](glm::dvec3 d) { apply(name, Rotation::euler(d)); });
                row.set = [boxes = t.boxes](const ParamValue& v) { Triple::show(boxes, std::get<Rotation>(v).eulerDegrees()); };
                row.editor = t.widget;
                break;
            }
            case ParamType::Direction: {
                // Any non-zero vector; nodes normalise it. A zero one is refused by the graph.
                Triple t(-1.0, 1.0, 0.05, [this, name](glm::dvec3 d) { apply(name, d); });
                row.set = [boxes = t.boxes](const ParamValue& v) { Triple::show(boxes, std::get<glm::dvec3>(v)); };
                row.editor = t.widget;
                break;
            }
            case ParamType::Path:
            case ParamType::String: {
                auto* e = new QLineEdit;
                connect(e, &QLineEdit::editingFinished, this, [this, name, e] {
                    if (e->isModified()) apply(name, e->text().toStdString());
                    e->setModified(false);
                });
                row.set = [e](const ParamValue& v) { e->setText(qs(std::get<std::string>(v))); };
                row.editor = e;
                if (spec.type == ParamType::Path) {
                    // The field and a Browse… button; a chosen file is stored relative to
                    // the graph's folder when inside it (nodes/paths.h: pathForChosenFile).
                    row.widget = new QWidget;
                    auto* h = new QHBoxLayout(row.widget);
                    h->setContentsMargins(0, 0, 0, 0);
                    h->addWidget(e, 1);
                    auto* browse = new QPushButton("Browse…");
                    browse->setObjectName("browse");
                    browse->setToolTip("choose the file");
                    h->addWidget(browse);
                    connect(browse, &QPushButton::clicked, this, [this, name, e] {
                        const std::string base = doc_.graph().data().baseDir;
                        auto* dialog = new QFileDialog(this, QString("%1.%2").arg(qs(node_), qs(name)),
                                                       QFileInfo(qs(resolvePath(base, e->text().toStdString()))).path());
                        dialog->setObjectName("browse-dialog");
                        dialog->setOption(QFileDialog::DontUseNativeDialog);
                        dialog->setAttribute(Qt::WA_DeleteOnClose);
                        dialog->setFileMode(QFileDialog::AnyFile);  // a writer's output may not exist yet
                        connect(dialog, &QFileDialog::fileSelected, this, [this, name, base](const QString& f) {
                            if (!f.isEmpty()) apply(name, pathForChosenFile(base, f.toStdString()));
                        });
                        dialog->open();
                    });
                }
                break;
            }
            case ParamType::Strokes: {
                // Strokes are painted on the viewer (docs/gui.md); here, how many there are.
                auto* l = new QLabel;
                l->setWordWrap(true);
                row.set = [l, spec](const ParamValue& v) { l->setText(summarizeParam(spec, v)); };
                row.editor = l;
                break;
            }
        }
        row.editor->setToolTip(qs(spec.doc));
        row.label = new QLabel(qs(name));
        row.label->setToolTip(qs(spec.doc));
        // Escape in any typed field of the row shows the graph's value again, unapplied.
        for (QWidget* field : typedFields(row.widget ? row.widget : row.editor)) new EscapeReverts(field, [this] { refresh(); });
        form_->addRow(row.label, row.widget ? row.widget : row.editor);
        rows_[name] = std::move(row);
    }
    refresh();
}

void ParamPanel::refresh() {
    const Node* n = doc_.graph().data().findNode(node_);
    if (!n) {
        if (!node_.empty()) showNode("");
        return;
    }
    for (size_t i = 0; i < n->type->params.size(); ++i) {
        const ParamSpec& spec = n->type->params[i];
        auto it = rows_.find(spec.name);
        if (it == rows_.end()) continue;
        const Param& p = n->params[i];
        QSignalBlocker block(it->second.editor);
        it->second.set(sampleParam(spec, p, doc_.frame()));
        // Keyframed parameters are marked; an edit sets the key on the current frame.
        const bool onKey = std::any_of(p.keys().begin(), p.keys().end(), [&](const Keyframe& k) { return k.frame == doc_.frame(); });
        it->second.label->setText(qs(spec.name) + (p.isAnimated() ? (onKey ? " ◆" : " ◇") : ""));
    }
}

bool ParamPanel::apply(const std::string& param, ParamValue value) {
    const Node* n = doc_.graph().data().findNode(node_);
    if (!n) return false;
    try {
        const Param& p = n->param(param);
        if (p.isAnimated()) {
            // The new key goes from here on as the key before it did.
            Interp interp = p.keys().front().interp;
            for (const Keyframe& k : p.keys())
                if (k.frame <= doc_.frame()) interp = k.interp;
            doc_.graph().setKey(node_, param, Keyframe{doc_.frame(), std::move(value), interp});
        } else {
            doc_.graph().setParam(node_, param, std::move(value));
        }
        return true;
    } catch (const std::exception& e) {
        emit message(QString::fromStdString(e.what()));
        refresh();  // the widget shows the Graph's value again
        return false;
    }
}

}  // namespace envy::gui
