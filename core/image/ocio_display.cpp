#include "core/image/ocio_display.h"

#include <OpenColorIO/OpenColorIO.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "core/util/error.h"

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace envy {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "ImageRgb pixels are passed to OCIO as packed float RGB");

namespace {

bool isFile(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

/// The directory of the running executable (Linux /proc/self/exe), empty if unknown.
fs::path exeDir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

/// The source tree this library was built from (core/CMakeLists.txt defines the default config
/// path inside it).
fs::path sourceRoot() {
#ifdef ENVY_DEFAULT_OCIO_CONFIG
    return fs::path(ENVY_DEFAULT_OCIO_CONFIG).parent_path().parent_path().parent_path();
#else
    return fs::path();
#endif
}

std::string firstExisting(const std::vector<fs::path>& candidates) {
    for (const fs::path& p : candidates)
        if (!p.empty() && isFile(p)) return fs::weakly_canonical(p).string();
    return std::string();
}

std::string quotedList(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
    return s.empty() ? "none" : s;
}

/// Loaded configs by path, reloaded when the file changes: a viewer rebuilds its transform on
/// every exposure change, and parsing a config each time would be wasted work.
OCIO::ConstConfigRcPtr loadConfig(const std::string& path) {
    static std::mutex mutex;
    static std::map<std::string, std::pair<fs::file_time_type, OCIO::ConstConfigRcPtr>> cache;
    std::error_code ec;
    if (!isFile(path)) throw Error(path, "cannot open OCIO config (no such file)");
    const fs::file_time_type mtime = fs::last_write_time(path, ec);
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(path);
    if (it != cache.end() && it->second.first == mtime) return it->second.second;
    try {
        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(path.c_str());
        config->validate();
        cache[path] = {mtime, config};
        return config;
    } catch (const OCIO::Exception& e) {
        throw Error(path, std::string("cannot load OCIO config (") + e.what() + ")");
    }
}

std::vector<std::string> displaysOf(const OCIO::ConstConfigRcPtr& c) {
    std::vector<std::string> out;
    for (int i = 0; i < c->getNumDisplays(); ++i) out.emplace_back(c->getDisplay(i));
    return out;
}

std::vector<std::string> viewsOf(const OCIO::ConstConfigRcPtr& c, const std::string& display) {
    std::vector<std::string> out;
    for (int i = 0; i < c->getNumViews(display.c_str()); ++i)
        out.emplace_back(c->getView(display.c_str(), i));
    return out;
}

std::vector<std::string> looksOf(const OCIO::ConstConfigRcPtr& c) {
    std::vector<std::string> out;
    for (int i = 0; i < c->getNumLooks(); ++i) out.emplace_back(c->getLookNameByIndex(i));
    return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
}

/// Checks every look of an OCIO look list ("a, -b : c"; '+'/'-' give the direction).
void checkLooks(const std::string& where, const OCIO::ConstConfigRcPtr& c, const std::string& looks) {
    size_t start = 0;
    while (start <= looks.size()) {
        size_t end = looks.find_first_of(",:", start);
        if (end == std::string::npos) end = looks.size();
        std::string name = looks.substr(start, end - start);
        name.erase(0, name.find_first_not_of(" \t"));
        name.erase(name.find_last_not_of(" \t") + 1);
        if (!name.empty() && (name[0] == '+' || name[0] == '-')) name.erase(0, 1);
        if (name.empty() || !c->getLook(name.c_str()))
            throw Error(where, "unknown look \"" + name + "\" (looks: " + quotedList(looksOf(c)) + ")");
        start = end + 1;
    }
}

}  // namespace

const std::vector<std::string>& displayChannelsNames() {
    static const std::vector<std::string> names = {"rgb", "r", "g", "b", "luminance"};
    return names;
}

const char* displayChannelsName(DisplayChannels c) { return displayChannelsNames()[size_t(c)].c_str(); }

bool parseDisplayChannels(const std::string& name, DisplayChannels& out) {
    const std::vector<std::string>& names = displayChannelsNames();
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) {
            out = DisplayChannels(i);
            return true;
        }
    return false;
}

