#include "app/gui/gui_bench.h"

#include <QApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QGuiApplication>
#include <QMouseEvent>
#include <QThread>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/gui/document.h"
#include "app/gui/main_window.h"
#include "app/gui/param_panel.h"
#include "app/gui/viewer.h"
#include "core/util/heap_reserve.h"

namespace envy::gui {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool waitFor(const std::function<bool()>& done, int ms) {
    QElapsedTimer t;
    t.start();
    while (!done() && t.elapsed() < ms) {
        QApplication::processEvents(QEventLoop::AllEvents, 5);
        if (!done()) QThread::usleep(200);
    }
    return done();
}

/// Notes when the viewer paints an image other than \p before, evaluated at revision
/// ≥ \p revision: the time is taken after that paint (the paint event is handed to the
/// viewer from here, then swallowed).
class RepaintWatch : public QObject {
public:
    RepaintWatch(MainWindow& w) : w_(w) { w_.viewer().installEventFilter(this); }
    ~RepaintWatch() override { w_.viewer().removeEventFilter(this); }
    void arm(qint64 imageKey) {
        before_ = imageKey;
        revision_ = UINT64_MAX;
        doneNs_ = -1;
    }
    void setRevision(uint64_t r) { revision_ = r; }
    qint64 doneNs() const { return doneNs_; }
    QElapsedTimer clock;

protected:
    bool eventFilter(QObject* o, QEvent* e) override {
        if (e->type() != QEvent::Paint || doneNs_ >= 0 || inside_ || revision_ == UINT64_MAX) return false;
        if (w_.viewer().image().cacheKey() == before_ || w_.shownRevision() < revision_) return false;
        inside_ = true;
        o->event(e);  // the viewer's own paint
        inside_ = false;
        doneNs_ = clock.nsecsElapsed();
        return true;
    }

private:
    MainWindow& w_;
    qint64 before_ = 0;
    uint64_t revision_ = UINT64_MAX;
    qint64 doneNs_ = -1;
    bool inside_ = false;
};

}  // namespace

bool wantsBench(int argc, char** argv) { return argc > 1 && std::string(argv[1]) == "--bench"; }

