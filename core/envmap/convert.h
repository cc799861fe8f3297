#pragma once
/// \file Resampling between environment-map representations.
///
/// Every resampler here supersamples each destination texel over its solid angle and
/// reads the source bilinearly, so ∫L dω is preserved to within a fraction of a percent
/// (tests hold it to 0.5%); box downsampling of cube maps is exact in energy.
#include "core/envmap/cubemap.h"
#include "core/envmap/latlong.h"

namespace envy {

/// Lat-long → cube. \p faceRes 0 picks height/2 (the nearest power of two).
CubeMap latLongToCube(const LatLongMap& src, int faceRes = 0);
/// Cube → lat-long of the given height (width 2·height); 0 picks 2·faceRes.
LatLongMap cubeToLatLong(const CubeMap& src, int height = 0);

/// Box filter by an integer factor (faceRes must divide by it): each destination texel is
/// the solid-angle-weighted mean of its children, so ∫L dω is kept exactly.
CubeMap downsample(const CubeMap& src, int targetFaceRes);
/// Any resolution change: box filter when shrinking by an integer factor, otherwise
/// supersampled bilinear resampling.
CubeMap resample(const CubeMap& src, int targetFaceRes);

/// Top (+Y) and bottom (−Y) hemispheres as two discs side by side, as in the paper's
/// Fig. 1: angular (equidistant) projection, disc radius = \p size/2, seen from above
/// for the top (+X right, −Z up) and from below for the bottom. Outside the discs is 0.
ImageRgb hemispheres(const CubeMap& src, int size);

}  // namespace envy
