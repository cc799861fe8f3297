#include "app/gui/eval_feedback.h"

#include <QMap>
#include <QStringList>

#include <map>

#include "app/gui/graph_view.h"
#include "app/gui/messages_panel.h"
#include "app/gui/progress_bar.h"
#include "app/gui/viewer.h"

namespace envy::gui {

EvalFeedback::EvalFeedback(Preview& preview, Viewer& viewer, GraphScene& scene, QWidget* window)
    : QObject(window), preview_(preview), viewer_(viewer), scene_(scene) {
    bar_ = new ProgressBar;
    badge_ = new StaleBadge(&viewer);
    messages_ = new MessagesPanel(window);
    clock_.start();
    busyTimer_.setSingleShot(true);
    busyTimer_.setInterval(kBusyAfterMs);
    connect(&busyTimer_, &QTimer::timeout, this, [this] { becomeBusy(); });
    connect(&preview_, &Preview::progressed, this,
            [this](uint64_t revision, const nodes::ProgressReport& r) { onProgress(revision, r); });
    connect(&preview_, &Preview::partial, this, [this](uint64_t revision, const QImage& image) { onPartial(revision, image); });
    connect(bar_, &ProgressBar::cancelRequested, this, [this] { cancel(); });
    connect(bar_, &ProgressBar::resumeRequested, this, [this] { emit resumeRequested(); });
}

void EvalFeedback::requested(uint64_t revision, const std::string& node, int frame) {
    // A display change re-asks what is shown: answered from the cache at once, nothing to say.
    if (waiting_ && revision == revision_ && node == node_ && frame == frame_) return;
    revision_ = revision;
    node_ = node;
    frame_ = frame;
    waiting_ = true;
    if (!busy_) busyTimer_.start();
}

void EvalFeedback::idle() {
    waiting_ = busy_ = partialShown_ = false;
    busyTimer_.stop();
    monitor_.reset();
    bar_->clear();
    badge_->hide();
}

void EvalFeedback::becomeBusy() {
    if (!waiting_) return;
    busy_ = true;
    // What the viewer said about the previous graph (its error, "Nothing to view") is no
    // longer true; its image stays, marked stale, until the new one comes.
    viewer_.setError("");
    const QString what = QString("Evaluating %1 (frame %2)…").arg(QString::fromStdString(node_)).arg(frame_);
    if (monitor_.active()) bar_->showProgress(monitor_.fraction(), QString::fromStdString(monitor_.text(now())));
    else bar_->showBusy(what);
    badge_->showText(badgeText(what));
}

QString EvalFeedback::badgeText(const QString& what) const {
    if (partialShown_) return "Preview of the precompute so far (scene lit by its input map) — " + what;
    return viewer_.image().isNull() ? what : QString("Stale — ") + what;
}

void EvalFeedback::onPartial(uint64_t revision, const QImage& image) {
    if (!waiting_ || revision > revision_) return;  // as onProgress
    // The exact relit image of the pixels done, upsampled: shown at once, even before the
    // evaluation counts as slow (it is, if it precomputes).
    viewer_.setError("");
    viewer_.setImage(image);
    partialShown_ = true;
    if (busy_) badge_->showText(badgeText(QString::fromStdString(monitor_.text(now()))));
}

void EvalFeedback::onProgress(uint64_t revision, const nodes::ProgressReport& r) {
    // An older revision's evaluation goes on when the newer request has the same cache key
    // (PreviewSession answers both with it): its reports are this request's progress.
    if (!waiting_ || revision > revision_) return;
    monitor_.update(r, now());
    if (!busy_) return;  // shown once the request is slow enough (kBusyAfterMs)
    const QString text = QString::fromStdString(monitor_.text(now()));
    bar_->showProgress(monitor_.fraction(), text);
    badge_->showText(badgeText(text));
}

void EvalFeedback::shown(const PreviewUpdate& u) {
    messages_->setMessages(u.error, u.errorNode, u.warnings);
    std::map<std::string, QStringList> byNode;
    for (const auto& [node, message] : u.warnings) byNode[node.toStdString()] << message;
    scene_.setWarnings(byNode);
    if (!waiting_ || u.revision < revision_ || u.frame != frame_ || u.node.toStdString() != node_) return;
    idle();
}

void EvalFeedback::cancel() {
    if (!waiting_) return;
    preview_.cancel();
    waiting_ = busy_ = false;
    busyTimer_.stop();
    monitor_.reset();
    const QString what = QString("Evaluation of %1 cancelled").arg(QString::fromStdString(node_));
    bar_->showCancelled(what);
    badge_->showText(badgeText(what));
}

}  // namespace envy::gui
