#pragma once
/// @file RunStart.h
/// Where a run starts, as the first process finds its folder: at frame 1 (nothing of the
/// scene there, or --overwrite), at the newest valid restart state (--resume), not at all
/// (--resume of a complete run), or refused (the folder holds another run, or a state of a
/// changed scene).

#include "RunFolder.h"
#include "SimRun.h"

#include "solver/Scene.h"

#include <string>

namespace sph::tools {

struct RunStart {
    int status = -1;         ///< the first process's verdict: -1 go on, else the exit status
    std::string refusal;     ///< why, when refused (status 2); see RunRefused
    std::string resumeState; ///< the restart state to continue from
};

/// Decides how the run of @a scene (checkpointSceneJson() @a sceneJson) starts in @a folder,
/// whose lock the caller holds: deletes the temporaries of killed runs, and this scene's
/// outputs with --overwrite; says so on stderr, with warnings on restart states it passes
/// over, and says on stdout when there is nothing to do.
RunStart startInFolder(RunFolder& folder, const SimOptions& options, const std::string& stem,
                       const Scene& scene, const std::string& sceneJson);

} // namespace sph::tools
