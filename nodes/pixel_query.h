#pragma once
/// \file The viewer's hover readout of a rendered pixel, without a widget: which light
/// directions light it most under the map its Render shows (the pixel's exact transport
/// row times the map, core/transport/pixel_lighting.h).
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "core/envmap/cubemap.h"
#include "core/transport/pixel_lighting.h"
#include "nodes/evaluator.h"

namespace envy::nodes {

class RenderPixelQuery {
public:
    /// \p evaluator outlives the query.
    explicit RenderPixelQuery(Evaluator& evaluator) : evaluator_(evaluator) {}

    /// The \p count texels that light pixel (\p x, \p y) of envy.Render \p render of \p g at
    /// \p frame most, under the light that Render shows ("show" at \p frame). Nothing while
    /// the render, its scene or its light are not in the evaluator's cache — the query never
    /// starts an evaluation, so a GUI thread may call it — or outside the image. Throws
    /// envy::Error if \p render is not a Render. Thread-safe.
    std::optional<PixelLighting> query(const GraphData& g, const std::string& render, int frame, int x, int y, int count);

private:
    Evaluator& evaluator_;
    std::mutex mu_;
    uint64_t lightKey_ = 0;  // the Render's cache key the light below was made for
    CubeMap light_;          // its map at the transport's light resolution
};

}  // namespace envy::nodes
