#include "app/gui/render_dialog.h"

#include <QDialogButtonBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <climits>

#include "app/gui/document.h"

namespace envy::gui {

using namespace envy::nodes;

namespace {
QString qs(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

RenderDialog::RenderDialog(Document& doc, Evaluator& evaluator, QWidget* parent)
    : QDialog(parent), doc_(doc), evaluator_(evaluator), clock_(std::make_unique<QElapsedTimer>()) {
    setWindowTitle("Render");
    setModal(false);  // the user keeps working on other frames meanwhile
    first_ = new QSpinBox;
    last_ = new QSpinBox;
    for (QSpinBox* b : {first_, last_}) b->setRange(INT_MIN / 2, INT_MAX / 2);
    auto* range = new QHBoxLayout;
    range->addWidget(first_);
    range->addWidget(new QLabel("to"));
    range->addWidget(last_);
    writers_ = new QListWidget;
    writers_->setToolTip("the writer nodes (Write, WriteImage, WriteLayers) evaluated on every frame");
    writers_->setMaximumHeight(110);
    outDir_ = new QLineEdit;
    outDir_->setPlaceholderText("the writers' own paths");
    outDir_->setToolTip("relative output paths of the writers land under this folder (as render --out); absolute ones are kept");
    auto* browse = new QPushButton("Browse…");
    auto* out = new QHBoxLayout;
    out->addWidget(outDir_);
    out->addWidget(browse);
    auto* form = new QFormLayout;
    form->addRow("Frames", range);
    form->addRow("Writers", writers_);
    form->addRow("Output folder", out);

    bar_ = new QProgressBar;
    bar_->setRange(0, 1000);
    bar_->setValue(0);
    status_ = new QLabel("Not started");
    status_->setWordWrap(true);
    log_ = new QPlainTextEdit;
    log_->setReadOnly(true);
    log_->setMinimumHeight(120);
    render_ = new QPushButton("Render");
    render_->setDefault(true);
    cancel_ = new QPushButton("Cancel");
    auto* close = new QPushButton("Close");
    auto* buttons = new QDialogButtonBox;
    buttons->addButton(render_, QDialogButtonBox::ActionRole);
    buttons->addButton(cancel_, QDialogButtonBox::ActionRole);
    buttons->addButton(close, QDialogButtonBox::RejectRole);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(bar_);
    layout->addWidget(status_);
    layout->addWidget(log_);
    layout->addWidget(buttons);
    resize(560, 460);

    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, "Output folder", outDir_->text());
        if (!dir.isEmpty()) outDir_->setText(dir);
    });
    connect(render_, &QPushButton::clicked, this, [this] { start(); });
    connect(cancel_, &QPushButton::clicked, this, [this] { cancel(); });
    connect(close, &QPushButton::clicked, this, &QDialog::hide);  // a running render goes on
    updateButtons();
}

RenderDialog::~RenderDialog() { job_.reset(); }

void RenderDialog::showEvent(QShowEvent* e) {
    if (!running()) refresh();
    QDialog::showEvent(e);
}

void RenderDialog::refresh() {
    const GraphData& g = doc_.graph().data();
    first_->setValue(g.frames.start);
    last_->setValue(g.frames.end);
    writers_->clear();
    for (const std::string& id : renderTargets(g)) {
        auto* item = new QListWidgetItem(qs(id + "  (" + g.findNode(id)->type->displayName + ")"));
        item->setData(Qt::UserRole, qs(id));
        item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
        item->setCheckState(Qt::Checked);
        writers_->addItem(item);
    }
    if (writers_->count() == 0) status_->setText("The graph has no writer node (Write, WriteImage or WriteLayers): add one to render.");
    updateButtons();
}

