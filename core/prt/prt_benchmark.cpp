#include "core/prt/prt_benchmark.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include "core/envmap/convert.h"
#include "core/prt/dense_render.h"
#include "core/prt/prt_cache.h"
#include "core/util/error.h"

namespace envy::bench {

namespace {

using Clock = std::chrono::steady_clock;

// Threads TBB will use here: the arena's, unless a tbb::global_control caps it lower.
int threadCount() {
    return int(
        std::min<size_t>(size_t(tbb::this_task_arena::max_concurrency()),
                         tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
}

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double toMb(double bytes) { return bytes / (1024.0 * 1024.0); }

// CPU time of the whole process, ms: on a shared machine, CPU time ÷ threads estimates what
// the wall time would be with the cores to ourselves (time spent descheduled is not counted).
double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

struct Runs {
    std::vector<double> wall, cpu;  // ms; cpu already divided by the thread count
};

// Times \p fn: one warm-up call, then \p runs timed calls.
template <class F>
Runs timeRuns(int runs, F&& fn) {
    fn();
    Runs r;
    const double threads = double(threadCount());
    for (int i = 0; i < std::max(1, runs); ++i) {
        const auto t0 = Clock::now();
        const double c0 = processCpuMs();
        fn();
        r.wall.push_back(msSince(t0));
        r.cpu.push_back((processCpuMs() - c0) / threads);
    }
    return r;
}

struct AlignedDoubles {
    explicit AlignedDoubles(size_t n)
        : n(n), p(static_cast<double*>(std::aligned_alloc(64, (n * 8 + 63) / 64 * 64))) {
        if (!p) throw std::bad_alloc();
    }
    ~AlignedDoubles() { std::free(p); }
    size_t n;
    double* p;
};

}  // namespace

double median(std::vector<double> s) {
    if (s.empty()) return 0;
    std::sort(s.begin(), s.end());
    const size_t m = s.size() / 2;
    return s.size() % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
}

Bandwidth measureBandwidth(size_t arrayBytes, int runs) {
    const size_t n = std::max<size_t>(1024, arrayBytes / sizeof(double));
    AlignedDoubles a(n), b(n), c(n);
    const int threads = threadCount();
    // One contiguous slice per thread, first touched by the thread that streams it later.
    const size_t slices = size_t(threads);
    auto each = [&](auto&& body) {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, slices, 1),
            [&](const tbb::blocked_range<size_t>& r) {
                for (size_t s = r.begin(); s < r.end(); ++s) body(s * n / slices, (s + 1) * n / slices);
            },
            tbb::static_partitioner());
    };
    each([&](size_t i0, size_t i1) {
        for (size_t i = i0; i < i1; ++i) a.p[i] = 0, b.p[i] = 1.0, c.p[i] = 2.0;
    });
    const double s = 3.0;
    double bestTriad = 0, bestRead = 0, cpuTriad = 0, cpuRead = 0;
    std::vector<double> sums(slices);
    for (int r = 0; r < std::max(1, runs); ++r) {
        auto t0 = Clock::now();
        double c0 = processCpuMs();
        each([&](size_t i0, size_t i1) {
            double* __restrict A = a.p;
            const double* __restrict B = b.p;
            const double* __restrict C = c.p;
            for (size_t i = i0; i < i1; ++i) A[i] = B[i] + s * C[i];
        });
        bestTriad = std::max(bestTriad, 3.0 * 8.0 * double(n) / (msSince(t0) * 1e6));
        cpuTriad = std::max(cpuTriad, 3.0 * 8.0 * double(n) / ((processCpuMs() - c0) / threads * 1e6));
        t0 = Clock::now();
        c0 = processCpuMs();
        each([&](size_t i0, size_t i1) {
            double acc[8] = {};
            size_t i = i0;
            for (; i + 8 <= i1; i += 8)
                for (int q = 0; q < 8; ++q) acc[q] += b.p[i + q] + c.p[i + q];
            for (; i < i1; ++i) acc[0] += b.p[i] + c.p[i];
            double t = 0;
            for (double v : acc) t += v;
            sums[i0 * slices / n] = t;
        });
        bestRead = std::max(bestRead, 2.0 * 8.0 * double(n) / (msSince(t0) * 1e6));
        cpuRead = std::max(cpuRead, 2.0 * 8.0 * double(n) / ((processCpuMs() - c0) / threads * 1e6));
    }
    // Keep the read loop's result alive so it is not optimised away.
    double check = 0;
    for (double v : sums) check += v;
    if (check != 3.0 * double(n)) throw Error("bench", "bandwidth probe computed a wrong sum");
    return {bestTriad, bestRead, cpuTriad, cpuRead, arrayBytes, threads};
}

nlohmann::json toJson(const Bandwidth& b) {
    return {{"triad_gbs", b.triadGBs},
            {"read_gbs", b.readGBs},
            {"triad_cpu_gbs", b.triadCpuGBs},
            {"read_cpu_gbs", b.readCpuGBs},
            {"array_mb", toMb(double(b.arrayBytes))},
            {"threads", b.threads}};
}

nlohmann::json benchRelight(const CompressedTransport& t, const CubeMap& env, int runs, Kernel kernel) {
    const Kernel k = resolveKernel(kernel);
    WaveletLight light;
    const Runs prep = timeRuns(runs, [&] { light = prepareLight(env, t.lightFaceRes()); });
    std::vector<ImageRgb> out(1);
    const WaveletLight* one[] = {&light};
    const Runs mult = timeRuns(runs, [&] { relightInto(t, one, out, k); });
    // Two layers (foreground and background of a selection) in one pass.
    const WaveletLight other = prepareLight(env * Rgb(0.5f), t.lightFaceRes());
    const WaveletLight* two[] = {&light, &other};
    std::vector<ImageRgb> out2(2);
    const Runs layers = timeRuns(runs, [&] { relightInto(t, two, out2, k); });
    std::vector<double> total, totalCpu;
    for (size_t i = 0; i < mult.wall.size(); ++i) {
        total.push_back(mult.wall[i] + prep.wall[i]);
        totalCpu.push_back(mult.cpu[i] + prep.cpu[i]);
    }
    return {{"relight_ms", median(total)},
            {"relight_min_ms", *std::min_element(total.begin(), total.end())},
            {"relight_cpu_ms", median(totalCpu)},
            {"relight_multiply_ms", median(mult.wall)},
            {"relight_multiply_cpu_ms", median(mult.cpu)},
            {"relight_prepare_ms", median(prep.wall)},
            {"relight_layers2_ms", median(layers.wall)},
            {"relight_layers2_cpu_ms", median(layers.cpu)},
            {"kernel", toString(k)},
            {"threads", threadCount()},
            {"runs", runs}};
}

nlohmann::json benchDense(const TransportSource& source, const CubeMap& env, int runs) {
    std::vector<double> wall, mult;
    const CubeMap light = env.faceRes() == source.lightFaceRes() ? env : resample(env, source.lightFaceRes());
    for (int r = 0; r < std::max(1, runs); ++r) {
        DenseTiming timing;
        renderDense(source, std::span<const CubeMap>(&light, 1), {}, &timing);
        wall.push_back(timing.wallMs);
        mult.push_back(timing.multiplyMs);
    }
    return {{"relight_dense_ms", median(wall)},
            {"relight_dense_multiply_ms", median(mult)},
            {"dense_runs", runs}};
}

nlohmann::json relightBound(const CompressedTransport& t, const Bandwidth& b) {
    const double bytes = double(t.bytesPerRelight());
    return {{"relight_bound_ms", bytes / (b.triadGBs * 1e6)},
            {"relight_bound_read_ms", bytes / (b.readGBs * 1e6)},
            {"relight_bound_cpu_ms", bytes / (b.triadCpuGBs * 1e6)},
            {"relight_mb_read", toMb(bytes)},
            {"cache_mb", toMb(bytes)}};
}

namespace {

// Exact renders of every map, one pass over the source.
std::vector<ImageRgb> exactRenders(const TransportSource& source, std::span<const NamedMap> maps,
                                   ProgressFn progress) {
    std::vector<CubeMap> cubes;
    for (const auto& m : maps) cubes.push_back(m.map);
    return renderDense(source, cubes, std::move(progress));
}

}  // namespace

nlohmann::json benchError(const TransportSource& source, std::span<const NamedMap> maps,
                          std::span<const int> terms, const CompressionSettings& base, ProgressFn progress) {
    const std::vector<ImageRgb> exact = exactRenders(source, maps, progress);
    std::vector<CompressionSettings> settings;
    for (int k : terms) {
        CompressionSettings s = base;
        s.terms = k;
        settings.push_back(s);
    }
    nlohmann::json worst = nlohmann::json::object(), byMap = nlohmann::json::object();
    // One compression at a time keeps peak memory at one transport (1000 terms of 256² pixels
    // is 0.5 GB); each costs a pass over the source.
    for (size_t i = 0; i < settings.size(); ++i) {
        const CompressedTransport c = compress(source, settings[i], progress);
        const std::string key = std::to_string(terms[i]);
        double w = 0;
        for (size_t m = 0; m < maps.size(); ++m) {
            const double e = relativeL2Error(relight(c, maps[m].map), exact[m]);
            byMap[maps[m].name][key] = e;
            w = std::max(w, e);
        }
        worst[key] = w;
    }
    return {{"prt_rel_error", worst}, {"prt_rel_error_by_map", byMap}};
}

nlohmann::json benchRgbModes(const TransportSource& source, std::span<const NamedMap> maps,
                             std::span<const int> terms, int runs, ProgressFn progress) {
    const std::vector<ImageRgb> exact = exactRenders(source, maps, progress);
    nlohmann::json rows = nlohmann::json::array();
    for (int k : terms)
        for (RgbMode mode : {RgbMode::Luminance, RgbMode::MaxChannel, RgbMode::PerChannel}) {
            CompressionSettings s;
            s.terms = k;
            s.rgb = mode;
            const CompressedTransport c = compress(source, s, progress);
            double w = 0;
            for (size_t m = 0; m < maps.size(); ++m)
                w = std::max(w, relativeL2Error(relight(c, maps[m].map), exact[m]));
            const nlohmann::json timing = benchRelight(c, maps[0].map, runs);
            rows.push_back({{"rgb", toString(mode)},
                            {"terms", k},
                            {"worst_rel_error", w},
                            {"cache_mb", toMb(double(c.bytesPerRelight()))},
                            {"relight_multiply_ms", timing["relight_multiply_ms"]}});
        }
    return {{"rgb_modes", rows}};
}

nlohmann::json benchLightTerms(const TransportSource& source, const CompressedTransport& transport,
                               std::span<const NamedMap> maps, std::span<const int> lightTerms) {
    const std::vector<ImageRgb> exact = exactRenders(source, maps, {});
    nlohmann::json rows = nlohmann::json::array();
    for (int m : lightTerms) {
        double w = 0;
        for (size_t i = 0; i < maps.size(); ++i)
            w = std::max(
                w, relativeL2Error(relight(transport, prepareLight(maps[i].map, transport.lightFaceRes(), m)),
                                   exact[i]));
        rows.push_back({{"m", m}, {"worst_rel_error", w}});
    }
    return {{"light_terms", rows}};
}

nlohmann::json runBench(const TransportSource& source, std::span<const NamedMap> maps,
                        const BenchSettings& settings, ProgressFn progress) {
    if (maps.empty()) throw Error("bench", "no environment maps to relight");
    nlohmann::json out = nlohmann::json::object();
    const auto t0 = Clock::now();
    CompressedTransport t;
    nlohmann::json cache = nlohmann::json::object();
    if (!settings.cacheDir.empty()) {
        bool built = false;
        std::string warning;
        t = openOrBuild(source, settings.compression, settings.cacheDir, progress, &built, &warning);
        cache = {{"path", prtCachePath(settings.cacheDir, source.key(), settings.compression)},
                 {"built", built},
                 {"warning", warning}};
    } else {
        t = compress(source, settings.compression, progress);
    }
    out["cache"] = cache;
    out["compress_or_load_ms"] = msSince(t0);
    out["compression"] = {{"terms", settings.compression.terms},
                          {"selection", toString(settings.compression.selection)},
                          {"rgb", toString(settings.compression.rgb)},
                          {"budget", toString(settings.compression.budget)}};
    out["transport"] = {{"width", source.width()},
                        {"height", source.height()},
                        {"light_face_res", source.lightFaceRes()},
                        {"texels", source.texelCount()},
                        {"stored_terms", t.termCount()}};
    const Bandwidth bw = measureBandwidth(settings.bandwidthArrayBytes);
    out["bandwidth"] = toJson(bw);
    out.update(relightBound(t, bw));
    out.update(benchRelight(t, maps[0].map, settings.runs, settings.kernel));
    out["relight_over_bound"] =
        out["relight_multiply_ms"].get<double>() / out["relight_bound_ms"].get<double>();
    out["relight_over_bound_cpu"] =
        out["relight_multiply_cpu_ms"].get<double>() / out["relight_bound_cpu_ms"].get<double>();
    if (settings.denseRuns > 0) out.update(benchDense(source, maps[0].map, settings.denseRuns));
    if (!settings.errorTerms.empty())
        out.update(benchError(source, maps, settings.errorTerms, settings.compression, progress));
    return out;
}

}  // namespace envy::bench