int runGuiBench(const QStringList& args) {
    QString graphPath, cacheDir;
    int runs = 7;
    for (int i = 2; i < args.size(); ++i) {
        if (args[i] == "--runs" && i + 1 < args.size()) runs = std::max(1, args[++i].toInt());
        else if (args[i] == "--cache" && i + 1 < args.size()) cacheDir = args[++i];
        else if (graphPath.isEmpty() && !args[i].startsWith("--")) graphPath = args[i];
        else {
            std::fprintf(stderr, "envylight-gui: --bench: unexpected argument '%s'\nusage: envylight-gui --bench GRAPH [--runs N] [--cache DIR]\n",
                         args[i].toLocal8Bit().constData());
            return 2;
        }
    }
    if (graphPath.isEmpty()) {
        std::fprintf(stderr, "envylight-gui: --bench needs a graph (graphs/demo.envy)\n");
        return 2;
    }
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    if (!w.openFile(graphPath)) {
        std::fprintf(stderr, "envylight-gui: --bench: %s\n", w.lastError().toLocal8Bit().constData());
        return 2;
    }
    Document& doc = w.document();
    if (!cacheDir.isEmpty() && doc.graph().data().findNode("scene"))
        doc.graph().setParam("scene", "cache_dir", nodes::ParamValue(cacheDir.toStdString()));
    auto settled = [&] {
        return !w.preview().busy() && w.shownRevision() == doc.graph().revision() && !w.viewer().image().isNull();
    };
    // The first evaluation: transport (from the cache, or precomputed), PRT, layers.
    if (!waitFor(settled, 30 * 60 * 1000) || !w.viewer().error().isEmpty()) {
        std::fprintf(stderr, "envylight-gui: --bench: the graph did not evaluate: %s\n",
                     w.viewer().error().toLocal8Bit().constData());
        return 2;
    }
    // As `envylight bench`'s graph section: a Contrast after the last stage (the sky's
    // Brightness), whose change only re-composes the layers' renders.
    doc.graph().addNode("envy.Contrast", "bench_contrast");
    doc.graph().disconnect({"sky_merge", "layers"});
    doc.graph().connect({"sky_tint", "layers"}, {"bench_contrast", "layers"});
    doc.graph().connect({"bench_contrast", "layers"}, {"sky_merge", "layers"});
    if (!waitFor(settled, 10 * 60 * 1000)) return 2;
    RepaintWatch watch(w);
    watch.clock.start();
    // When the result reaches the window (before its repaint), to split the latency.
    qint64 arrivedNs = -1;
    QObject::connect(&w.preview(), &Preview::updated, &w, [&](const PreviewUpdate&) {
        if (arrivedNs < 0) arrivedNs = watch.clock.nsecsElapsed();
    });
    nlohmann::json out, evalMs, arriveMs;
    // Times \p runs changes; change(i) runs inside the posted event and makes the i-th.
    auto time = [&](const char* key, const char* node, const std::function<void(int)>& change) -> bool {
        doc.select(node);
        if (!waitFor(settled, 60000)) return false;
        std::vector<double> ms, eval, arrive;
        for (int i = 0; i < runs; ++i) {
            HeapReserve::waitIdle();  // as the time between a user's edits lets it refill
            waitFor([] { return false; }, 30);  // the window idles
            watch.arm(w.viewer().image().cacheKey());
            const qint64 t0 = watch.clock.nsecsElapsed();
            arrivedNs = -1;
            QMetaObject::invokeMethod(&w, [&, i] {
                change(i);
                watch.setRevision(doc.graph().revision());
            }, Qt::QueuedConnection);
            if (!waitFor([&] { return watch.doneNs() >= 0; }, 60000)) return false;
            ms.push_back((watch.doneNs() - t0) / 1e6);
            arrive.push_back((arrivedNs - t0) / 1e6);
            eval.push_back(w.lastEvalMs());
            if (!w.viewer().error().isEmpty()) return false;
        }
        out[key] = median(ms);
        evalMs[key] = median(eval);
        arriveMs[key] = median(arrive);
        return true;
    };
    auto spin = [&](const char* param, double base, double step) {
        return [&, param, base, step](int i) {
            auto* box = qobject_cast<QDoubleSpinBox*>(w.paramPanel().editor(param));
            if (box) box->setValue(base + step * (i + 1));  // through the widget, as a user's edit
        };
    };
    // A stroke painted on the viewer with the right button (TranslateHighlight: a target).
    auto paintTarget = [&](int i) {
        Viewer& v = w.viewer();
        const QPointF a = v.toWidget(QPointF(140 + i, 112)), b = v.toWidget(QPointF(142 + i, 113));
        auto send = [&](QEvent::Type type, QPointF at) {
            const Qt::MouseButtons held = type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::MouseButtons(Qt::RightButton);
            QMouseEvent e(type, at, v.mapToGlobal(at.toPoint()), type == QEvent::MouseMove ? Qt::NoButton : Qt::RightButton, held,
                          Qt::NoModifier);
            QApplication::sendEvent(&v, &e);
        };
        send(QEvent::MouseButtonPress, a);
        send(QEvent::MouseMove, b);
        send(QEvent::MouseButtonRelease, b);
    };
    const bool ok = time("brightness", "sky_tint", spin("scale", 1.0, 0.01)) &&
                    time("contrast", "bench_contrast", spin("alpha", 1.0, 0.01)) &&
                    time("shadow_contrast", "shadow_contrast", spin("alpha", 1.5, 0.01)) &&
                    time("selection_eps", "sky_select", spin("eps_scale", 1.0, 0.01)) &&
                    time("blur", "shadow_blur", spin("size", 0.02, 0.001)) && time("translation", "sun_move", paintTarget);
    if (!ok) {
        std::fprintf(stderr, "envylight-gui: --bench: a change did not reach the viewer (%s)\n",
                     w.viewer().error().toLocal8Bit().constData());
        return 2;
    }
    nlohmann::json result;
    result["gui_update_ms"] = out;
    result["gui_update_detail"] = {{"platform", QGuiApplication::platformName().toStdString()},
                                   {"runs", runs},
                                   {"graph", graphPath.toStdString()},
                                   {"image", std::to_string(w.viewer().image().width()) + "x" + std::to_string(w.viewer().image().height())},
                                   {"eval_ms", evalMs},
                                   {"result_ms", arriveMs}};
    std::printf("%s\n", result.dump().c_str());
    std::fflush(stdout);
    return 0;
}

}  // namespace envy::gui
