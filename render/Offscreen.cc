#include "Offscreen.h"

#include "Errors.h"
#include "Renderer.h"

#include <epoxy/egl.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

namespace sph {
namespace render {

namespace {

std::string eglErrorText(const char* call) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04x", unsigned(eglGetError()));
    return std::string("EGL: ") + call + ": failed with error " + code;
}

bool hasExtension(const char* list, const char* name) {
    if (!list)
        return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return true;
    }
    return false;
}

EGLDisplay openDisplay() {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        // Looked up directly: libepoxy only resolves EGL 1.5 entry points once a display is
        // current, which is what we are about to create.
        using GetPlatformDisplay = EGLDisplay (*)(EGLenum, void*, const EGLint*);
        auto getPlatformDisplay =
            reinterpret_cast<GetPlatformDisplay>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        EGLDisplay display = EGL_NO_DISPLAY;
        if (getPlatformDisplay) {
            display =
                getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        }
        if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr))
            return display;
    }
    EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY)
        throw GlError(eglErrorText("eglGetDisplay"));
    if (!eglInitialize(display, nullptr, nullptr))
        throw GlError(eglErrorText("eglInitialize"));
    return display;
}

} // namespace

OffscreenContext::OffscreenContext() {
    EGLDisplay display = openDisplay();
    mDisplay = display;
    try {
        if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
            throw GlError("EGL: the display has no EGL_KHR_surfaceless_context");
        }
        if (!eglBindAPI(EGL_OPENGL_API))
            throw GlError(eglErrorText("eglBindAPI(OpenGL)"));
        const EGLint configAttributes[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                           EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display, configAttributes, &config, 1, &count) || count < 1) {
            // Some drivers list no config without a surface type: take any OpenGL one.
            const EGLint anyAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            if (!eglChooseConfig(display, anyAttributes, &config, 1, &count) || count < 1) {
                throw GlError(eglErrorText("eglChooseConfig: no OpenGL config"));
            }
        }
        const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                            3,
                                            EGL_CONTEXT_MINOR_VERSION,
                                            3,
                                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                            EGL_NONE};
        EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttributes);
        if (context == EGL_NO_CONTEXT) {
            throw GlError(eglErrorText("eglCreateContext(OpenGL 3.3 core)"));
        }
        mContext = context;
        if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            throw GlError(eglErrorText("eglMakeCurrent"));
        }
    } catch (...) {
        if (mContext)
            eglDestroyContext(display, mContext);
        eglTerminate(display);
        throw;
    }
}

OffscreenContext::~OffscreenContext() {
    eglMakeCurrent(mDisplay, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(mDisplay, mContext);
    eglTerminate(mDisplay);
}

std::string OffscreenContext::description() const {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

Framebuffer::Framebuffer(int width, int height, int samples)
    : mWidth(width), mHeight(height), mSamples(samples) {
    if (width <= 0 || height <= 0) {
        throw GlError("framebuffer: size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is not positive");
    }
    GLint maxSize = 0, maxSamples = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    if (width > maxSize || height > maxSize) {
        throw GlError("framebuffer: size " + std::to_string(width) + "x" + std::to_string(height) +
                      " exceeds the driver's limit of " + std::to_string(maxSize));
    }
    mSamples = std::clamp(samples <= 1 ? 0 : samples, 0, int(maxSamples));

    glGenRenderbuffers(1, &mColor);
    glBindRenderbuffer(GL_RENDERBUFFER, mColor);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, mSamples, GL_RGBA8, width, height);
    glGenRenderbuffers(1, &mDepth);
    glBindRenderbuffer(GL_RENDERBUFFER, mDepth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, mSamples, GL_DEPTH_COMPONENT24, width,
                                     height);
    glGenFramebuffers(1, &mDrawFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, mDrawFbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, mColor);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, mDepth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw GlError("framebuffer: the multisampled target is incomplete");
    }
    glGenRenderbuffers(1, &mResolveColor);
    glBindRenderbuffer(GL_RENDERBUFFER, mResolveColor);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glGenFramebuffers(1, &mResolveFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, mResolveFbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, mResolveColor);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw GlError("framebuffer: the resolve target is incomplete");
    }
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("creating a framebuffer");
}

Framebuffer::~Framebuffer() {
    glDeleteFramebuffers(1, &mResolveFbo);
    glDeleteRenderbuffers(1, &mResolveColor);
    glDeleteFramebuffers(1, &mDrawFbo);
    glDeleteRenderbuffers(1, &mDepth);
    glDeleteRenderbuffers(1, &mColor);
}

void Framebuffer::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, mDrawFbo);
}

Image Framebuffer::read() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, mDrawFbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, mResolveFbo);
    glBlitFramebuffer(0, 0, mWidth, mHeight, 0, 0, mWidth, mHeight, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, mResolveFbo);
    Image image = readPixels(mWidth, mHeight);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("reading a framebuffer");
    return image;
}

Image readPixels(int width, int height) {
    Image flipped(width, height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, flipped.pixels.data());
    Image image(width, height);
    const size_t row = size_t(width) * 4;
    for (int y = 0; y < height; ++y) {
        std::memcpy(image.at(0, y), flipped.at(0, height - 1 - y), row);
    }
    for (size_t i = 3; i < image.pixels.size(); i += 4)
        image.pixels[i] = 255;
    return image;
}

} // namespace render
} // namespace sph
