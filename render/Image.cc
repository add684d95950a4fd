#include "Image.h"

#include "Errors.h"

#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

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
    const int ok = png_image_write_to_file(&png, temp.c_str(), 0, image.pixels.data(),
                                           image.width * 4, nullptr);
    if (!ok) {
        const std::string why = png.message;
        png_image_free(&png);
        std::error_code ec;
        fs::remove(temp, ec);
        throw ImageError(path, "cannot write PNG: " + why);
    }
    std::error_code ec;
    fs::rename(temp, target, ec);
    if (ec) {
        fs::remove(temp, ec);
        throw ImageError(path, "cannot move the finished PNG into place: " + ec.message());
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
