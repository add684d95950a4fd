#pragma once
/// @file Offscreen.h  Rendering with no display: an EGL context on Mesa's surfaceless platform
/// and a multisampled framebuffer object that reads back into an Image.

#include "Image.h"

#include <epoxy/gl.h>

namespace sph {
namespace render {

/// An OpenGL core context (3.3 or newer) made current on the calling thread, with no window
/// and no display server: EGL's surfaceless platform (EGL_MESA_platform_surfaceless), falling
/// back to the default EGL display. Only one may exist a thread at a time.
class OffscreenContext {
public:
    /// @throw GlError naming the EGL call that failed.
    OffscreenContext();
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile)".
    std::string description() const;

private:
    void* mDisplay = nullptr;
    void* mContext = nullptr;
};

/// A width x height render target: multisampled colour and depth, resolved into RGBA8 when read.
class Framebuffer {
public:
    /// @param samples  MSAA samples; 0 or 1 for none (clamped to GL_MAX_SAMPLES).
    /// @throw GlError if the framebuffer is incomplete.
    Framebuffer(int width, int height, int samples = 4);
    ~Framebuffer();
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;

    /// Binds the framebuffer for drawing.
    void bind() const;
    /// Resolves the samples and returns the picture, top row first, alpha 255.
    Image read() const;

    int width() const { return mWidth; }
    int height() const { return mHeight; }

private:
    int mWidth, mHeight, mSamples;
    GLuint mDrawFbo = 0, mColor = 0, mDepth = 0;
    GLuint mResolveFbo = 0, mResolveColor = 0;
};

/// Reads the colour of the bound read framebuffer (width x height from the origin) into an
/// Image, flipping it so that the top row comes first.
Image readPixels(int width, int height);

} // namespace render
} // namespace sph