namespace {

/// The 3×3 matrix (row-major, in OCIO's 4×4 layout) that puts \p c into all three channels;
/// luminance uses the Rec.709 Y weights, the config's scene-linear primaries.
std::array<double, 16> channelMatrix(DisplayChannels c) {
    double w[3] = {0, 0, 0};
    switch (c) {
        case DisplayChannels::Red: w[0] = 1; break;
        case DisplayChannels::Green: w[1] = 1; break;
        case DisplayChannels::Blue: w[2] = 1; break;
        case DisplayChannels::Luminance: w[0] = 0.2126, w[1] = 0.7152, w[2] = 0.0722; break;
        case DisplayChannels::RGB: break;
    }
    std::array<double, 16> m{};
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) m[size_t(4 * r + k)] = w[k];
    m[15] = 1;
    return m;
}

}  // namespace

struct DisplayTransform::Impl {
    std::string configPath, display, view, look;
    float exposure = 0.0f;
    float gamma = 1.0f;
    DisplayChannels channels = DisplayChannels::RGB;
    OCIO::ConstConfigRcPtr config;
    OCIO::ConstProcessorRcPtr processor;
    OCIO::ConstCPUProcessorRcPtr cpu;
};

DisplayTransform::DisplayTransform(const DisplaySettings& s) {
    auto impl = std::make_shared<Impl>();
    impl->configPath = resolveOcioConfigPath(s.config);
    const std::string& where = impl->configPath;
    impl->config = loadConfig(where);
    const OCIO::ConstConfigRcPtr& c = impl->config;

    const std::vector<std::string> displays = displaysOf(c);
    impl->display = s.display.empty() ? std::string(c->getDefaultDisplay()) : s.display;
    if (!contains(displays, impl->display))
        throw Error(where,
                    "unknown display \"" + impl->display + "\" (displays: " + quotedList(displays) + ")");
    const std::vector<std::string> views = viewsOf(c, impl->display);
    impl->view = s.view.empty() ? std::string(c->getDefaultView(impl->display.c_str())) : s.view;
    if (!contains(views, impl->view))
        throw Error(where, "unknown view \"" + impl->view + "\" for display \"" + impl->display +
                               "\" (views: " + quotedList(views) + ")");
    if (!s.look.empty()) checkLooks(where, c, s.look);
    if (!std::isfinite(s.exposure)) throw Error(where, "exposure must be a finite number of stops");
    if (!std::isfinite(s.gamma) || !(s.gamma > 0.0f)) throw Error(where, "gamma must be a positive finite number");
    if (int(s.channels) < 0 || int(s.channels) > int(DisplayChannels::Luminance)) throw Error(where, "unknown channel view");
    impl->look = s.look;
    impl->exposure = s.exposure;
    impl->gamma = s.gamma;
    impl->channels = s.channels;
    if (!c->getColorSpace(OCIO::ROLE_SCENE_LINEAR))
        throw Error(where, "the OCIO config has no scene_linear role (envyLight's images are scene-linear)");

    try {
        // OCIO's viewing pipeline: exposure in scene-linear ("linear CC"), then the look in its
        // process space, then the display's view.
        auto dvt = OCIO::DisplayViewTransform::Create();
        dvt->setSrc(OCIO::ROLE_SCENE_LINEAR);
        dvt->setDisplay(impl->display.c_str());
        dvt->setView(impl->view.c_str());
        auto pipeline = OCIO::LegacyViewingPipeline::Create();
        pipeline->setDisplayViewTransform(dvt);
        // In scene-linear: the channel view first (so R shows the red radiance as grey
        // through the view, and Y is the luminance of the linear colour), then the exposure.
        auto linearCC = OCIO::GroupTransform::Create();
        if (s.channels != DisplayChannels::RGB) {
            auto m = OCIO::MatrixTransform::Create();
            m->setMatrix(channelMatrix(s.channels).data());
            linearCC->appendTransform(m);
        }
        if (s.exposure != 0.0f) {
            auto ec = OCIO::ExposureContrastTransform::Create();
            ec->setStyle(OCIO::EXPOSURE_CONTRAST_LINEAR);  // linear style: out = in · 2^exposure
            ec->setExposure(s.exposure);
            linearCC->appendTransform(ec);
        }
        if (linearCC->getNumTransforms() > 0) pipeline->setLinearCC(linearCC);
        if (s.gamma != 1.0f) {
            // On display-encoded values: v^(1/gamma); negatives are clamped to 0 (OCIO's default).
            auto e = OCIO::ExponentTransform::Create();
            const double p = 1.0 / double(s.gamma);
            const double v[4] = {p, p, p, 1.0};
            e->setValue(v);
            pipeline->setDisplayCC(e);
        }
        if (!s.look.empty()) {
            pipeline->setLooksOverride(s.look.c_str());
            pipeline->setLooksOverrideEnabled(true);
        }
        impl->processor = pipeline->getProcessor(c);
        impl->cpu = impl->processor->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_F32, OCIO::BIT_DEPTH_F32,
                                                              OCIO::OPTIMIZATION_DEFAULT);
    } catch (const OCIO::Exception& e) {
        throw Error(where, "cannot build the display transform for display \"" + impl->display +
                               "\", view \"" + impl->view + "\" (" + e.what() + ")");
    }
    impl_ = std::move(impl);
}

