#pragma once
/// @file Progress.h
/// A one-line progress bar on a terminal (stderr); silent when stderr is not a terminal.

#include <chrono>
#include <string>

namespace sph::tools {

class ProgressBar {
public:
    ProgressBar(int total, bool enabled);
    /// Redraws the line after frame `done` (1-based) of `total`.
    void update(int done, int substeps, double particleStepsPerSecond);
    /// Clears the line.
    void finish();
    static std::string formatSeconds(double s);

private:
    int mTotal;
    bool mEnabled;
    std::chrono::steady_clock::time_point mStart;
};

} // namespace sph::tools
