#include "RunStart.h"

#include "solver/Checkpoint.h"

#include <sph/Version.h>

#include <cstdio>
#include <vector>

namespace sph::tools {
namespace {

RunStart refused(std::string why) {
    RunStart start;
    start.status = 2;
    start.refusal = std::move(why);
    return start;
}

/// --resume: the newest restart state that can be read, unless the scene changed since it
/// was written (without --force) or the run is complete.
RunStart resumeStart(RunFolder& folder, const SimOptions& o, const std::string& stem,
                     const Scene& scene, const std::string& sceneJson) {
    const std::vector<int> states = folder.states();
    for (auto it = states.rbegin(); it != states.rend(); ++it) {
        Checkpoint c;
        try {
            c = readCheckpoint(folder.statePath(*it));
        } catch (const CheckpointError& e) {
            std::fprintf(stderr, "sph_sim: warning: %s; trying an older state\n", e.what());
            continue;
        }
        const std::string changes = describeSceneChanges(c.sceneJson, sceneJson);
        if (!changes.empty() && !o.force)
            return refused("the scene changed since " + folder.statePath(*it) + " was written:\n" +
                           changes +
                           "sph_sim: resuming would mix two simulations; --force resumes "
                           "anyway, --overwrite starts again");
        if (c.version != kVersion && !o.quiet)
            std::fprintf(stderr,
                         "sph_sim: warning: %s was written by sphvdb %s, "
                         "this is %s: the continuation may differ from an "
                         "uninterrupted run\n",
                         folder.statePath(*it).c_str(), c.version.c_str(), kVersion);
        if (c.state.frame >= scene.time.frames) {
            folder.pruneStates(c.state.frame, 2); // a kill may have come before it
            std::printf("sph_sim: %s: nothing to do, the run in %s is complete "
                        "(restart state at frame %d of %d)\n",
                        o.scenePath.c_str(), o.outDir.c_str(), c.state.frame, scene.time.frames);
            RunStart done;
            done.status = 0;
            return done;
        }
        RunStart start;
        start.resumeState = folder.statePath(*it);
        return start;
    }
    // A run killed after writing the files of its first checkpointed frame (or of frames
    // before it) and before that frame's restart state: starting again loses nothing that
    // resuming would keep, since that state was its first.
    if (!folder.empty() && states.empty() && o.checkpointEvery > 0 &&
        folder.lastOutputFrame() <= o.checkpointEvery) {
        if (!o.quiet)
            std::fprintf(stderr,
                         "sph_sim: %s holds %s of %s from a run stopped before its first restart "
                         "state; starting at frame 1\n",
                         o.outDir.c_str(), folder.describe().c_str(), stem.c_str());
        folder.removeOutputs();
        return {};
    }
    if (!folder.empty())
        return refused("cannot resume: " + o.outDir + " holds " + folder.describe() + " of " +
                       stem + " but no valid restart state; --overwrite starts again");
    if (!o.quiet)
        std::fprintf(stderr, "sph_sim: nothing to resume in %s; starting at frame 1\n",
                     o.outDir.c_str());
    return {};
}

} // namespace

RunStart startInFolder(RunFolder& folder, const SimOptions& o, const std::string& stem,
                       const Scene& scene, const std::string& sceneJson) {
    folder.removeTemporaries(); // left by a killed run; we hold the lock
    if (o.overwrite) {
        if (!folder.empty() && !o.quiet)
            std::fprintf(stderr, "sph_sim: --overwrite: deleting %s of %s in %s\n",
                         folder.describe().c_str(), stem.c_str(), o.outDir.c_str());
        folder.removeOutputs();
    } else if (o.resume) {
        return resumeStart(folder, o, stem, scene, sceneJson);
    } else if (!folder.empty()) {
        return refused(o.outDir + " already holds " + folder.describe() + " of " + stem +
                       "; --resume continues that run, --overwrite deletes it and starts "
                       "again, -o chooses another folder");
    }
    return {};
}

} // namespace sph::tools
