#include "Progress.h"

#include <cstdio>
#include <unistd.h>

namespace sph::tools {

ProgressBar::ProgressBar(int total, bool enabled, int alreadyDone)
    : mTotal(total), mEnabled(enabled && isatty(fileno(stderr))), mAlreadyDone(alreadyDone),
      mStart(std::chrono::steady_clock::now()) {}

std::string ProgressBar::formatSeconds(double s) {
    char buf[32];
    const long t = static_cast<long>(s + 0.5);
    if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    else std::snprintf(buf, sizeof buf, "%.1fs", s);
    return buf;
}

void ProgressBar::update(int done, int substeps, double rate) {
    if (!mEnabled) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
    const int doneHere = done - mAlreadyDone;
    const double eta = doneHere > 0 ? elapsed / doneHere * (mTotal - done) : 0.0;
    constexpr int kWidth = 28;
    const int filled = mTotal > 0 ? kWidth * done / mTotal : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, '-');
    std::fprintf(stderr, "\r[%s] frame %d/%d  %d sub-steps  %.2fM particle-steps/s  ETA %s   ",
                 bar.c_str(), done, mTotal, substeps, rate * 1e-6, formatSeconds(eta).c_str());
    std::fflush(stderr);
}

void ProgressBar::finish() {
    if (!mEnabled) return;
    std::fprintf(stderr, "\r%100s\r", "");
    std::fflush(stderr);
}

} // namespace sph::tools
