// envylight: the command-line front end. Thin: parses arguments, calls core/ and
// nodes/, and turns envy::Error into "envylight: error: …" with exit status 2.
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "core/util/error.h"
#include "core/util/heap_reserve.h"
#include "core/util/temp_files.h"

namespace {

void printUsage(FILE* out) {
    std::fputs(
        "usage: envylight <command> [options]\n"
        "\n"
        "commands:\n"
        "  precompute SCENE [--frames A-B]         trace and store the scene's transport\n"
        "  render SCENE --env MAP [--frames A-B]   render the scene lit by MAP (EXR + PNG)\n"
        "  render GRAPH.envy [--frames A-B]        evaluate a node graph's writers per frame\n"
        "  convert IN OUT [--to latlong|cube] [--face-res N] [--rotate-deg X Y Z]\n"
        "  info FILE                               describe an env map, scene, cache or graph\n"
        "  select SCENE --env MAP --strokes FILE   split the map into feature layers (§3.1)\n"
        "  bench [--quick] [--json] [--only S]     measure speed and accuracy\n"
        "\n"
        "Run 'envylight <command> --help' for a command's options; docs/cli.md has them all.\n",
        out);
}

}  // namespace

int main(int argc, char** argv) {
    // Keep touched memory instead of returning it to the kernel: re-faulting fresh pages costs
    // 10–30 µs each on these VMs, which turned a 0.2 ms brightness edit into 47 ms
    // (core/util/heap_reserve.h). `render GRAPH` and `bench` also keep a touched reserve.
    envy::HeapReserve::configureMalloc();
    // Ctrl-C, kill and a closed terminal remove the temporaries being written (a transport
    // cache's is preallocated: gigabytes) before the signal ends the process.
    envy::installTempCleanupOnSignals();
    if (argc < 2) {
        printUsage(stderr);
        return 2;
    }
    const std::string verb = argv[1];
    if (verb == "--help" || verb == "-h" || verb == "help") {
        printUsage(stdout);
        return 0;
    }
    std::vector<std::string> args(argv + 2, argv + argc);
    try {
        const envy::cli::Command* cmd = envy::cli::findCommand(verb);
        if (!cmd) throw envy::Error("unknown command '" + verb + "' (run 'envylight --help')");
        return cmd->run(args);
    } catch (const envy::Cancelled&) {
        std::fprintf(stderr, "envylight: cancelled\n");
        return 130;
    } catch (const std::bad_alloc&) {
        // The readers check sizes against their files before allocating; what is left is a
        // request the input honestly makes (a resolution, a light resolution) that does not
        // fit in this machine's memory.
        std::fprintf(stderr,
                     "envylight: error: out of memory: the command needs more memory than this machine has "
                     "(lower a resolution: image size, light_face_res, the map's face resolution)\n");
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "envylight: error: %s\n", e.what());
        return 2;
    }
}
