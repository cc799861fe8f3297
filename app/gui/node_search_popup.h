#pragma once
/// \file Tab's node search in the node editor: a field and the node types that match it
/// (nodes/node_search.h ranks them), "Name — Category" per line. Typing filters, Up/Down
/// move, Enter (or a double-click) chooses, Escape or a click elsewhere closes.
#include <QFrame>

#include <string>

class QLineEdit;
class QListWidget;

namespace envy::nodes {
class NodeRegistry;
}

namespace envy::gui {

class NodeSearchPopup : public QFrame {
    Q_OBJECT
public:
    NodeSearchPopup(const nodes::NodeRegistry& reg, QWidget* parent);

    /// Shows the popup with its top-left at \p at (in the parent), empty and focused.
    void popUp(QPoint at);
    QLineEdit* field() const { return field_; }
    QListWidget* list() const { return list_; }
    /// The type id of the highlighted line ("" if none).
    std::string current() const;

signals:
    /// Enter on a type: add a node of it.
    void chosen(const std::string& typeId);

protected:
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    void refill();
    void choose();

    const nodes::NodeRegistry& reg_;
    QLineEdit* field_;
    QListWidget* list_;
};

}  // namespace envy::gui
