#include "SimTestSupport.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sph::test {
namespace {

std::vector<fs::path>& scratchDirs() {
    static std::vector<fs::path> dirs;
    return dirs;
}

void removeScratch() {
    for (const fs::path& d : scratchDirs()) {
        std::error_code ec;
        fs::remove_all(d, ec);
    }
}

pid_t spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
    std::vector<std::string> argv = {SPH_SIM_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargs;
    for (std::string& a : argv) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0) ::_exit(127);
        ::dup2(o, 1);
        ::dup2(e, 2);
        ::execv(cargs[0], cargs.data());
        ::_exit(127);
    }
    return pid;
}

} // namespace

fs::path scratchDir(const std::string& name) {
    static const bool registered = (std::atexit(removeScratch), true);
    (void)registered;
    fs::path dir = fs::temp_directory_path() /
                   ("sph_tools_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    scratchDirs().push_back(dir);
    return dir;
}

fs::path writeSmallScene(const fs::path& dir, const std::string& stem, int frames) {
    const fs::path path = dir / (stem + ".json");
    std::ofstream out(path);
    out << R"({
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

SimRun runSim(const std::vector<std::string>& args) {
    const fs::path tmp = fs::temp_directory_path();
    const std::string out = (tmp / ("sph_sim_out_" + std::to_string(::getpid()))).string();
    const std::string err = (tmp / ("sph_sim_err_" + std::to_string(::getpid()))).string();
    const pid_t pid = spawn(args, out, err);
    int status = 0;
    ::waitpid(pid, &status, 0);
    SimRun r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
}

pid_t startSim(const std::vector<std::string>& args) { return spawn(args, "/dev/null", "/dev/null"); }

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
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

std::vector<std::string> listFiles(const fs::path& dir) {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

} // namespace sph::test
