#pragma once
/// \file The parameter panel: the selected node's parameters, one widget per parameter by
/// its type (ParamSpec), showing the value at the current frame. An edit calls
/// Graph::setParam, or Graph::setKey at the current frame for a keyframed parameter; a value
/// the Graph refuses goes to message() and the widget shows the Graph's value again.
#include <QWidget>

#include <functional>
#include <map>
#include <string>

#include "nodes/param.h"

class QFormLayout;
class QLabel;

namespace envy::nodes {
struct NodeType;
}

namespace envy::gui {

class Document;

class ParamPanel : public QWidget {
    Q_OBJECT
public:
    explicit ParamPanel(Document& doc, QWidget* parent = nullptr);

    /// Shows the parameters of \p id ("" shows none).
    void showNode(const std::string& id);
    const std::string& node() const { return node_; }
    /// Sets every widget from the Graph (after a mutation or a frame change).
    void refresh();
    /// The editor widget of parameter \p name (a QDoubleSpinBox for a float, a QLineEdit for a
    /// path or string, a row of three boxes for a colour, rotation or direction), or nullptr.
    QWidget* editor(const std::string& name) const;

    /// Sets \p param of the shown node through the Graph (setKey when it is keyframed);
    /// false, with the error in message(), if refused.
    bool apply(const std::string& param, nodes::ParamValue value);

signals:
    void message(const QString& text);

private:
    struct Row {
        QWidget* editor = nullptr;
        QWidget* widget = nullptr;  ///< what the form shows when more than the editor (a path's field and Browse…)
        QLabel* label = nullptr;
        std::function<void(const nodes::ParamValue&)> set;  ///< shows a value without signalling
    };

    Document& doc_;
    std::string node_;
    const nodes::NodeType* shownType_ = nullptr;  ///< the type the rows were built for
    QFormLayout* form_;
    QLabel* title_;
    std::map<std::string, Row> rows_;
};

/// Short text for a value shown read-only (rotations, directions, strokes).
QString summarizeParam(const nodes::ParamSpec& spec, const nodes::ParamValue& v);

}  // namespace envy::gui
