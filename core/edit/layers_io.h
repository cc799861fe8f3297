#pragma once
/// \file Layers on disk, for the paper's integrated workflow (§3 "Workflow", §6): export the
/// foreground and background to an external image editor (Nuke, Photoshop, GIMP, Krita) and
/// bring the edited files back with the selection they came from.
///
/// A layer set is a few files beside one base name B (docs/layers-format.md):
///
///     B.fg.exr, B.bg.exr        Lf and Lb: 32-bit float EXR environment maps, lat-long or
///                               cube, with OpenEXR's `envmap` attribute (what editors open)
///     B.mask.exr                the selection mask (optional), in the same layout
///     B.t_in.exr, B.t_out.exr   t̄_in, t̄_out: the strokes' averaged transport rows T̄_j, as
///                               float cube maps at the light resolution (only with a context)
///     B.layers.json             the sidecar: format, version, edit resolution, the files and
///                               what each was written as, and the selection context
///
/// The rows are stored exactly; the transport densities are recomputed from them with
/// transportDensity(), as averageTransport() made them, so a cube-layout set reads back
/// bit-identical. Lat-long files are a resampling: they read back close, not exact.
#include <string>
#include <vector>

#include "core/edit/layers.h"
#include "core/image/image.h"

namespace envy {

/// The sidecar's "format" value and the newest "version" this build reads and writes.
inline constexpr const char* kLayersFormat = "envylight-layers";
/// Version 2 adds the generation: one id per write, in the sidecar and in every file the
/// write made, so that a set torn by an interrupted write (a new foreground beside an old
/// background) is refused instead of read as a mix. Version 1 sets are still read.
inline constexpr int kLayersFormatVersion = 2;
/// The EXR string attribute that carries a file's generation.
inline constexpr const char* kLayersGenerationAttribute = "envylight_generation";

/// The files of a layer set with base name B.
struct LayersFiles {
    std::string sidecar;       ///< B.layers.json
    std::string foreground;    ///< B.fg.exr
    std::string background;    ///< B.bg.exr
    std::string mask;          ///< B.mask.exr
    std::string transportIn;   ///< B.t_in.exr
    std::string transportOut;  ///< B.t_out.exr
};

/// The file names of the set with base name \p base.
LayersFiles layersFiles(const std::string& base);

/// The base name a user's path stands for: "x/shot.layers.json" → "x/shot" (the sidecar
/// itself); "x/" or an existing folder "x" → "x/layers"; anything else is the base as given.
std::string layersBaseName(const std::string& path);

/// How writeLayers() writes the editor-facing files.
struct LayersWriteOptions {
    EnvmapLayout layout = EnvmapLayout::LatLong;  ///< of Lf, Lb and the mask: LatLong or Cube
    int latLongHeight = 0;                        ///< lat-long rows (width 2×); 0: 2·face resolution
};

/// Writes the set \p base: Lf and Lb, the mask when \p mask is not null, the transport files
/// when \p context is not null, and the sidecar. Every file is first written to a temporary
/// beside its target; only when all of them were written are they renamed into place, data
/// files first and the sidecar last, so a failure leaves the previous set as it was.
/// Then the files of the previous set at \p base that this one does not write (a mask, when
/// this set has none) are removed: only files the old sidecar names, and only the set's own
/// names (B.mask.exr, …). Parent folders are not created. Returns the files written, the
/// sidecar last.
///
/// \throws envy::Error naming the file for a write that fails, and at \p base when the maps
///   differ in resolution, the layout is None, or a value is not finite; naming the file for
///   a stale file that cannot be removed (the new set is in place by then).
std::vector<std::string> writeLayers(const std::string& base, const CubeMap& foreground,
                                     const CubeMap& background, const SelectionContext* context,
                                     const CubeMap* mask, const LayersWriteOptions& options = {});
/// writeLayers() of core/edit's Layers (their context included).
std::vector<std::string> writeLayers(const std::string& base, const Layers& layers, const CubeMap* mask,
                                     const LayersWriteOptions& options = {});

/// A layer set read back.
struct LayersFromFiles {
    Layers layers;  ///< at the set's edit resolution; context null when none was written
    CubeMap mask;   ///< empty when the set has none
    /// One line per file that came back in another layout or resolution than written (an
    /// editor saved it so) and was resampled to the edit resolution.
    std::vector<std::string> warnings;
    std::vector<std::string> files;  ///< every file read, the sidecar first
};

/// Reads the set whose sidecar is \p sidecarPath. Files the sidecar names relatively are
/// found beside it. A layer or mask file saved in another layout or size than written is
/// brought to the edit resolution with core/envmap's resamplers (and a warning says so).
///
/// \throws envy::Error for a missing or unreadable sidecar ("FILE: cannot open …"), bad JSON
///   ("FILE:line:col: …"), another format or a newer version ("FILE: /version: …"), any
///   malformed or out-of-range value ("FILE: /context/t_in/pixels/3: …"), a missing
///   referenced file ("FILE: /foreground/file: …"), an unreadable or corrupt EXR (its own
///   name), transport files whose resolution is not the one the sidecar records, and a file
///   whose generation attribute is not the sidecar's (written by another, interrupted write;
///   a file without one, as an editor may save it, is accepted).
LayersFromFiles readLayers(const std::string& sidecarPath);

/// The files readLayers(\p sidecarPath) reads besides the sidecar, resolved as it resolves
/// them; empty when the sidecar cannot be read or parsed. Never throws. Cheap (parses the
/// sidecar only), so an evaluator can put the files' modification times in a cache key.
std::vector<std::string> layersReferencedFiles(const std::string& sidecarPath);

}  // namespace envy
