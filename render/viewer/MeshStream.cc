#include "MeshStream.h"

#include "render/Errors.h"

#include <new>

namespace sph {
namespace render {

MeshStream::MeshStream(std::vector<FrameFile> frames, size_t lookahead,
                       std::function<void(const std::string&)> log,
                       std::function<Mesh(const std::string&)> load)
    : mFrames(std::move(frames)),
      mLookahead(lookahead == 0 ? mFrames.size() : std::min(lookahead, mFrames.size())),
      mLog(std::move(log)), mLoad(load ? std::move(load) : loadMesh),
      mBroken(mFrames.size(), false), mErrors(mFrames.size()), mEverTried(mFrames.size(), false) {
    mThread = std::thread([this] { run(); });
}

MeshStream::~MeshStream() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
    }
    mChanged.notify_all();
    mThread.join();
}

bool MeshStream::inWindow(size_t index) const {
    const size_t n = mFrames.size();
    return (index + n - mPosition) % n < mLookahead;
}

void MeshStream::seek(size_t index) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mPosition = index % mFrames.size();
        if (mLookahead < mFrames.size()) {
            for (auto it = mLoaded.begin(); it != mLoaded.end();) {
                it = inWindow(it->first) ? std::next(it) : mLoaded.erase(it);
            }
        }
    }
    mChanged.notify_all();
}

std::shared_ptr<const Mesh> MeshStream::get(size_t index, State& state) const {
    std::lock_guard<std::mutex> lock(mMutex);
    if (index < mBroken.size() && mBroken[index]) {
        state = State::Broken;
        return nullptr;
    }
    const auto it = mLoaded.find(index);
    if (it == mLoaded.end()) {
        state = State::Pending;
        return nullptr;
    }
    state = State::Ready;
    return it->second;
}

MeshStream::State MeshStream::wait(size_t index) const {
    std::unique_lock<std::mutex> lock(mMutex);
    mChanged.wait(lock, [&] { return mStop || mBroken[index] || mLoaded.count(index) > 0; });
    if (mBroken[index])
        return State::Broken;
    return mLoaded.count(index) ? State::Ready : State::Pending;
}

void MeshStream::waitAll() const {
    std::unique_lock<std::mutex> lock(mMutex);
    mChanged.wait(lock, [&] { return mStop || mTried == mFrames.size(); });
}

Bounds MeshStream::bounds() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mBounds;
}

size_t MeshStream::brokenCount() const {
    std::lock_guard<std::mutex> lock(mMutex);
    size_t count = 0;
    for (bool b : mBroken)
        count += b ? 1 : 0;
    return count;
}

std::string MeshStream::error(size_t index) const {
    std::lock_guard<std::mutex> lock(mMutex);
    return index < mErrors.size() ? mErrors[index] : std::string();
}

void MeshStream::run() {
    std::unique_lock<std::mutex> lock(mMutex);
    while (!mStop) {
        // The first frame of the window, in play order, that is neither loaded nor broken.
        size_t todo = mFrames.size();
        for (size_t k = 0; k < mLookahead; ++k) {
            const size_t i = (mPosition + k) % mFrames.size();
            if (!mBroken[i] && mLoaded.count(i) == 0) {
                todo = i;
                break;
            }
        }
        if (todo == mFrames.size()) {
            mChanged.wait(lock);
            continue;
        }
        const std::string path = mFrames[todo].path;
        lock.unlock();
        std::shared_ptr<const Mesh> mesh;
        std::string error;
        try {
            mesh = std::make_shared<const Mesh>(mLoad(path));
        } catch (const std::bad_alloc&) { // a frame too big for memory: skip it, keep playing
            error = path + ": out of memory while loading";
        } catch (const std::exception& e) { // a broken mesh never stops the player
            error = e.what();
        }
        lock.lock();
        if (!mEverTried[todo]) {
            mEverTried[todo] = true;
            ++mTried;
        }
        if (mesh) {
            mBounds.add(mesh->bounds);
            if (inWindow(todo))
                mLoaded[todo] = std::move(mesh);
        } else {
            mBroken[todo] = true;
            mErrors[todo] = error;
            if (mLog) {
                lock.unlock();
                mLog("skipping " + error);
                lock.lock();
            }
        }
        mChanged.notify_all();
    }
}

} // namespace render
} // namespace sph
