#include "app/cli/args.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/util/error.h"
#include "core/util/frames.h"

namespace envy::cli {

Args::Args(const std::string& command, const std::vector<std::string>& argv, const std::map<std::string, int>& valued,
           const std::vector<std::string>& flags)
    : command_(command) {
    for (size_t i = 0; i < argv.size(); ++i) {
        const std::string& a = argv[i];
        if (a == "--help" || a == "-h") {
            help_ = true;
        } else if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit((unsigned char)a[1]) || a[1] == '.'))) {
            auto v = valued.find(a);
            if (v != valued.end()) {
                if (i + size_t(v->second) >= argv.size())
                    throw Error(command_, "option " + a + " needs " + std::to_string(v->second) + " value" +
                                              (v->second > 1 ? "s" : ""));
                auto& slot = values_[a];
                for (int k = 0; k < v->second; ++k) slot.push_back(argv[++i]);
            } else if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
                values_[a];
            } else {
                throw Error(command_, "unknown option '" + a + "' (see 'envylight " + command_ + " --help')");
            }
        } else {
            positional_.push_back(a);
        }
    }
}

void Args::requirePositional(const std::vector<std::string>& names) const {
    if (positional_.size() != names.size()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : " ") + n;
        throw Error(command_, "expected " + std::to_string(names.size()) + " argument" + (names.size() == 1 ? "" : "s") +
                                  " (" + list + "), got " + std::to_string(positional_.size()));
    }
}

std::string Args::get(const std::string& opt, const std::string& fallback) const {
    auto it = values_.find(opt);
    return it == values_.end() || it->second.empty() ? fallback : it->second.back();
}

const std::vector<std::string>& Args::getAll(const std::string& opt) const {
    static const std::vector<std::string> none;
    auto it = values_.find(opt);
    return it == values_.end() ? none : it->second;
}

int Args::getInt(const std::string& opt, int fallback) const {
    if (!has(opt)) return fallback;
    const std::string s = get(opt);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < INT_MIN || v > INT_MAX)
        throw Error(command_, "option " + opt + " expects an integer, got '" + s + "'");
    return int(v);
}

std::vector<float> Args::getFloats(const std::string& opt) const {
    std::vector<float> out;
    for (const std::string& s : getAll(opt)) {
        char* end = nullptr;
        const float v = std::strtof(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v))
            throw Error(command_, "option " + opt + " expects finite numbers, got '" + s + "'");
        out.push_back(v);
    }
    return out;
}

float Args::getFloat(const std::string& opt, float fallback) const {
    if (!has(opt)) return fallback;
    const std::string s = get(opt);
    char* end = nullptr;
    const float v = std::strtof(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v))
        throw Error(command_, "option " + opt + " expects a finite number, got '" + s + "'");
    return v;
}

int parseFrameNumber(const std::string& option, const std::string& text, const std::string& whole) {
    size_t used = 0;
    long long v = 0;
    try {
        v = std::stoll(text, &used);
    } catch (const std::out_of_range&) {
        // Digits, but more than a long long holds: out of range like any other large frame.
        throw Error(option, "frame " + text + " is out of range (" + allowedFrames() + ")");
    } catch (const std::exception&) {
        used = 0;
    }
    if (text.empty() || used != text.size())
        throw Error(option, std::string("expected ") + (option == "--frame" ? "a frame number" : "A-B or A (frame numbers)") +
                                ", got '" + whole + "'");
    if (const std::string why = frameProblem(v); !why.empty())
        throw Error(option, why);
    return int(v);
}

std::pair<int, int> parseFrameRange(const std::string& s) {
    const size_t dash = s.find('-', 1);
    const int first = parseFrameNumber("--frames", dash == std::string::npos ? s : s.substr(0, dash), s);
    const int last = dash == std::string::npos ? first : parseFrameNumber("--frames", s.substr(dash + 1), s);
    // The range check all frame ranges share (core/util/frames.h); frames are in range here.
    if (last < first) throw Error("--frames", "the range " + s + " ends before it starts");
    return {first, last};
}

}  // namespace envy::cli
