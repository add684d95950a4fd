#pragma once
/// @file Checkpoint.h
/// Restart states: a versioned binary file holding a SimulationState, the scene it belongs
/// to and a checksum, written atomically. See docs/robustness.md ("Checkpoint and resume")
/// for the layout.

#include "SimulationState.h"

#include <stdexcept>
#include <string>

namespace sph {

/// A restart state that cannot be written or read: what() is "file: what is wrong".
class CheckpointError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A restart state as stored: the state plus the scene it was computed from.
struct Checkpoint {
    SimulationState state;
    std::string sceneJson;   ///< checkpointSceneJson() of the scene at writing
    std::string version;     ///< sphvdb version that wrote it
};

/// Format version written by this build; readCheckpoint() reads it, version 2 (before the
/// carried fields: it has none) and version 1 (before sources and sinks, with ids 0 .. N-1:
/// its next id is N).
constexpr std::uint32_t kCheckpointFormatVersion = 3;

/// The scene as compared on resume: sceneToJsonText() without what may change between a run
/// and its continuation (time.frames, the description).
std::string checkpointSceneJson(const Scene& scene);

/// The keys (JSON pointers, with old and new values) in which two checkpointSceneJson() texts
/// differ, one per line; empty when they describe the same simulation.
std::string describeSceneChanges(const std::string& before, const std::string& after);

/// Writes @a checkpoint to @a path through `<path>.tmp.<pid>`, synced and renamed into place.
/// @throw CheckpointError naming @a path (a full disk, an unwritable folder, ...); no
///        temporary is left behind and an existing file at @a path is untouched.
void writeCheckpoint(const std::string& path, const Checkpoint& checkpoint);

/// Reads and verifies a restart state.
/// @throw CheckpointError naming @a path when it is missing, not a restart state, of another
///        format version, truncated, inconsistent or fails its checksum.
Checkpoint readCheckpoint(const std::string& path);

} // namespace sph
