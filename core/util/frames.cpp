#include "core/util/frames.h"

namespace envy {

std::string allowedFrames() {
    return "frames are between -" + std::to_string(kMaxFrame) + " and " + std::to_string(kMaxFrame);
}

std::string frameProblem(long long frame) {
    if (frame >= -kMaxFrame && frame <= kMaxFrame) return "";
    return "frame " + std::to_string(frame) + " is out of range (" + allowedFrames() + ")";
}

std::string frameRangeProblem(long long first, long long last) {
    if (std::string why = frameProblem(first); !why.empty()) return why;
    if (std::string why = frameProblem(last); !why.empty()) return why;
    if (last < first)
        return "the range ends (" + std::to_string(last) + ") before it starts (" + std::to_string(first) + ")";
    return "";
}

}  // namespace envy
