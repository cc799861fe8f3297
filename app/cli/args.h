#pragma once
/// \file A small, strict argument parser: unknown options are errors, not ignored.
#include <map>
#include <utility>
#include <string>
#include <vector>

namespace envy::cli {

class Args {
public:
    /// \p valued lists options that take values, with their value counts
    /// (e.g. {"--out", 1}, {"--rotate-deg", 3}); \p flags lists options without values.
    Args(const std::string& command, const std::vector<std::string>& argv, const std::map<std::string, int>& valued,
         const std::vector<std::string>& flags);

    const std::vector<std::string>& positional() const { return positional_; }
    /// Requires exactly \p n positional arguments named by \p names (for the message).
    void requirePositional(const std::vector<std::string>& names) const;

    bool has(const std::string& opt) const { return values_.count(opt) != 0; }
    std::string get(const std::string& opt, const std::string& fallback = "") const;
    const std::vector<std::string>& getAll(const std::string& opt) const;
    int getInt(const std::string& opt, int fallback) const;
    float getFloat(const std::string& opt, float fallback) const;
    /// All values of a multi-value option as numbers (e.g. --rotate-deg X Y Z).
    std::vector<float> getFloats(const std::string& opt) const;
    bool helpRequested() const { return help_; }

private:
    std::string command_;
    std::vector<std::string> positional_;
    std::map<std::string, std::vector<std::string>> values_;
    bool help_ = false;
};

/// A frame number (an integer, possibly negative, within ±kMaxFrame: core/util/frames.h)
/// given to \p option ("--frame"); \p whole is what the user typed, for the message. Throws
/// envy::Error(option, …).
int parseFrameNumber(const std::string& option, const std::string& text, const std::string& whole);
/// "A-B" or "A" given to --frames, as {A, B} ("-2--1" works: the separator is the first '-'
/// that is not a leading sign). Throws envy::Error("--frames", …), also if B < A.
std::pair<int, int> parseFrameRange(const std::string& s);

}  // namespace envy::cli
