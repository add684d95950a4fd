#pragma once
// Running sph_sim from tests: a small scene, the tool run or started, frame file comparison.
// Scratch folders, file contents and the command runner come from sph::test_support.

#include <Commands.h>
#include <Files.h>

#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace sph::test {

/// What obstacle the small scene has.
enum class SmallObstacle { None, Still, Moving };

/// Writes a small dam-break scene (1,024 particles, surface tension on) named
/// `<stem>.json` into @a dir with @a frames frames; returns its path. With an obstacle: a
/// sphere of radius 0.03 at (0.2, 0.05, 0.05), still or oscillating along x (amplitude 0.03,
/// 2 Hz).
fs::path writeSmallScene(const fs::path& dir, const std::string& stem, int frames,
                         SmallObstacle obstacle = SmallObstacle::None);

/// Writes the small scene with everything that changes during a run: the oscillating sphere,
/// a disc source pouring from above, a sink in one floor corner and the container open at +x;
/// `<stem>.json` in @a dir with @a frames frames (60 fps).
fs::path writeFlowScene(const fs::path& dir, const std::string& stem, int frames);

/// Runs sph_sim with @a args and waits for it: exit status (-1 when killed by a signal),
/// stdout and stderr.
CommandResult runSim(const std::vector<std::string>& args);

/// Starts sph_sim with @a args (output discarded); returns its pid.
pid_t startSim(const std::vector<std::string>& args);

/// Frame files are equal byte for byte except the 36-character UUID OpenVDB writes into
/// every file's header (a fresh random one per write). Returns "" if equal, else why not.
std::string compareVdbFiles(const fs::path& a, const fs::path& b);

} // namespace sph::test