bool RenderDialog::start() {
    if (running()) return false;
    RenderSettings settings;
    settings.frames = {first_->value(), last_->value()};
    for (int i = 0; i < writers_->count(); ++i)
        if (writers_->item(i)->checkState() == Qt::Checked)
            settings.targets.push_back(writers_->item(i)->data(Qt::UserRole).toString().toStdString());
    auto refuse = [this](const QString& why) {
        status_->setText(why);
        log(why);
        return false;
    };
    if (settings.frames.end < settings.frames.start)
        return refuse(QString("Frames: the last frame (%1) is before the first (%2)").arg(settings.frames.end).arg(settings.frames.start));
    if (settings.targets.empty()) return refuse("Writers: check at least one writer node to render");
    std::shared_ptr<const GraphData> graph;
    try {
        graph = std::make_shared<const GraphData>(withRenderFolders(*doc_.graph().snapshot(), outDir_->text().toStdString(), ""));
    } catch (const std::exception& e) {
        return refuse(QString("Output folder: %1").arg(e.what()));
    }
    job_.reset();
    framesDone_ = 0;
    frameCount_ = settings.frames.end - settings.frames.start + 1;
    monitor_.reset();
    clock_->start();
    bar_->setValue(0);
    status_->setText(QString("Rendering frames %1-%2…").arg(settings.frames.start).arg(settings.frames.end));
    log(status_->text());
    RenderCallbacks cb;
    // Each callback runs on the job's thread and posts to this dialog (dropped if it is gone).
    cb.frameDone = [this](const FrameResult& r) { QMetaObject::invokeMethod(this, [this, r] { onFrame(r); }, Qt::QueuedConnection); };
    cb.progress = [this](int frame, const ProgressReport& r) {
        QMetaObject::invokeMethod(this, [this, frame, r] { onProgress(frame, r); }, Qt::QueuedConnection);
    };
    cb.error = [this](const std::string&, const std::string& m) {
        QMetaObject::invokeMethod(this, [this, m] { log("error: " + qs(m)); }, Qt::QueuedConnection);
    };
    cb.warning = [this](const std::string& n, const std::string& m) {
        const QString line = QString("warning: node '%1': %2").arg(qs(n), qs(m));
        QMetaObject::invokeMethod(this, [this, line] { log(line); }, Qt::QueuedConnection);
    };
    finished_ = false;
    job_ = std::make_unique<RenderJob>(evaluator_, std::move(graph), settings, std::move(cb),
                                       [this](const RenderSummary& s, const std::string& error) {
                                           const QString e = qs(error);
                                           QMetaObject::invokeMethod(this, [this, s, e] { onFinished(s, e); }, Qt::QueuedConnection);
                                       });
    updateButtons();
    return true;
}

void RenderDialog::cancel() {
    if (!running()) return;
    job_->cancel();
    status_->setText("Cancelling…");
}

void RenderDialog::onFrame(const FrameResult& r) {
    framesDone_ = r.index;
    monitor_.reset();
    bar_->setValue(frameCount_ > 0 ? 1000 * framesDone_ / frameCount_ : 0);
    log(qs(describeFrame(r)));
}

void RenderDialog::onProgress(int frame, const ProgressReport& r) {
    monitor_.update(r, clock_->elapsed() / 1000.0);
    // The bar: frames done plus the running frame's current step.
    const double f = frameCount_ > 0 ? (framesDone_ + monitor_.fraction()) / frameCount_ : 0;
    bar_->setValue(int(1000 * std::min(1.0, f)));
    status_->setText(QString("Frame %1 (%2/%3): %4").arg(frame).arg(framesDone_ + 1).arg(frameCount_).arg(qs(monitor_.text(clock_->elapsed() / 1000.0))));
}

void RenderDialog::onFinished(const RenderSummary& s, const QString& error) {
    finished_ = true;
    QString text;
    if (!error.isEmpty()) text = "Render failed: " + error;
    else if (s.cancelled) text = QString("Cancelled after %1 of %2 frames").arg(s.frames).arg(frameCount_);
    else
        text = QString("Rendered %1 frame%2 in %3 s%4")
                   .arg(s.frames)
                   .arg(s.frames == 1 ? "" : "s")
                   .arg(s.seconds, 0, 'f', 2)
                   .arg(s.failures ? QString("; %1 node evaluation(s) failed (see the log)").arg(s.failures) : QString());
    status_->setText(text);
    log(text);
    updateButtons();
    emit renderFinished(s);
}

void RenderDialog::log(const QString& line) { log_->appendPlainText(line); }

void RenderDialog::updateButtons() {
    render_->setEnabled(!running() && writers_->count() > 0);
    cancel_->setEnabled(running());
    first_->setEnabled(!running());
    last_->setEnabled(!running());
    writers_->setEnabled(!running());
    outDir_->setEnabled(!running());
}

QString RenderDialog::logText() const { return log_->toPlainText(); }
QString RenderDialog::statusText() const { return status_->text(); }
int RenderDialog::progressPermille() const { return bar_->value(); }

}  // namespace envy::gui
