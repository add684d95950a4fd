#include "RunFolder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace fs = std::filesystem;

namespace sph::tools {
namespace {

/// The number N of "<stem>_N<suffix>" (N at least four digits), or -1.
int numberOf(const std::string& name, const std::string& stem, const std::string& suffix) {
    const std::string prefix = stem + "_";
    if (name.size() < prefix.size() + 4 + suffix.size()) return -1;
    if (name.compare(0, prefix.size(), prefix) != 0) return -1;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return -1;
    const std::string digits =
        name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(),
                                          [](unsigned char c) { return std::isdigit(c); }))
        return -1;
    return std::stoi(digits);
}

std::string numbered(const fs::path& dir, const std::string& stem, int n, const char* suffix) {
    char num[32];
    std::snprintf(num, sizeof num, "_%04d%s", n, suffix);
    return (dir / (stem + num)).string();
}

std::string ranges(const std::vector<int>& v) {
    std::string out;
    for (std::size_t i = 0; i < v.size();) {
        std::size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        if (!out.empty()) out += ",";
        out += std::to_string(v[i]);
        if (j > i) out += "-" + std::to_string(v[j]);
        i = j + 1;
    }
    return out;
}

void removeFile(const std::string& path) {
    std::error_code ec;
    fs::remove(path, ec);
    if (ec) throw std::runtime_error(path + ": cannot delete: " + ec.message());
}

} // namespace

RunFolder::RunFolder(fs::path dir, std::string stem) : mDir(std::move(dir)), mStem(std::move(stem)) {
    scan();
}

void RunFolder::scan() {
    mFrames.clear();
    mStates.clear();
    mObstacleFrames.clear();
    mPointFrames.clear();
    mTemporaries.clear();
    mHasStats = false;
    mHasStillObstacles = false;
    const std::string obstacles = mStem + "_obstacles";
    std::error_code ec;
    if (!fs::is_directory(mDir, ec)) return;
    for (const fs::directory_entry& e : fs::directory_iterator(mDir, ec)) {
        const std::string name = e.path().filename().string();
        if (const std::size_t t = name.rfind(".tmp."); t != std::string::npos) {
            const std::string base = name.substr(0, t); // what the temporary was to become
            if (base == mStem + ".stats.jsonl" || numberOf(base, mStem, ".vdb") >= 0 ||
                numberOf(base, mStem, ".state") >= 0 || base == obstacles + ".ply" ||
                numberOf(base, obstacles, ".ply") >= 0)
                mTemporaries.push_back(e.path());
            continue;
        }
        if (name == mStem + ".stats.jsonl") mHasStats = true;
        if (const int f = numberOf(name, mStem, ".vdb"); f >= 0) mFrames.push_back(f);
        if (const int s = numberOf(name, mStem, ".state"); s >= 0) mStates.push_back(s);
        if (const int o = numberOf(name, obstacles, ".ply"); o >= 0) mObstacleFrames.push_back(o);
        if (name == obstacles + ".ply") mHasStillObstacles = true;
    }
    if (ec) throw std::runtime_error(mDir.string() + ": cannot list the folder: " + ec.message());
    const fs::path points = mDir / "points";
    if (fs::is_directory(points, ec)) {
        for (const fs::directory_entry& e : fs::directory_iterator(points, ec)) {
            const std::string name = e.path().filename().string();
            if (const std::size_t t = name.rfind(".tmp."); t != std::string::npos) {
                if (numberOf(name.substr(0, t), mStem, ".vdb") >= 0)
                    mTemporaries.push_back(e.path());
                continue;
            }
            if (const int f = numberOf(name, mStem, ".vdb"); f >= 0) mPointFrames.push_back(f);
        }
        if (ec) throw std::runtime_error(points.string() + ": cannot list the folder: " + ec.message());
    }
    std::sort(mPointFrames.begin(), mPointFrames.end());
    std::sort(mFrames.begin(), mFrames.end());
    std::sort(mStates.begin(), mStates.end());
    std::sort(mObstacleFrames.begin(), mObstacleFrames.end());
}

