#include "SimTestSupport.h"

#include <algorithm>
#include <fstream>

namespace sph::test {
namespace {

/// sph_sim's command line with @a args.
std::vector<std::string> simCommand(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {SPH_SIM_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
}

} // namespace

fs::path writeSmallScene(const fs::path& dir, const std::string& stem, int frames,
                         SmallObstacle obstacle) {
    const fs::path path = dir / (stem + ".json");
    std::ofstream out(path);
    out << R"({)";
    if (obstacle != SmallObstacle::None)
        out << R"(
  "obstacles": [{"shape": "sphere", "center": [0.2, 0.05, 0.05], "radius": 0.03)"
            << (obstacle == SmallObstacle::Moving
                    ? R"(,
                 "motion": {"type": "oscillation", "direction": [1, 0, 0],
                            "amplitude": 0.03, "frequency": 2}}],)"
                    : "}],");
    out << R"(
  "particles": {"spacing": 0.0125},
  "container": {"min": [0, 0, 0], "max": [0.3, 0.25, 0.1]},
  "fluid": {"viscosity": 0.01, "speedOfSound": 20,
            "surfaceTension": {"model": "akinci2013", "coefficient": 0.5}},
  "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.1, 0.2, 0.1]}],
  "time": {"fps": 60, "frames": )"
        << frames << R"(}
})";
    return path;
}

fs::path writeFlowScene(const fs::path& dir, const std::string& stem, int frames) {
    const fs::path path = dir / (stem + ".json");
    std::ofstream out(path);
    out << R"({
  "obstacles": [{"shape": "sphere", "center": [0.2, 0.05, 0.05], "radius": 0.03,
                 "motion": {"type": "oscillation", "direction": [1, 0, 0],
                            "amplitude": 0.03, "frequency": 2}}],
  "particles": {"spacing": 0.0125},
  "container": {"min": [0, 0, 0], "max": [0.3, 0.25, 0.1], "open": ["+x"]},
  "fluid": {"viscosity": 0.01, "speedOfSound": 20,
            "surfaceTension": {"model": "akinci2013", "coefficient": 0.5}},
  "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.1, 0.2, 0.1]}],
  "sources": [{"shape": "disc", "center": [0.15, 0.22, 0.05], "radius": 0.02, "speed": 1}],
  "sinks": [{"shape": "box", "min": [0, 0, 0], "max": [0.05, 0.03, 0.1]}],
  "time": {"fps": 60, "frames": )"
        << frames << R"(}
})";
    return path;
}

CommandResult runSim(const std::vector<std::string>& args) {
    return runProgram(simCommand(args));
}

pid_t startSim(const std::vector<std::string>& args) {
    return startProgram(simCommand(args));
}

std::string compareVdbFiles(const fs::path& a, const fs::path& b) {
    std::string x = slurp(a), y = slurp(b);
    if (x.empty()) return a.string() + " is missing or empty";
    if (y.empty()) return b.string() + " is missing or empty";
    if (x.size() != y.size())
        return a.filename().string() + ": " + std::to_string(x.size()) + " against " +
               std::to_string(y.size()) + " bytes";
    // Header: magic (8), file version (4), library version (4 + 4), has grid offsets (1),
    // then the file's UUID as 36 characters.
    constexpr std::size_t kUuid = 21, kUuidLength = 36;
    if (x.size() < kUuid + kUuidLength) return a.string() + " is too short to be a VDB file";
    std::fill_n(x.begin() + kUuid, kUuidLength, '-');
    std::fill_n(y.begin() + kUuid, kUuidLength, '-');
    if (x != y) {
        const auto at = std::mismatch(x.begin(), x.end(), y.begin()).first - x.begin();
        return a.filename().string() + " differs from " + b.string() + " at byte " +
               std::to_string(at);
    }
    return "";
}

} // namespace sph::test