void DisplayTransform::applyInPlace(float* rgb, size_t pixels) const {
    // OCIO's CPU processor is thread-safe; chunks of 16k pixels amortise its per-call set-up.
    constexpr size_t kChunk = 16384;
    const size_t chunks = (pixels + kChunk - 1) / kChunk;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const size_t begin = i * kChunk, n = std::min(kChunk, pixels - begin);
            OCIO::PackedImageDesc desc(rgb + 3 * begin, long(n), 1, 3);
            impl_->cpu->apply(desc);
        }
    });
}

void DisplayTransform::apply(const ImageRgb& linear, std::vector<float>& rgb) const {
    const float* src = reinterpret_cast<const float*>(linear.pixels.data());
    rgb.assign(src, src + 3 * linear.pixels.size());
    applyInPlace(rgb.data(), linear.pixels.size());
}

void DisplayTransform::apply(const ImageRgb& linear, std::vector<uint8_t>& rgb8) const {
    std::vector<float> f;
    apply(linear, f);
    rgb8.resize(f.size());
    for (size_t i = 0; i < f.size(); ++i) {
        const float v = f[i];
        // NaN compares false and maps to 0.
        rgb8[i] = v > 0.0f ? uint8_t(std::min(v, 1.0f) * 255.0f + 0.5f) : uint8_t(0);
    }
}

Rgb DisplayTransform::apply(const Rgb& linear) const {
    float px[3] = {linear.r, linear.g, linear.b};
    impl_->cpu->applyRGB(px);
    return Rgb(px[0], px[1], px[2]);
}

const std::string& DisplayTransform::configPath() const { return impl_->configPath; }
const std::string& DisplayTransform::display() const { return impl_->display; }
const std::string& DisplayTransform::view() const { return impl_->view; }
const std::string& DisplayTransform::look() const { return impl_->look; }
float DisplayTransform::exposure() const { return impl_->exposure; }
float DisplayTransform::gamma() const { return impl_->gamma; }
DisplayChannels DisplayTransform::channels() const { return impl_->channels; }
std::string DisplayTransform::cacheId() const { return impl_->cpu->getCacheID(); }
std::vector<std::string> DisplayTransform::displays() const { return displaysOf(impl_->config); }
std::vector<std::string> DisplayTransform::looks() const { return looksOf(impl_->config); }

std::vector<std::string> DisplayTransform::views(const std::string& display) const {
    const std::vector<std::string> all = displaysOf(impl_->config);
    if (!contains(all, display))
        throw Error(impl_->configPath,
                    "unknown display \"" + display + "\" (displays: " + quotedList(all) + ")");
    return viewsOf(impl_->config, display);
}

std::string resolveOcioConfigPath(const std::string& explicitPath) {
    if (!explicitPath.empty()) return explicitPath;
    if (const char* env = std::getenv("OCIO"); env && *env) return env;
    const std::string project = projectOcioConfigPath();
    if (project.empty())
        throw Error(
            "no OCIO config found: $OCIO is not set and envyLight's config/ocio/config.ocio is neither "
            "beside the executable nor in the source tree; pass a config path");
    return project;
}

std::string projectOcioConfigPath() {
    const fs::path exe = exeDir();
    std::vector<fs::path> candidates;
    if (!exe.empty()) {
        candidates.push_back(exe / "../share/envylight/ocio/config.ocio");
        candidates.push_back(exe / "../../config/ocio/config.ocio");
    }
#ifdef ENVY_DEFAULT_OCIO_CONFIG
    candidates.emplace_back(ENVY_DEFAULT_OCIO_CONFIG);
#endif
    return firstExisting(candidates);
}

std::string blenderOcioConfigPath() {
    const fs::path exe = exeDir(), src = sourceRoot();
    std::vector<fs::path> candidates;
    if (!exe.empty()) candidates.push_back(exe / "../../data/samples/ocio/config.ocio");
    if (!src.empty()) candidates.push_back(src / "data/samples/ocio/config.ocio");
    candidates.emplace_back("/usr/share/blender/datafiles/colormanagement/config.ocio");
    return firstExisting(candidates);
}

}  // namespace envy
