#pragma once
/// \file The exact render B_p = Σ_j T[p][j]·L_j over every light texel, streaming the
/// transport rows once: the reference the PRT error is measured against and the
/// "dense" relight time of the benchmark.
#include <span>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy {

/// Where a dense render spent its time.
struct DenseTiming {
    double wallMs = 0;      ///< the whole pass, reading / generating rows included
    double multiplyMs = 0;  ///< inside the multiply only (summed over blocks)
};

/// One exact image per map, in one pass over \p source. Maps of another resolution are
/// resampled to the light resolution first (envy::resample), as relighting does.
std::vector<ImageRgb> renderDense(const TransportSource& source, std::span<const CubeMap> maps,
                                  ProgressFn progress = {}, DenseTiming* timing = nullptr);
/// renderDense() of a single map.
ImageRgb renderDense(const TransportSource& source, const CubeMap& map, ProgressFn progress = {});

/// ‖a − b‖₂ / ‖b‖₂ over all pixels and channels (0 when both are zero); throws
/// envy::Error on a size mismatch.
double relativeL2Error(const ImageRgb& a, const ImageRgb& reference);

}  // namespace envy
