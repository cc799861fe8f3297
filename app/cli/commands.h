#pragma once
/// \file The CLI's verbs, each a function over parsed arguments.
#include <string>
#include <vector>

namespace envy::cli {

struct Command {
    const char* name;
    const char* usage;
    int (*run)(const std::vector<std::string>& args);
};

/// The verb named \p name, or nullptr.
const Command* findCommand(const std::string& name);

}  // namespace envy::cli
