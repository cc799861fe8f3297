#include "core/image/png_io.h"

#include <stb_image_write.h>  // Debian's libstb holds the implementation: no STB_*_IMPLEMENTATION

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/image/atomic_write.h"
#include "core/image/ocio_display.h"
#include "core/util/error.h"

namespace envy {

void writePng8(const std::string& path, int width, int height, const uint8_t* rgb) {
    if (width <= 0 || height <= 0 || !rgb) throw Error(path, "cannot write an empty image");
    writeFileAtomically(path, [&](const std::string& temp) {
        errno = 0;
        if (!stbi_write_png(temp.c_str(), width, height, 3, rgb, width * 3)) {
            const int err = errno;
            throw Error(path, std::string("cannot write PNG file (") +
                                  (err ? std::strerror(err) : "stb_image_write failed") + ")");
        }
    });
}

void writePng(const std::string& path, const ImageRgb& linear, const DisplayTransform& display) {
    if (linear.empty() || linear.pixels.size() != size_t(linear.width) * size_t(linear.height))
        throw Error(path, "cannot write an empty image");
    std::vector<uint8_t> rgb8;
    display.apply(linear, rgb8);
    writePng8(path, linear.width, linear.height, rgb8.data());
}

}  // namespace envy
