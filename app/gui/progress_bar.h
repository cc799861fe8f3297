#pragma once
/// \file Feedback of long work in the window: the status bar's progress bar (step, percent,
/// time left, Cancel) and the badge that marks the viewer's image stale while a newer one is
/// being computed. What they say comes from nodes/progress_monitor.h.
#include <QLabel>
#include <QWidget>

class QProgressBar;
class QPushButton;

namespace envy::gui {

class ProgressBar : public QWidget {
    Q_OBJECT
public:
    explicit ProgressBar(QWidget* parent = nullptr);

    /// Work started but no fraction is known yet: a busy bar and \p text.
    void showBusy(const QString& text);
    /// \p fraction in [0, 1] and \p text (ProgressMonitor::text()).
    void showProgress(double fraction, const QString& text);
    /// The work was cancelled: says so and offers to evaluate again.
    void showCancelled(const QString& text);
    /// Nothing runs: hidden.
    void clear();

    QString text() const;
    /// 0–1000, or −1 while busy with no fraction.
    int permille() const;
    QPushButton* cancelButton() const { return cancel_; }
    QPushButton* resumeButton() const { return resume_; }

signals:
    void cancelRequested();
    void resumeRequested();

private:
    QLabel* label_;
    QProgressBar* bar_;
    QPushButton* cancel_;
    QPushButton* resume_;
};

/// A label in the top-left corner of the viewer saying that its image is not the current
/// one ("stale — evaluating …"); the image under it stays as it was.
class StaleBadge : public QLabel {
    Q_OBJECT
public:
    explicit StaleBadge(QWidget* viewer);
    void showText(const QString& text);
};

}  // namespace envy::gui
