#include "StatsLog.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace sph::tools {

void StatsLog::append(const FrameStats& s, std::size_t particles, std::uint64_t activeVoxels) {
    std::ostringstream line;
    line.precision(9);
    line << "{\"frame\":" << s.frame << ",\"time\":" << s.time << ",\"substeps\":" << s.substeps
         << ",\"minTimeStep\":" << s.minTimeStep << ",\"maxTimeStep\":" << s.maxTimeStep
         << ",\"maxDensityError\":" << s.maxDensityError
         << ",\"meanDensityError\":" << s.meanDensityError
         << ",\"kineticEnergy\":" << s.kineticEnergy << ",\"maxSpeed\":" << s.maxSpeed
         << ",\"particles\":" << particles << ",\"activeVoxels\":" << activeVoxels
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
