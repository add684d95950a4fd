#pragma once
/// @file VideoWriter.h  Frames piped into ffmpeg (libx264, yuv420p) to make an MP4.

#include "Image.h"

#include <string>
#include <sys/types.h>

namespace sph {
namespace render {

/// Streams RGBA frames to an ffmpeg child process. The video is written under a temporary name
/// in the same folder and renamed to @a path by finish(), so a failed run leaves no MP4 behind.
/// Odd sizes are padded by one pixel to the even sizes yuv420p needs.
class VideoWriter {
public:
    /// Starts ffmpeg. @throw VideoError if ffmpeg cannot be started (e.g. not on PATH).
    VideoWriter(const std::string& path, int width, int height, double fps);
    /// Stops ffmpeg and removes the partial file if finish() was not called.
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    /// Sends one frame. @throw VideoError if its size differs or ffmpeg has stopped.
    void addFrame(const Image& image);
    /// Ends the stream, waits for ffmpeg and moves the video into place.
    /// @throw VideoError if ffmpeg failed or no frame was sent.
    void finish();
    /// Number of frames sent so far.
    int frameCount() const { return mFrames; }

private:
    void abort();

    std::string mPath, mTempPath;
    int mWidth, mHeight;
    int mFrames = 0;
    int mPipe = -1;
    pid_t mChild = -1;
};

} // namespace render
} // namespace sph
