#include "VideoWriter.h"

#include "Errors.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace sph {
namespace render {

namespace {

/// write() that reports a closed pipe as EPIPE without letting SIGPIPE end the process.
bool writeAll(int fd, const uint8_t* data, size_t size) {
    sigset_t pipeSet, oldSet;
    sigemptyset(&pipeSet);
    sigaddset(&pipeSet, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipeSet, &oldSet);
    bool ok = true;
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            if (errno == EPIPE) {
                const timespec zero{0, 0};
                sigtimedwait(&pipeSet, nullptr, &zero);
            }
            ok = false;
            break;
        }
        data += n;
        size -= size_t(n);
    }
    pthread_sigmask(SIG_SETMASK, &oldSet, nullptr);
    return ok;
}

} // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : mPath(path), mWidth(width), mHeight(height) {
    if (width <= 0 || height <= 0)
        throw VideoError(path, "video size is not positive");
    if (!(fps > 0.0))
        throw VideoError(path, "frame rate must be positive");
    const fs::path target(path);
    mTempPath = (target.parent_path() /
                 ("." + target.filename().string() + ".tmp" + std::to_string(::getpid())))
                    .string();

    int fds[2];
    if (::pipe(fds) != 0)
        throw VideoError(path, std::string("pipe: ") + std::strerror(errno));
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    const std::string rate = std::to_string(fps);
    // -xerror: without it ffmpeg 5.1 exits 0 when writing the trailer fails (a full disk), and
    // the truncated video would be renamed into place.
    std::vector<std::string> args = {"ffmpeg",
                                     "-hide_banner",
                                     "-loglevel",
                                     "error",
                                     "-xerror",
                                     "-y",
                                     "-f",
                                     "rawvideo",
                                     "-pix_fmt",
                                     "rgba",
                                     "-s",
                                     size,
                                     "-framerate",
                                     rate,
                                     "-i",
                                     "pipe:0",
                                     "-vf",
                                     "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                     "-c:v",
                                     "libx264",
                                     "-pix_fmt",
                                     "yuv420p",
                                     "-movflags",
                                     "+faststart",
                                     "-f",
                                     "mp4",
                                     mTempPath};
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const int rc = posix_spawnp(&mChild, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (rc != 0) {
        ::close(fds[1]);
        mChild = -1;
        throw VideoError(path, std::string("cannot start ffmpeg: ") + std::strerror(rc) +
                                   " (is ffmpeg installed and on PATH?)");
    }
    mPipe = fds[1];
}

VideoWriter::~VideoWriter() {
    abort();
}

void VideoWriter::abort() {
    if (mPipe >= 0) {
        ::close(mPipe);
        mPipe = -1;
    }
    if (mChild > 0) {
        ::kill(mChild, SIGTERM);
        int status = 0;
        ::waitpid(mChild, &status, 0);
        mChild = -1;
        std::error_code ec;
        fs::remove(mTempPath, ec);
    }
}

void VideoWriter::addFrame(const Image& image) {
    if (image.width != mWidth || image.height != mHeight) {
        throw VideoError(mPath, "frame " + std::to_string(mFrames) + " is " +
                                    std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + ", the video is " +
                                    std::to_string(mWidth) + "x" + std::to_string(mHeight));
    }
    if (mPipe < 0 || !writeAll(mPipe, image.pixels.data(), image.pixels.size())) {
        abort();
        throw VideoError(mPath, "ffmpeg stopped taking frames (see its message above)");
    }
    ++mFrames;
}

void VideoWriter::finish() {
    if (mChild <= 0)
        throw VideoError(mPath, "the video was already finished or aborted");
    if (mFrames == 0) {
        abort();
        throw VideoError(mPath, "no frame to put in the video");
    }
    ::close(mPipe);
    mPipe = -1;
    int status = 0;
    while (::waitpid(mChild, &status, 0) < 0 && errno == EINTR) {
    }
    mChild = -1;
    std::error_code ec;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fs::remove(mTempPath, ec);
        throw VideoError(mPath, "ffmpeg failed (exit status " +
                                    std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                    ")");
    }
    fs::rename(mTempPath, mPath, ec);
    if (ec) {
        fs::remove(mTempPath, ec);
        throw VideoError(mPath, "cannot move the finished video into place: " + ec.message());
    }
}

} // namespace render
} // namespace sph
