#include "app/gui/param_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <functional>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "nodes/graph.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

/// Spin boxes need finite bounds; "unbounded" becomes ±1e9.
double finite(double v) { return std::isfinite(v) ? v : (v < 0 ? -1e9 : 1e9); }

QDoubleSpinBox* floatBox(double min, double max) {
    auto* b = new QDoubleSpinBox;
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
    outer->addLayout(form_);
    outer->addStretch(1);
}

QWidget* ParamPanel::editor(const std::string& name) const {
    auto it = rows_.find(name);
    return it == rows_.end() ? nullptr : it->second.editor;
}

void ParamPanel::showNode(const std::string& id) {
    while (form_->rowCount() > 0) form_->removeRow(0);
    rows_.clear();
    const Node* n = doc_.graph().data().findNode(id);
    node_ = n ? id : std::string();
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
                auto* b = new QSpinBox;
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
                row.set = [boxes = t.boxes](const ParamValue& v) { Triple::show(boxes, std::get<glm::dvec3>(v)); };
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
        form_->addRow(row.label, row.editor);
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
