#include "core/image/image_io.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/image/exr_io.h"
#include "core/image/hdr_io.h"
#include "core/util/error.h"

namespace envy {

ImageRgb readImage(const std::string& path, EnvmapLayout* layout) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "cannot open (it is a directory)");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(path, std::string("cannot open (") + std::strerror(errno) + ")");
    unsigned char magic[4] = {0, 0, 0, 0};
    const size_t n = std::fread(magic, 1, 4, f);
    std::fclose(f);
    if (n == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01)
        return readExr(path, layout);
    if (n >= 2 && magic[0] == '#' && magic[1] == '?') {
        if (layout) *layout = EnvmapLayout::None;
        return readHdr(path);
    }
    // Neither signature. A name that says which format was meant gets that reader's own,
    // more precise, diagnosis (e.g. "not an OpenEXR file (wrong magic number)").
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".exr") return readExr(path, layout);
    if (ext == ".hdr" || ext == ".pic" || ext == ".rgbe") return readHdr(path);
    throw Error(path, "not an OpenEXR or Radiance HDR image");
}

}  // namespace envy
