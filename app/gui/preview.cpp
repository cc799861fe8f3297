#include "app/gui/preview.h"

#include <cstring>
#include <vector>

#include "nodes/value.h"

namespace envy::gui {

using namespace envy::nodes;

QImage toDisplayImage(const ImageRgb& image, const DisplayTransform& display) {
    std::vector<uint8_t> rgb8;
    display.apply(image, rgb8);
    const int w = image.width, h = image.height;
    QImage out(w, h, QImage::Format_RGB888);
    for (int y = 0; y < h; ++y) std::memcpy(out.scanLine(y), rgb8.data() + size_t(y) * size_t(w) * 3, size_t(w) * 3);
    return out;
}

Preview::Preview(QObject* parent) : QObject(parent) {
    try {
        display_ = std::make_shared<const DisplayTransform>(settings_);
    } catch (const std::exception& e) {
        // Evaluation still runs (and errors still show); only images cannot be displayed.
        displayError_ = QString::fromStdString(std::string("display transform: ") + e.what());
    }
    session_ = std::make_unique<PreviewSession>(
        evaluator_, [this](const PreviewResult& r) { onResult(r); },
        [this](uint64_t revision, const ProgressReport& r) { onProgress(revision, r); },
        [this](uint64_t revision, const std::string&, std::shared_ptr<const ImageRgb> image) { onPartial(revision, *image); });
}

Preview::~Preview() { session_.reset(); }

void Preview::request(const Graph& graph, const std::string& node, const std::string& output, int frame) {
    session_->request({graph.snapshot(), graph.revision(), node, output, frame});
}

void Preview::request(std::shared_ptr<const GraphData> graph, uint64_t revision, const std::string& node,
                      const std::string& output, int frame) {
    session_->request({std::move(graph), revision, node, output, frame});
}

void Preview::cancel() { session_->cancel(); }

void Preview::onResult(const PreviewResult& r) {
    PreviewUpdate u;
    u.revision = r.revision;
    u.frame = r.frame;
    u.node = QString::fromStdString(r.node);
    u.milliseconds = r.milliseconds;
    for (const auto& [node, message] : r.warnings) u.warnings.append({QString::fromStdString(node), QString::fromStdString(message)});
    if (!r.error.empty()) {
        u.error = QString::fromStdString(r.error);
        u.errorNode = QString::fromStdString(r.errorNode);
    } else if (auto img = valueAs<ImageValue>(r.value); !img) {
        u.error = QString("node '%1': output '%2' is not an image").arg(u.node, QString::fromStdString(r.output));
        u.errorNode = u.node;
    } else if (auto display = currentDisplay(); !display) {
        u.error = displayError_;
    } else {
        try {
            u.image = toDisplayImage(img->image(), *display);
            u.value = r.value;
        } catch (const std::exception& e) {
            u.error = QString::fromStdString(std::string("display transform: ") + e.what());
        }
    }
    // The queued call is dropped if this object is gone by then (~Preview joins the worker
    // first, so no call is posted after it).
    QMetaObject::invokeMethod(this, [this, u] { deliver(u); }, Qt::QueuedConnection);
}

void Preview::onProgress(uint64_t revision, const ProgressReport& r) {
    // Reports come at most every ~1% of a step: posting each is cheap.
    QMetaObject::invokeMethod(this, [this, revision, r] { emit progressed(revision, r); }, Qt::QueuedConnection);
}

void Preview::onPartial(uint64_t revision, const ImageRgb& image) {
    auto display = currentDisplay();
    if (!display) return;
    QImage q;
    try {
        q = toDisplayImage(image, *display);
    } catch (const std::exception&) {
        return;  // the final result reports display errors
    }
    QMetaObject::invokeMethod(this, [this, revision, q] { emit partial(revision, q); }, Qt::QueuedConnection);
}

std::shared_ptr<const DisplayTransform> Preview::currentDisplay() const {
    std::lock_guard lock(displayMutex_);
    return display_;
}

QString Preview::setDisplay(const DisplaySettings& settings) {
    try {
        auto next = std::make_shared<const DisplayTransform>(settings);
        std::lock_guard lock(displayMutex_);
        display_ = std::move(next);
        settings_ = settings;
        return {};
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
}

std::vector<std::string> Preview::displays() const {
    auto d = currentDisplay();
    return d ? d->displays() : std::vector<std::string>{};
}

std::vector<std::string> Preview::views(const std::string& display) const {
    auto d = currentDisplay();
    if (!d) return {};
    try {
        return d->views(display);
    } catch (const std::exception&) {
        return {};
    }
}

std::string Preview::display() const {
    auto d = currentDisplay();
    return d ? d->display() : std::string();
}

std::string Preview::view() const {
    auto d = currentDisplay();
    return d ? d->view() : std::string();
}

void Preview::deliver(const PreviewUpdate& u) {
    if (u.revision < shownRevision_) return;  // an older graph than the one on screen
    shownRevision_ = u.revision;
    emit updated(u);
}

}  // namespace envy::gui
