#include "app/gui/progress_bar.h"

#include <QHBoxLayout>
#include <algorithm>
#include <cmath>
#include <QProgressBar>
#include <QPushButton>

namespace envy::gui {

ProgressBar::ProgressBar(QWidget* parent) : QWidget(parent) {
    auto* row = new QHBoxLayout(this);
    row->setContentsMargins(0, 0, 0, 0);
    label_ = new QLabel;
    bar_ = new QProgressBar;
    bar_->setRange(0, 1000);
    bar_->setTextVisible(false);
    bar_->setFixedWidth(160);
    cancel_ = new QPushButton("Cancel");
    cancel_->setToolTip("stop this evaluation (the viewer keeps its last image; any change, or Evaluate, starts again)");
    resume_ = new QPushButton("Evaluate");
    resume_->setToolTip("evaluate the viewed node again");
    row->addWidget(label_);
    row->addWidget(bar_);
    row->addWidget(cancel_);
    row->addWidget(resume_);
    connect(cancel_, &QPushButton::clicked, this, &ProgressBar::cancelRequested);
    connect(resume_, &QPushButton::clicked, this, &ProgressBar::resumeRequested);
    clear();
}

void ProgressBar::showBusy(const QString& text) {
    label_->setText(text);
    bar_->setRange(0, 0);  // Qt's busy indicator
    bar_->show();
    cancel_->show();
    resume_->hide();
    show();
}

void ProgressBar::showProgress(double fraction, const QString& text) {
    label_->setText(text);
    bar_->setRange(0, 1000);
    bar_->setValue(int(std::lround(std::clamp(fraction, 0.0, 1.0) * 1000)));
    bar_->show();
    cancel_->show();
    resume_->hide();
    show();
}

void ProgressBar::showCancelled(const QString& text) {
    label_->setText(text);
    bar_->hide();
    cancel_->hide();
    resume_->show();
    show();
}

void ProgressBar::clear() {
    label_->clear();
    hide();
}

QString ProgressBar::text() const { return isHidden() ? QString() : label_->text(); }

int ProgressBar::permille() const { return bar_->maximum() == 0 ? -1 : bar_->value(); }

StaleBadge::StaleBadge(QWidget* viewer) : QLabel(viewer) {
    setStyleSheet("QLabel { background: rgba(20, 20, 20, 200); color: #ffd27a; padding: 4px 8px; border-radius: 3px; }");
    setAttribute(Qt::WA_TransparentForMouseEvents);  // painting on the viewer goes on
    move(8, 8);
    hide();
}

void StaleBadge::showText(const QString& text) {
    setText(text);
    adjustSize();
    show();
    raise();
}

}  // namespace envy::gui
