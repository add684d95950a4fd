#include "Image.h"

#include "Errors.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace sph {
namespace render {

void writePng(const std::string& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != size_t(image.width) * size_t(image.height) * 4) {
        throw ImageError(path, "cannot write an empty or malformed image");
    }
    const fs::path target(path);
    const fs::path temp = target.parent_path() /
                          ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
    png_image png;
    std::memset(&png, 0, sizeof(png));
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = PNG_FORMAT_RGBA;
    // Encoded in memory and written here: libpng's file writer reports a failed write as
    // "Write Error", without the reason (a full disk, say).
    std::vector<uint8_t> bytes(PNG_IMAGE_PNG_SIZE_MAX(png));
    png_alloc_size_t size = bytes.size();
    if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(),
                                   image.width * 4, nullptr)) {
        const std::string why = png.message;
        png_image_free(&png);
        throw ImageError(path, "cannot encode PNG: " + why);
    }
    errno = 0;
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file)
        throw ImageError(path, std::string("cannot write PNG: ") + std::strerror(errno));
    const bool written = std::fwrite(bytes.data(), 1, size, file) == size && std::fflush(file) == 0;
    const int writeErrno = errno;
    const bool closed = std::fclose(file) == 0;
    std::error_code ec;
    if (!written || !closed) {
        const int err = written ? errno : writeErrno;
        fs::remove(temp, ec);
        throw ImageError(path, std::string("cannot write PNG: ") +
                                   (err ? std::strerror(err) : "write failed"));
    }
    fs::rename(temp, target, ec);
    if (ec) {
        const std::string why = ec.message();
        fs::remove(temp, ec);
        throw ImageError(path, "cannot move the finished PNG into place: " + why);
    }
}

Image readPng(const std::string& path) {
    png_image png;
    std::memset(&png, 0, sizeof(png));
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&png, path.c_str())) {
        const std::string why = png.message;
        png_image_free(&png);
        throw ImageError(path, "cannot read PNG: " + why);
    }
    png.format = PNG_FORMAT_RGBA;
    Image image(static_cast<int>(png.width), static_cast<int>(png.height));
    if (!png_image_finish_read(&png, nullptr, image.pixels.data(), image.width * 4, nullptr)) {
        const std::string why = png.message;
        png_image_free(&png);
        throw ImageError(path, "cannot decode PNG: " + why);
    }
    return image;
}

} // namespace render
} // namespace sph
