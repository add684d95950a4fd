#pragma once
/// @file RunFolder.h
/// What one scene's run has left in an output folder (frames, restart states, statistics,
/// temporaries of killed runs), and a lock so two sph_sim processes never write one run.
///   DIR/<stem>_0001.vdb ...     frames
///   DIR/points/<stem>_0001.vdb ...  the particles of each frame (a PointDataGrid)
///   DIR/<stem>_0001.state ...   restart states (the newest two are kept)
///   DIR/<stem>.stats.jsonl      per-frame statistics
///   DIR/<stem>_obstacles.ply    the obstacles' surface, when none moves
///   DIR/<stem>_obstacles_0001.ply ...  the obstacles' surface each frame, when one moves
///   DIR/.<stem>.lock            held (flock) while a run writes

#include <filesystem>
#include <string>
#include <vector>

namespace sph::tools {

class RunFolder {
public:
    /// Scans @a dir (which need not exist) for the outputs of the scene @a stem.
    RunFolder(std::filesystem::path dir, std::string stem);

    std::string framePath(int frame) const;
    std::string statePath(int frame) const;
    std::string statsPath() const;
    /// The particles' file of @a frame, in DIR/points.
    std::string pointsPath(int frame) const;
    /// Creates DIR/points when missing (once, before the first points file).
    void createPointsFolder() const;
    /// The obstacles' mesh of @a frame (moving obstacles), or of the whole run (frame 0).
    std::string obstaclesPath(int frame = 0) const;

    const std::vector<int>& frames() const { return mFrames; }  ///< ascending
    const std::vector<int>& states() const { return mStates; }  ///< ascending
    bool hasStats() const { return mHasStats; }
    /// Frames with an obstacle mesh (ascending), and whether the still obstacles' one is there.
    const std::vector<int>& obstacleFrames() const { return mObstacleFrames; }
    bool hasStillObstacles() const { return mHasStillObstacles; }
    /// True when the folder holds no frame, points file, state, statistics or obstacle mesh
    /// of this scene.
    bool empty() const {
        return mFrames.empty() && mStates.empty() && !mHasStats && mObstacleFrames.empty() &&
               !mHasStillObstacles && mPointFrames.empty();
    }
    /// "frames 1-40, restart states 39-40, statistics" (what empty() looks at).
    std::string describe() const;
    /// The last frame with a frame, points or obstacle file (0 when there is none).
    int lastOutputFrame() const;
    /// Frame numbers in 1 .. @a upTo without a frame file.
    std::vector<int> missingFrames(int upTo) const;

    /// Deletes this scene's frames, points, states, statistics and obstacle meshes (for
    /// --overwrite).
    void removeOutputs();
    /// Deletes this scene's frames, points, states and obstacle meshes after @a frame (a resumed run
    /// rewrites them).
    void removeAfter(int frame);
    /// Deletes this scene's temporaries left by killed runs (*.tmp.<pid>); returns how many.
    int removeTemporaries();
    /// Records the restart state just written for @a frame (no folder listing).
    void addState(int frame);
    /// Deletes restart states older than the newest @a keep, up to frame @a newest (the states
    /// found at construction and those added since).
    void pruneStates(int newest, int keep);

private:
    void scan();
    std::filesystem::path mDir;
    std::string mStem;
    std::vector<int> mFrames, mStates, mObstacleFrames, mPointFrames;
    bool mHasStats = false, mHasStillObstacles = false;
    std::vector<std::filesystem::path> mTemporaries;
};

/// An exclusive advisory lock (flock) on DIR/.<stem>.lock, released on destruction or when
/// the process dies (also by kill -9).
class RunLock {
public:
    /// @throw std::runtime_error naming the folder when another process holds the lock.
    RunLock(const std::filesystem::path& dir, const std::string& stem);
    ~RunLock();
    RunLock(const RunLock&) = delete;
    RunLock& operator=(const RunLock&) = delete;

private:
    int mFd = -1;
};

} // namespace sph::tools
