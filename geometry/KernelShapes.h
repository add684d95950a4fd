#pragma once
/// @file KernelShapes.h
/// The smoothing kernels, defined once for every stage: the solver (solver/Kernels.h, in
/// float) and the density rasteriser (volume/Rasterize.cc, sixteen voxels at a time) build
/// theirs from these. A kernel of support h is W(r) = norm / h^3 * shape(q), q = r / h,
/// zero from q = 1 on. The shapes are templates on the number type T: float, double, or a
/// GCC/clang vector of floats (whose arithmetic with float scalars broadcasts). Where a
/// kernel has two pieces, both are given and the caller picks one (a scalar branch in the
/// solver, a lane-wise select in the rasteriser).
/// @see solver/Kernels.h for the papers.

namespace sph::kernel {

inline constexpr double kPi = 3.14159265358979323846;

/// Poly6 (Mueller et al. 2003, the seed's eq. 6): 315 / (64 pi h^3) (1 - q^2)^3, i.e.
/// 315 / (64 pi h^9) (h^2 - r^2)^3.
inline constexpr double kPoly6Norm = 315.0 / (64.0 * kPi);
/// Spiky (the seed's eq. 7): 15 / (pi h^3) (1 - q)^3; its gradient's norm is 3 times that.
inline constexpr double kSpikyNorm = 15.0 / kPi;
/// The Laplacian of Mueller's viscosity kernel: 45 / (pi h^5) (1 - q), i.e. 45 / (pi h^6) (h - r).
inline constexpr double kViscosityLaplacianNorm = 45.0 / kPi;
/// The M4 cubic spline with support h (Monaghan 2005, smoothing length h / 2).
inline constexpr double kCubicNorm = 8.0 / kPi;
/// Wendland C2 in 3D (Dehnen and Aly 2012's normalisation).
inline constexpr double kWendlandNorm = 21.0 / (2.0 * kPi);

/// (1 - q^2)^3 from s = 1 - q^2 (or h^6 W / norm from s = h^2 - r^2, the solver's form).
template <typename T> T poly6Shape(T s) {
    return s * s * s;
}
/// (1 / q) d poly6Shape / dq = -6 (1 - q^2)^2, from s = 1 - q^2.
template <typename T> T poly6Grad(T s) {
    return -6.0f * (s * s);
}

/// Spiky's (1 - q)^3, from rest = 1 - q.
template <typename T> T spikyShape(T rest) {
    return rest * rest * rest;
}
/// (1 / q) d spikyShape / dq = -3 (1 - q)^2 / q, from rest = 1 - q and q > 0.
template <typename T> T spikyGrad(T rest, T q) {
    return -3.0f * (rest * rest) / q;
}

/// The cubic spline's inner piece, q <= 1/2: 6 q^3 - 6 q^2 + 1.
template <typename T> T cubicInner(T q) {
    return 6.0f * q * q * (q - 1.0f) + 1.0f;
}
/// Its outer piece, 1/2 <= q <= 1, from rest = 1 - q: 2 (1 - q)^3.
template <typename T> T cubicOuter(T rest) {
    return 2.0f * (rest * rest * rest);
}
/// (1 / q) d cubicInner / dq = 18 q - 12.
template <typename T> T cubicInnerGrad(T q) {
    return 18.0f * q - 12.0f;
}
/// (1 / q) d cubicOuter / dq = -6 (1 - q)^2 / q, from rest = 1 - q and q > 0.
template <typename T> T cubicOuterGrad(T rest, T q) {
    return -6.0f * (rest * rest) / q;
}

/// Wendland C2: (1 - q)^4 (1 + 4 q), from q and rest = 1 - q.
template <typename T> T wendlandShape(T q, T rest) {
    const T r2 = rest * rest;
    return r2 * r2 * (1.0f + 4.0f * q);
}
/// (1 / q) d wendlandShape / dq = -20 (1 - q)^3, from rest = 1 - q.
template <typename T> T wendlandGrad(T rest) {
    return -20.0f * (rest * rest * rest);
}

} // namespace sph::kernel
