#pragma once
/// @file Progress.h
/// A one-line progress bar on a terminal (stderr); silent when stderr is not a terminal.

#include <chrono>
#include <string>

namespace sph::tools {

class ProgressBar {
public:
    /// @a alreadyDone frames were done before this run (a resumed run); the ETA counts only
    /// the frames this run has done.
    ProgressBar(int total, bool enabled, int alreadyDone = 0);
    /// Redraws the line after frame `done` (1-based) of `total`.
    void update(int done, int substeps, double particleStepsPerSecond);
    /// Clears the line.
    void finish();
    static std::string formatSeconds(double s);

private:
    int mTotal;
    bool mEnabled;
    int mAlreadyDone;
    std::chrono::steady_clock::time_point mStart;
};

} // namespace sph::tools
