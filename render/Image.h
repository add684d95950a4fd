#pragma once
/// @file Image.h  8-bit RGBA pictures, top row first, and their PNG files.

#include <cstdint>
#include <string>
#include <vector>

namespace sph {
namespace render {

/// An RGBA image, 4 bytes a pixel, rows from the top.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> pixels; ///< width * height * 4 bytes

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(size_t(w) * size_t(h) * 4, 0) {}
    /// Address of pixel (x, y), y counted from the top.
    uint8_t* at(int x, int y) { return &pixels[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
    const uint8_t* at(int x, int y) const {
        return &pixels[(size_t(y) * size_t(width) + size_t(x)) * 4];
    }
};

/// Writes @a image as an 8-bit RGBA PNG. The file appears complete or not at all: the data go
/// to a temporary file in the same folder, which is then renamed over @a path.
/// @throw ImageError if the image is empty or the file cannot be written.
void writePng(const std::string& path, const Image& image);

/// Reads a PNG file into RGBA.
/// @throw ImageError if the file is missing or not a PNG.
Image readPng(const std::string& path);

} // namespace render
} // namespace sph
