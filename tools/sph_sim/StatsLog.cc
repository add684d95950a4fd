#include "StatsLog.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace sph::tools {

StatsLog::StatsLog(std::string path, int lastFrame) : mPath(std::move(path)) {
    std::ifstream in(mPath);
    if (!in) return; // nothing to continue
    std::string line;
    int expected = 1;
    while (expected <= lastFrame && std::getline(in, line)) {
        // Lines are written by append() below: {"frame":N,...}
        const std::string key = "{\"frame\":";
        if (line.compare(0, key.size(), key) != 0 ||
            std::strtol(line.c_str() + key.size(), nullptr, 10) != expected)
            break; // not ours or out of order: keep what came before
        mLines.push_back(line);
        ++expected;
    }
    if (in.bad()) throw std::runtime_error(mPath + ": cannot read the statistics file");
}

void StatsLog::append(const FrameStats& s, std::size_t particles, std::uint64_t activeVoxels) {
    std::ostringstream line;
    line.precision(9);
    line << "{\"frame\":" << s.frame << ",\"time\":" << s.time << ",\"substeps\":" << s.substeps
         << ",\"minTimeStep\":" << s.minTimeStep << ",\"maxTimeStep\":" << s.maxTimeStep
         << ",\"maxDensityError\":" << s.maxDensityError
         << ",\"meanDensityError\":" << s.meanDensityError
         << ",\"kineticEnergy\":" << s.kineticEnergy << ",\"maxSpeed\":" << s.maxSpeed
         << ",\"particles\":" << particles << ",\"emitted\":" << s.emitted
         << ",\"removed\":" << s.removed << ",\"activeVoxels\":" << activeVoxels;
    if (s.pressureSolves > 0)
        line << ",\"pressureIterations\":" << s.pressureIterations
             << ",\"divergenceIterations\":" << s.divergenceIterations
             << ",\"unconvergedSolves\":" << s.unconvergedSolves;
    line
         << ",\"wallSeconds\":" << s.wallSeconds << "}";
    mLines.push_back(line.str());

    const std::string tmp = mPath + ".tmp." + std::to_string(getpid());
    {
        std::ofstream out(tmp, std::ios::trunc);
        for (const std::string& l : mLines) out << l << '\n';
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            throw std::runtime_error(mPath + ": cannot write the statistics file");
        }
    }
    if (std::rename(tmp.c_str(), mPath.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(mPath + ": cannot write the statistics file");
    }
}

} // namespace sph::tools
