#include "app/gui/node_search_popup.h"

#include <QKeyEvent>
#include <QLineEdit>
#include <QListWidget>
#include <QVBoxLayout>

#include "nodes/node_search.h"

namespace envy::gui {

namespace {
constexpr int kHeight = 260;
}

NodeSearchPopup::NodeSearchPopup(const nodes::NodeRegistry& reg, QWidget* parent)
    : QFrame(parent), reg_(reg), field_(new QLineEdit), list_(new QListWidget) {
    setFrameShape(QFrame::StyledPanel);
    setAutoFillBackground(true);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->setSpacing(2);
    field_->setPlaceholderText("Add node: type a name or category");
    field_->setClearButtonEnabled(true);
    layout->addWidget(field_);
    layout->addWidget(list_);
    list_->setFocusPolicy(Qt::NoFocus);  // the field keeps the keys; Up/Down move the list
    resize(280, kHeight);
    field_->installEventFilter(this);
    connect(field_, &QLineEdit::textChanged, this, [this] { refill(); });
    connect(list_, &QListWidget::itemDoubleClicked, this, [this] { choose(); });
    hide();
}

void NodeSearchPopup::popUp(QPoint at) {
    field_->clear();
    refill();
    // Inside the parent even when the cursor is near its right or bottom edge.
    if (QWidget* p = parentWidget()) {
        resize(width(), std::min(kHeight, p->height()));  // all of it inside a short editor
        at = QPoint(std::clamp(at.x(), 0, std::max(0, p->width() - width())), std::clamp(at.y(), 0, std::max(0, p->height() - height())));
    }
    move(at);
    show();
    raise();
    field_->setFocus();
}

std::string NodeSearchPopup::current() const {
    const QListWidgetItem* item = list_->currentItem();
    return item ? item->data(Qt::UserRole).toString().toStdString() : std::string();
}

void NodeSearchPopup::refill() {
    list_->clear();
    for (const nodes::NodeType* t : nodes::searchNodeTypes(reg_, field_->text().toStdString())) {
        auto* item = new QListWidgetItem(QString("%1  —  %2").arg(QString::fromStdString(t->displayName),
                                                                  QString::fromStdString(t->category.empty() ? "Other" : t->category)));
        item->setData(Qt::UserRole, QString::fromStdString(t->id));
        item->setToolTip(QString::fromStdString(t->id + "\n" + t->doc));
        list_->addItem(item);
    }
    if (list_->count()) list_->setCurrentRow(0);
}

void NodeSearchPopup::choose() {
    const std::string id = current();
    hide();
    if (parentWidget()) parentWidget()->setFocus();
    if (!id.empty()) emit chosen(id);
}

bool NodeSearchPopup::eventFilter(QObject* watched, QEvent* e) {
    if (watched == field_ && e->type() == QEvent::KeyPress) {
        auto* k = static_cast<QKeyEvent*>(e);
        switch (k->key()) {
            case Qt::Key_Return:
            case Qt::Key_Enter: choose(); return true;
            case Qt::Key_Escape:
                hide();
                if (parentWidget()) parentWidget()->setFocus();
                return true;
            case Qt::Key_Down:
            case Qt::Key_Up: {
                const int step = k->key() == Qt::Key_Down ? 1 : -1;
                if (list_->count()) list_->setCurrentRow(std::clamp(list_->currentRow() + step, 0, list_->count() - 1));
                return true;
            }
            default: break;
        }
    }
    if (watched == field_ && e->type() == QEvent::FocusOut && !list_->underMouse()) hide();
    return QFrame::eventFilter(watched, e);
}

}  // namespace envy::gui