std::string RunFolder::framePath(int frame) const { return numbered(mDir, mStem, frame, ".vdb"); }
std::string RunFolder::statePath(int frame) const { return numbered(mDir, mStem, frame, ".state"); }
std::string RunFolder::statsPath() const { return (mDir / (mStem + ".stats.jsonl")).string(); }
std::string RunFolder::pointsPath(int frame) const {
    return numbered(mDir / "points", mStem, frame, ".vdb");
}
void RunFolder::createPointsFolder() const {
    const fs::path points = mDir / "points";
    std::error_code ec;
    fs::create_directories(points, ec);
    if (ec) throw std::runtime_error(points.string() + ": cannot create the folder: " + ec.message());
}
std::string RunFolder::obstaclesPath(int frame) const {
    if (frame <= 0) return (mDir / (mStem + "_obstacles.ply")).string();
    return numbered(mDir, mStem + "_obstacles", frame, ".ply");
}

int RunFolder::lastOutputFrame() const {
    int last = 0;
    for (const std::vector<int>* v : {&mFrames, &mPointFrames, &mObstacleFrames})
        if (!v->empty()) last = std::max(last, v->back());
    return last;
}

std::string RunFolder::describe() const {
    std::vector<std::string> parts;
    if (!mFrames.empty()) parts.push_back("frames " + ranges(mFrames));
    if (!mPointFrames.empty()) parts.push_back("points " + ranges(mPointFrames));
    if (!mStates.empty()) parts.push_back("restart states " + ranges(mStates));
    if (mHasStats) parts.push_back(mStem + ".stats.jsonl");
    if (!mObstacleFrames.empty()) parts.push_back("obstacle meshes " + ranges(mObstacleFrames));
    if (mHasStillObstacles) parts.push_back(mStem + "_obstacles.ply");
    std::string out;
    for (const std::string& p : parts) out += (out.empty() ? "" : ", ") + p;
    return out;
}

std::vector<int> RunFolder::missingFrames(int upTo) const {
    std::vector<int> missing;
    for (int f = 1; f <= upTo; ++f)
        if (!std::binary_search(mFrames.begin(), mFrames.end(), f)) missing.push_back(f);
    return missing;
}

void RunFolder::removeOutputs() {
    for (int f : mFrames) removeFile(framePath(f));
    for (int f : mPointFrames) removeFile(pointsPath(f));
    for (int s : mStates) removeFile(statePath(s));
    if (mHasStats) removeFile(statsPath());
    for (int o : mObstacleFrames) removeFile(obstaclesPath(o));
    if (mHasStillObstacles) removeFile(obstaclesPath());
    scan();
}

void RunFolder::removeAfter(int frame) {
    for (int f : mFrames)
        if (f > frame) removeFile(framePath(f));
    for (int f : mPointFrames)
        if (f > frame) removeFile(pointsPath(f));
    for (int s : mStates)
        if (s > frame) removeFile(statePath(s));
    for (int o : mObstacleFrames)
        if (o > frame) removeFile(obstaclesPath(o));
    scan();
}

int RunFolder::removeTemporaries() {
    int n = 0;
    for (const fs::path& p : mTemporaries) {
        removeFile(p.string());
        ++n;
    }
    mTemporaries.clear();
    return n;
}

void RunFolder::addState(int frame) {
    const auto it = std::lower_bound(mStates.begin(), mStates.end(), frame);
    if (it == mStates.end() || *it != frame)
        mStates.insert(it, frame);
}

void RunFolder::pruneStates(int newest, int keep) {
    // The states come from the scan at construction plus addState(): the run lock keeps every
    // other writer out, so the folder need not be listed again each frame.
    std::vector<int> kept;
    std::size_t older = 0;
    for (int s : mStates)
        older += s <= newest;
    for (int s : mStates) {
        if (s <= newest && older > static_cast<std::size_t>(keep)) {
            removeFile(statePath(s));
            --older;
        } else {
            kept.push_back(s);
        }
    }
    mStates.swap(kept);
}

RunLock::RunLock(const fs::path& dir, const std::string& stem) {
    const std::string path = (dir / ("." + stem + ".lock")).string();
    mFd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (mFd < 0)
        throw std::runtime_error(path + ": cannot create the lock file: " + std::strerror(errno));
    if (::flock(mFd, LOCK_EX | LOCK_NB) != 0) {
        ::close(mFd);
        mFd = -1;
        throw std::runtime_error(dir.string() + ": another sph_sim is writing " + stem +
                                 " there (" + path + " is locked); wait for it or use -o");
    }
}

RunLock::~RunLock() {
    if (mFd >= 0) ::close(mFd);
}

} // namespace sph::tools
