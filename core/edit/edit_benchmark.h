#pragma once
/// \file Selection and edit timings, as a library function for `envylight bench`
/// (docs/selection-and-edits.md, "Speed").
///
/// Returns nlohmann::json with the keys of `envylight bench --json`:
///
///     select_ms: {cold, warm}       strokes → layers; cold: the stroked rows not yet in
///                                   the store (computed on first read), warm: in it
///     edit_ms: {brightness, contrast, rotate, translate_highlight, translate_shadow,
///               blur, sharpen, fill_in}     blur is the worst over blur_ms_by_k
///
/// plus details: blur_ms_by_k (the foreground: a sun), blur_dense_ms_by_k (a dense layer:
/// the whole sky; edit_ms.blur is the worst of both), blur_dense_fast_ms_by_k (the same
/// with BlurSettings::sourceSigmaRatio = 1, for comparison), fill_in_large_ms (a 60° cap, many
/// boundary × interior texels), select_rows_ms (reading and averaging the rows alone),
/// selected_texels, stroke_pixels, settings, and cpu_ms with the same keys in process
/// CPU time (all threads), which unlike wall time does not grow when other programs
/// share the cores. Times are medians over `repeats` runs after a warm-up, in
/// milliseconds, with TBB limited to `threads` threads. Both functions set glibc to keep
/// freed memory (M_MMAP_THRESHOLD, M_TRIM_THRESHOLD), as the CLI and GUI should at start.
///
/// By default everything runs on a procedural scene built here (a glossy ground and a
/// sphere occluder under a perspective camera, a sky with a small sun) whose transport
/// rows are ray traced with Embree on first read and kept: exactly the "in the store /
/// not yet stored" distinction of the paper's §4, without a precompute.
#include <nlohmann/json.hpp>
#include <vector>

#include "core/util/progress.h"

namespace envy {
class TransportSource;
class CubeMap;
struct Scene;
struct StrokeSet;
}  // namespace envy

namespace envy::bench {

struct EditBenchmarkOptions {
    int editFaceRes = 128;   ///< M: the paper edits at 128² per face
    int lightFaceRes = 32;   ///< N of the procedural transport
    int imageSize = 256;     ///< procedural image is imageSize² pixels
    int strokePixels = 500;  ///< in + out stroke pixels, about
    int repeats = 5;
    int threads = 2;  ///< TBB threads (0: TBB's default)
    std::vector<double> blurK{1, 10, 100, 600, 2500, 10000};
};

/// Runs the benchmark on the procedural scene (see file comment).
nlohmann::json benchEdits(const EditBenchmarkOptions& options = {}, ProgressFn progress = {});

/// select_ms {cold, warm} (and select_rows_ms, selected_texels) on a real transport store:
/// cold is the first selection (rows read from the store's file), warm the median of
/// \p repeats more (rows in its row cache). \p env must be at the edit resolution.
nlohmann::json benchSelection(const TransportSource& transport, const CubeMap& env, const StrokeSet& strokes,
                              float meanAlbedo, int repeats = 5, int threads = 2);

}  // namespace envy::bench
