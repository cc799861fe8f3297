#pragma once
/// \file The Messages panel (a dock): the error and the warnings of the evaluation the
/// viewer shows, one row per (node, message); activating a row selects its node. Hidden
/// until there is a message (the window keeps its room), and not opened again by new
/// messages once the user closed it (Window → Messages shows it).
#include <QDockWidget>
#include <QPair>
#include <QString>
#include <QVector>

class QTreeWidget;

namespace envy::gui {

class MessagesPanel : public QDockWidget {
    Q_OBJECT
public:
    explicit MessagesPanel(QWidget* parent = nullptr);

    /// Shows \p error (of \p errorNode; "" for none) and \p warnings (node id, message).
    void setMessages(const QString& error, const QString& errorNode, const QVector<QPair<QString, QString>>& warnings);
    /// Rows shown, each "error|warning<TAB>node<TAB>message" (tests, and the docs' wording).
    QStringList rows() const;

signals:
    void nodeActivated(const QString& id);

protected:
    void closeEvent(QCloseEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    QTreeWidget* list_;
    bool dismissed_ = false;  ///< closed by the user: messages do not open it again
};

}  // namespace envy::gui
