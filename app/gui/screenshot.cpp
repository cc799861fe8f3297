#include "app/gui/screenshot.h"

#include <QApplication>
#include <QEventLoop>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/gui/document.h"
#include "app/gui/main_window.h"
#include "app/gui/split_viewer.h"
#include "app/gui/viewer.h"

namespace envy::gui {

bool MainWindow::evaluationSettled() const {
    return shownRevision_ == doc_->graph().revision() && !preview_->busy() && !split_->mapPreview().busy();
}

QString applyStartArgs(MainWindow& w, const nodes::GuiArgs& a) {
    if (a.width > 0) w.resize(a.width, a.height);
    if (!a.graph.empty() && !w.openFile(QString::fromStdString(a.graph))) return w.lastError();
    Document& doc = w.document();
    if (a.frame) {
        const nodes::FrameRange r = doc.graph().data().frames;
        if (*a.frame < r.start || *a.frame > std::max(r.start, r.end))
            return QString("--frame %1: outside the graph's frames %2-%3").arg(*a.frame).arg(r.start).arg(r.end);
        doc.setFrame(*a.frame);
    }
    if (!a.viewNode.empty()) {
        if (!doc.graph().data().findNode(a.viewNode))
            return QString("--view %1: the graph has no node '%1'").arg(QString::fromStdString(a.viewNode));
        doc.setViewed(a.viewNode);
    }
    if (!a.selectNode.empty()) {
        if (!doc.graph().data().findNode(a.selectNode))
            return QString("--select %1: the graph has no node '%1'").arg(QString::fromStdString(a.selectNode));
        doc.select(a.selectNode);
    }
    return w.setViewOptions(a.mapView, a.layer);
}

QImage captureWhenSettled(MainWindow& w, QString* error) {
    w.show();
    // An error of the evaluation the window settles on fails the screenshot; an error of an
    // older revision was replaced by the newer evaluation.
    QString failed;
    uint64_t failedRevision = 0;
    auto conn = QObject::connect(&w.preview(), &Preview::updated, &w, [&](const PreviewUpdate& u) {
        if (!u.error.isEmpty()) {
            failed = u.error;
            failedRevision = u.revision;
        }
    });
    QEventLoop loop;
    QTimer poll;
    // Settled twice in a row, one poll apart: a change posted in between (the coalesced
    // request of one turn of the event loop) is not mistaken for the end.
    int settledPolls = 0;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        settledPolls = w.evaluationSettled() ? settledPolls + 1 : 0;
        if (settledPolls >= 2) loop.quit();
    });
    poll.start(50);
    loop.exec();
    QObject::disconnect(conn);
    if (!failed.isEmpty() && failedRevision == w.shownRevision()) {
        if (error) *error = failed;
        return {};
    }
    QApplication::processEvents();  // the last image painted
    return w.grab().toImage();
}

int runScreenshot(MainWindow& w, const nodes::GuiArgs& a) {
    if (const QString why = applyStartArgs(w, a); !why.isEmpty()) {
        std::fprintf(stderr, "envylight-gui: error: %s\n", why.toLocal8Bit().constData());
        return 2;
    }
    QString error;
    const QImage shot = captureWhenSettled(w, &error);
    if (shot.isNull()) {
        std::fprintf(stderr, "envylight-gui: error: %s\n", error.toLocal8Bit().constData());
        return 2;
    }
    QImage out = shot.convertToFormat(QImage::Format_RGB888);  // no alpha: smaller files
    if (a.scale < 1.0)
        out = out.scaled(std::max(1, int(std::lround(out.width() * a.scale))), std::max(1, int(std::lround(out.height() * a.scale))),
                         Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    if (!out.save(QString::fromStdString(a.screenshot), "PNG")) {
        std::fprintf(stderr, "envylight-gui: error: %s: cannot write the PNG\n", a.screenshot.c_str());
        return 1;
    }
    return 0;
}

}  // namespace envy::gui
