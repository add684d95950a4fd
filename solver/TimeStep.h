#pragma once
/// @file TimeStep.h
/// The sub-step rule of the seed (section 4.1.2, code excerpt 1) and how a frame is split.

#include <algorithm>
#include <cmath>

namespace sph {

/// dt = scale * min(0.4 h / c_s, 0.25 sqrt(h m / max_i |F_i|)), and never above maxDt.
/// With F = m a the force term is 0.25 sqrt(h / max_i |a_i|).
inline double stableTimeStep(double h, double speedOfSound, double maxAcceleration,
                             double scale, double maxDt) {
    double dt = 0.4 * h / speedOfSound;
    if (maxAcceleration > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / maxAcceleration));
    return std::min(scale * dt, maxDt);
}

/// Shortens dt so that sub-steps add up to exactly `remaining` (the time left in the frame):
/// the last step lands on the frame time, and a step that would leave a sliver shorter than
/// half a step is split evenly with the one before instead.
inline double clipToFrame(double dt, double remaining) {
    if (dt >= remaining) return remaining;
    if (dt > 0.5 * remaining) return 0.5 * remaining;
    return dt;
}

} // namespace sph
