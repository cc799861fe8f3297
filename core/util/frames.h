#pragma once
/// \file The one check of a range of frames, for graph files, scene keyframes and the CLI's
/// --frame/--frames alike: frames are integers within ±kMaxFrame, so a loop over a range
/// (`for (int f = first; f <= last; ++f)`) can never overflow and run away.
#include <string>

namespace envy {

/// The largest frame number (and the most negative, negated) anywhere in envyLight.
constexpr long long kMaxFrame = 100000000;

/// "frames are between -100000000 and 100000000".
std::string allowedFrames();

/// "" if \p frame is a frame, else why not ("frame 2147483647 is out of range (frames are
/// between -100000000 and 100000000)").
std::string frameProblem(long long frame);

/// "" if first..last (inclusive) is a range of frames, else why not: a frame out of range,
/// or a range that ends before it starts.
std::string frameRangeProblem(long long first, long long last);

}  // namespace envy
