#include "app/cli/commands.h"

#include <cstring>

namespace envy::cli {

// Each verb lives in its own file (cmd_*.cpp) and is listed here explicitly, so a
// static link can never silently drop one.
int runConvert(const std::vector<std::string>& args);
int runInfo(const std::vector<std::string>& args);
int runPrecompute(const std::vector<std::string>& args);
int runRender(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
int runSelect(const std::vector<std::string>& args);

namespace {
const Command kCommands[] = {
    {"precompute", "precompute SCENE [--frame F | --frames A-B] [--cache DIR]", runPrecompute},
    {"render", "render SCENE --env MAP [--frame F | --frames A-B] [--out DIR] | render GRAPH.envy [--frames A-B] [--node ID]... [--out DIR]", runRender},
    {"convert", "convert IN OUT [--to latlong|cube] [--face-res N] [--rotate-deg X Y Z]", runConvert},
    {"info", "info FILE", runInfo},
    {"select", "select SCENE --env MAP --strokes STROKES.json", runSelect},
    {"bench", "bench [--quick] [--json]", runBench},
};
}  // namespace

const Command* findCommand(const std::string& name) {
    for (const Command& c : kCommands)
        if (name == c.name) return &c;
    return nullptr;
}

}  // namespace envy::cli
