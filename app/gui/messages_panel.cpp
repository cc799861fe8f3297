#include "app/gui/messages_panel.h"

#include <QCloseEvent>
#include <QHeaderView>
#include <QShowEvent>
#include <QTreeWidget>

namespace envy::gui {

MessagesPanel::MessagesPanel(QWidget* parent) : QDockWidget("Messages", parent) {
    setObjectName("messages");
    list_ = new QTreeWidget;
    list_->setColumnCount(3);
    list_->setHeaderLabels({"", "Node", "Message"});
    list_->setRootIsDecorated(false);
    list_->setWordWrap(true);
    list_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    list_->header()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    list_->header()->setStretchLastSection(true);
    list_->setMinimumHeight(60);
    setWidget(list_);
    connect(list_, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem* item, int) {
        if (!item->text(1).isEmpty()) emit nodeActivated(item->text(1));
    });
}

void MessagesPanel::setMessages(const QString& error, const QString& errorNode,
                                const QVector<QPair<QString, QString>>& warnings) {
    list_->clear();
    auto add = [&](const QString& kind, const QString& node, const QString& text, const QColor& colour) {
        auto* item = new QTreeWidgetItem({kind, node, text});
        item->setForeground(0, colour);
        item->setToolTip(2, text);
        list_->addTopLevelItem(item);
    };
    if (!error.isEmpty()) add("error", errorNode, error, QColor(230, 80, 80));
    for (const auto& [node, message] : warnings) add("warning", node, message, QColor(220, 160, 40));
    setWindowTitle(list_->topLevelItemCount() == 0 ? QString("Messages")
                                                    : QString("Messages (%1)").arg(list_->topLevelItemCount()));
    if (list_->topLevelItemCount() > 0 && !dismissed_ && isHidden()) show();
}

void MessagesPanel::closeEvent(QCloseEvent* e) {
    dismissed_ = true;
    QDockWidget::closeEvent(e);
}

void MessagesPanel::showEvent(QShowEvent* e) {
    dismissed_ = false;
    QDockWidget::showEvent(e);
}

QStringList MessagesPanel::rows() const {
    QStringList out;
    for (int i = 0; i < list_->topLevelItemCount(); ++i) {
        const QTreeWidgetItem* it = list_->topLevelItem(i);
        out << it->text(0) + "\t" + it->text(1) + "\t" + it->text(2);
    }
    return out;
}

}  // namespace envy::gui
