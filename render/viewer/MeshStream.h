#pragma once
/// @file MeshStream.h  Loads the meshes of a sequence on a background thread, a few frames
/// ahead of the one being shown, or all of them up front.

#include "render/Mesh.h"
#include "render/Sequence.h"

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace sph {
namespace render {

/// A window of loaded meshes that follows the play position. Thread-safe.
class MeshStream {
public:
    /// State of one frame.
    enum class State { Pending, Ready, Broken };

    /// Starts the loader thread. @a lookahead frames from the play position on are kept
    /// loaded (wrapping around the end); 0 keeps every frame once loaded (preloading).
    /// @a log receives one message per mesh that cannot be loaded, from the loader thread.
    /// @a load turns a frame's path into its mesh (default: loadMesh()); whatever it throws
    /// marks the frame Broken.
    MeshStream(std::vector<FrameFile> frames, size_t lookahead,
               std::function<void(const std::string&)> log = {},
               std::function<Mesh(const std::string&)> load = {});
    /// Stops and joins the loader thread.
    ~MeshStream();
    MeshStream(const MeshStream&) = delete;
    MeshStream& operator=(const MeshStream&) = delete;

    /// Number of frames.
    size_t size() const { return mFrames.size(); }
    /// The file of frame @a index.
    const FrameFile& frame(size_t index) const { return mFrames.at(index); }
    /// Moves the play position: the loader works from @a index on, and drops frames out of the
    /// window.
    void seek(size_t index);
    /// The mesh of frame @a index if loaded (never blocks); @a state tells why not.
    std::shared_ptr<const Mesh> get(size_t index, State& state) const;
    /// Blocks until frame @a index is Ready or Broken and returns its state.
    State wait(size_t index) const;
    /// Blocks until every frame has been tried (for preloading). Needs lookahead 0.
    void waitAll() const;
    /// Union of the bounds of every mesh loaded so far.
    Bounds bounds() const;
    /// Frames that failed to load so far.
    size_t brokenCount() const;
    /// Why frame @a index is Broken (what the loader threw, "file: problem"); empty otherwise.
    std::string error(size_t index) const;

private:
    bool inWindow(size_t index) const;
    void run();

    std::vector<FrameFile> mFrames;
    size_t mLookahead;
    std::function<void(const std::string&)> mLog;
    std::function<Mesh(const std::string&)> mLoad;

    mutable std::mutex mMutex;
    mutable std::condition_variable mChanged;
    std::map<size_t, std::shared_ptr<const Mesh>> mLoaded;
    std::vector<bool> mBroken;
    std::vector<std::string> mErrors; // of the broken frames
    size_t mTried = 0;                // frames tried at least once (for waitAll)
    std::vector<bool> mEverTried;
    size_t mPosition = 0;
    Bounds mBounds;
    bool mStop = false;
    std::thread mThread;
};

} // namespace render
} // namespace sph
