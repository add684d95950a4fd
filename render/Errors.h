#pragma once
/// @file Errors.h  Exceptions thrown by sph::render. Messages read `file: where: what is wrong`.

#include <stdexcept>
#include <string>

namespace sph {
namespace render {

/// Base class of every error thrown by the renderer library.
class RenderError : public std::runtime_error {
public:
    explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

/// A mesh file that is missing, unreadable or holds no usable triangles.
class MeshError : public RenderError {
public:
    MeshError(const std::string& file, const std::string& what)
        : RenderError(file + ": " + what), mFile(file) {}
    /// The file that could not be loaded.
    const std::string& file() const { return mFile; }

private:
    std::string mFile;
};

/// A folder of meshes that is missing, not a folder, or holds no meshes.
class SequenceError : public RenderError {
public:
    SequenceError(const std::string& folder, const std::string& what)
        : RenderError(folder + ": " + what) {}
};

/// An OpenGL or EGL failure: no context, a shader that does not compile, an incomplete FBO.
class GlError : public RenderError {
public:
    explicit GlError(const std::string& message) : RenderError(message) {}
};

/// An image that cannot be written or read.
class ImageError : public RenderError {
public:
    ImageError(const std::string& file, const std::string& what)
        : RenderError(file + ": " + what) {}
};

/// ffmpeg missing or failing while making a video.
class VideoError : public RenderError {
public:
    VideoError(const std::string& file, const std::string& what)
        : RenderError(file + ": " + what) {}
};

} // namespace render
} // namespace sph
