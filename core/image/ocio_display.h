#pragma once
/// \file Colour-managed display of scene-linear images through OpenColorIO.
///
/// The previews of DESIGN.md's data flow ("Render → OCIO display → viewer/PNG") go through a
/// DisplayTransform: scene-linear image → channel view → exposure (stops) → look → the
/// display's view → gamma → display-encoded values. See docs/color-management.md.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace envy {

/// Which channels a viewer shows (a compositor's viewer's R, G, B, Y keys): the colour, or one
/// channel — or the Rec.709 luminance of the scene-linear colour — as grey.
enum class DisplayChannels { RGB, Red, Green, Blue, Luminance };

/// "rgb", "r", "g", "b", "luminance": the names graph files and the CLI use.
const char* displayChannelsName(DisplayChannels c);
/// The channels named \p name; false if it names none.
bool parseDisplayChannels(const std::string& name, DisplayChannels& out);
/// Every name parseDisplayChannels() takes, in enum order.
const std::vector<std::string>& displayChannelsNames();

/// What a viewer or `envylight render --display/--view/--look/--exposure` asks for.
struct DisplaySettings {
    /// OCIO config file; empty → $OCIO if set, else the project's config (projectOcioConfigPath()).
    std::string config;
    std::string display;  ///< empty → the config's default display
    std::string view;     ///< empty → the display's default view
    /// Empty → none (the view's own looks still apply). Several looks: "a, b"; a leading '-'
    /// applies a look inversely (OCIO's look syntax).
    std::string look;
    float exposure = 0.0f;  ///< stops: scene-linear values are multiplied by 2^exposure first
    /// Display gamma: display-encoded values v become v^(1/gamma) after the view (OCIO's
    /// "display CC", as Nuke's viewer gamma); 1 is none. Must be positive and finite.
    float gamma = 1.0f;
    /// Applied first, in scene-linear: one channel (or the luminance) copied to all three.
    DisplayChannels channels = DisplayChannels::RGB;
};

/// A ready-to-apply OCIO processor for one DisplaySettings. Copies share the processor; apply()
/// is const and thread-safe (it runs in parallel through TBB).
class DisplayTransform {
public:
    /// Loads the config (cached per path and modification time) and builds the processor.
    /// \throws envy::Error(configPath, …) if no config is found or it fails to load, or the
    ///   display, view or look is unknown; the message lists the valid names.
    explicit DisplayTransform(const DisplaySettings& settings = DisplaySettings());

    /// Display-encoded 8-bit RGB, row-major, 3·width·height bytes (clamped to [0,1], rounded).
    void apply(const ImageRgb& linear, std::vector<uint8_t>& rgb8) const;
    /// Display-encoded float RGB, 3·width·height values, not clamped.
    void apply(const ImageRgb& linear, std::vector<float>& rgb) const;
    /// Transforms \p pixels interleaved RGB floats in place.
    void applyInPlace(float* rgb, size_t pixels) const;
    /// One colour, for tests and colour pickers.
    Rgb apply(const Rgb& linear) const;

    const std::string& configPath() const;  ///< the config file actually loaded
    const std::string& display() const;     ///< resolved display name (never empty)
    const std::string& view() const;        ///< resolved view name (never empty)
    const std::string& look() const;        ///< as given (may be empty)
    float exposure() const;
    float gamma() const;
    DisplayChannels channels() const;
    /// Identifies the transform (OCIO's processor cache id): equal ids give equal pixels. For
    /// node-cache keys.
    std::string cacheId() const;

    /// The config's active displays, in the config's order (the first is the default).
    std::vector<std::string> displays() const;
    /// The views of \p display. \throws envy::Error if the display is unknown.
    std::vector<std::string> views(const std::string& display) const;
    /// The config's looks (menus list them; a look not among them is refused).
    std::vector<std::string> looks() const;

private:
    struct Impl;
    std::shared_ptr<const Impl> impl_;
};

/// The config a DisplaySettings::config of \p explicitPath selects: \p explicitPath if not empty,
/// else $OCIO if set and not empty, else projectOcioConfigPath().
/// \throws envy::Error if it falls through to the project config and none is found.
std::string resolveOcioConfigPath(const std::string& explicitPath);

/// envyLight's own config (config/ocio/config.ocio), searched at
/// <exe dir>/../share/envylight/ocio/config.ocio (installed), <exe dir>/../../config/ocio/
/// config.ocio (a build tree's bin/), then the source tree it was built from. Empty if none exists.
std::string projectOcioConfigPath();

/// Blender's config (with Filmic) if present: data/samples/ocio/config.ocio beside the
/// executable's tree or the source tree, else /usr/share/blender/datafiles/colormanagement/
/// config.ocio. Empty if none exists.
std::string blenderOcioConfigPath();

}  // namespace envy
