#pragma once
/// \file Relighting benchmarks, as library functions for `envylight bench` (docs/prt.md,
/// "Reading the bench").
///
/// Every function returns nlohmann::json pieces whose keys are those of
/// `envylight bench --json`: relight_ms, relight_dense_ms, relight_bound_ms, cache_mb and
/// prt_rel_error (an object keyed by term count, each value the worst relative L2 error over
/// the maps given), plus details under other keys. Times are medians over runs after one
/// warm-up run, in milliseconds, on all TBB threads. Keys ending in _cpu_ms are the same
/// runs timed by process CPU time ÷ threads: on a shared machine they estimate the time
/// with the cores to ourselves (time spent descheduled is not counted).
///
/// For timing at the paper's settings before a ray-traced transport exists, pass a
/// SyntheticTransport(256, 256, 64) (core/prt/synthetic_transport.h) as the source.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/prt/compressed_transport.h"
#include "core/prt/relight.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy::bench {

/// An environment map and the name it is reported under ("sunset", "forest", …).
struct NamedMap {
    std::string name;
    CubeMap map;
};

/// What a STREAM-style probe measured.
struct Bandwidth {
    double triadGBs = 0;     ///< a[i] = b[i] + s·c[i], 3 × 8 bytes per element (STREAM's count)
    double readGBs = 0;      ///< Σ b[i] + c[i], read-only, 2 × 8 bytes per element
    double triadCpuGBs = 0;  ///< the triad timed by CPU time ÷ threads
    double readCpuGBs = 0;   ///< the read probe timed by CPU time ÷ threads
    size_t arrayBytes = 0;
    int threads = 0;
};

/// Measures memory bandwidth on all TBB threads (the machine's two cores) with three
/// \p arrayBytes arrays of doubles; best of \p runs, as STREAM reports.
Bandwidth measureBandwidth(size_t arrayBytes = size_t(256) << 20, int runs = 5);
/// {"triad_gbs", "read_gbs", "triad_cpu_gbs", "read_cpu_gbs", "array_mb", "threads"}.
nlohmann::json toJson(const Bandwidth& b);

/// Median (and min) of \p samples.
double median(std::vector<double> samples);

/// Per-frame relight of \p env (any resolution) with \p transport:
/// {"relight_ms": prepare + multiply, "relight_cpu_ms", "relight_multiply_ms",
/// "relight_multiply_cpu_ms", "relight_prepare_ms" (resample + Haar), "relight_layers2_ms" and
/// "relight_layers2_cpu_ms" (two layers in one pass), "relight_min_ms", "kernel", "threads",
/// "runs"}.
nlohmann::json benchRelight(const CompressedTransport& transport, const CubeMap& env, int runs = 7,
                            Kernel kernel = Kernel::Auto);

/// The exact T·L over all texels, streaming \p source: {"relight_dense_ms" (the whole pass,
/// rows read or generated), "relight_dense_multiply_ms" (the multiply alone), "dense_runs"}.
nlohmann::json benchDense(const TransportSource& source, const CubeMap& env, int runs = 5);

/// The relight lower bound: bytes a relight reads ÷ bandwidth. {"relight_bound_ms" (triad
/// bandwidth), "relight_bound_read_ms" (read bandwidth), "relight_bound_cpu_ms" (CPU-timed
/// triad), "relight_mb_read", "cache_mb"}.
nlohmann::json relightBound(const CompressedTransport& transport, const Bandwidth& bandwidth);

/// Relative L2 error of the PRT image against the exact render for each term count and map,
/// compressing with \p base (terms replaced) in one pass over \p source:
/// {"prt_rel_error": {"100": worst over maps, …}, "prt_rel_error_by_map": {"sunset": {"100": …}}}.
nlohmann::json benchError(const TransportSource& source, std::span<const NamedMap> maps,
                          std::span<const int> terms, const CompressionSettings& base = {},
                          ProgressFn progress = {});

/// The RGB-handling study behind docs/prt.md: for each RgbMode at each term count, the worst
/// error over \p maps, the compressed size and the relight time:
/// {"rgb_modes": [{"rgb", "terms", "worst_rel_error", "cache_mb", "relight_multiply_ms"}, …]}.
nlohmann::json benchRgbModes(const TransportSource& source, std::span<const NamedMap> maps,
                             std::span<const int> terms, int runs = 5, ProgressFn progress = {});

/// Effect of keeping only the M largest light coefficients (Ng et al.) at \p transport's
/// setting: {"light_terms": [{"m", "worst_rel_error"}, …]} (m = 0: all).
nlohmann::json benchLightTerms(const TransportSource& source, const CompressedTransport& transport,
                               std::span<const NamedMap> maps, std::span<const int> lightTerms);

/// What runBench() does.
struct BenchSettings {
    CompressionSettings compression;  ///< the transport timed (paper: 500 terms)
    std::string cacheDir;             ///< empty: compress in memory, no cache file
    int runs = 7;                     ///< sparse relight runs (median)
    int denseRuns = 5;                ///< dense relight runs (0: skip)
    std::vector<int> errorTerms = {100, 200, 500, 1000};
    Kernel kernel = Kernel::Auto;
    size_t bandwidthArrayBytes = size_t(256) << 20;
};

/// Everything `envylight bench --json` reports, for \p source and \p maps (the first map is
/// the one timed): relight_ms, relight_dense_ms, relight_bound_ms, cache_mb, prt_rel_error
/// and the details above, plus "relight_over_bound" (multiply ÷ bound, wall and _cpu),
/// "bandwidth", "compression", "transport" (sizes) and "cache" ({"path", "built",
/// "warning"}). Throws envy::Error when \p maps is empty.
nlohmann::json runBench(const TransportSource& source, std::span<const NamedMap> maps,
                        const BenchSettings& settings, ProgressFn progress = {});

}  // namespace envy::bench
