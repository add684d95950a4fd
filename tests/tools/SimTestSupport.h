#pragma once
// Running sph_sim from tests: scratch folders, a small scene, processes, file comparison.

#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace sph::test {

namespace fs = std::filesystem;

/// A fresh, empty folder under the system temp dir, removed at process exit.
fs::path scratchDir(const std::string& name);

/// Writes a small dam-break scene (1,024 particles, surface tension on) named
/// `<stem>.json` into @a dir with @a frames frames; returns its path.
fs::path writeSmallScene(const fs::path& dir, const std::string& stem, int frames);

struct SimRun {
    int exitCode = -1; ///< -1 when killed by a signal
    std::string out, err;
};

/// Runs sph_sim with @a args and waits for it.
SimRun runSim(const std::vector<std::string>& args);

/// Starts sph_sim with @a args (output discarded); returns its pid.
pid_t startSim(const std::vector<std::string>& args);

std::string slurp(const fs::path& p);

/// Frame files are equal byte for byte except the 36-character UUID OpenVDB writes into
/// every file's header (a fresh random one per write). Returns "" if equal, else why not.
std::string compareVdbFiles(const fs::path& a, const fs::path& b);

/// Names of the files in @a dir, sorted.
std::vector<std::string> listFiles(const fs::path& dir);

} // namespace sph::test
