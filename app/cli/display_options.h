#pragma once
/// \file The colour-management options shared by every command that writes a PNG.
#include <map>
#include <string>

#include "app/cli/args.h"
#include "core/image/ocio_display.h"

namespace envy::cli {

/// Options: --ocio-config FILE --display NAME --view NAME --look NAME --exposure STOPS.
inline const std::map<std::string, int>& displayOptionSpec() {
    static const std::map<std::string, int> spec = {
        {"--ocio-config", 1}, {"--display", 1}, {"--view", 1}, {"--look", 1}, {"--exposure", 1}};
    return spec;
}

inline const char* displayOptionHelp() {
    return "  --ocio-config FILE  OpenColorIO config (default: $OCIO, else the project's config)\n"
           "  --display NAME      OCIO display (default: the config's default)\n"
           "  --view NAME         OCIO view, e.g. Standard, Filmic (Blender's config)\n"
           "  --look NAME         OCIO look(s) applied before the view\n"
           "  --exposure STOPS    scale linear values by 2^STOPS before display\n";
}

inline DisplaySettings displaySettingsFrom(const Args& args) {
    DisplaySettings s;
    s.config = args.get("--ocio-config");
    s.display = args.get("--display");
    s.view = args.get("--view");
    s.look = args.get("--look");
    s.exposure = args.getFloat("--exposure", 0.0f);
    return s;
}

/// Merges two option specs.
inline std::map<std::string, int> withDisplayOptions(std::map<std::string, int> spec) {
    for (const auto& kv : displayOptionSpec()) spec.insert(kv);
    return spec;
}

}  // namespace envy::cli
