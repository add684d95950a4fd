#pragma once
/// @file Anisotropy.h
/// Per-particle ellipsoidal kernels for surfacing (Yu and Turk 2013, "Reconstructing surfaces
/// of particle-based fluids using anisotropic kernels", section 5).
///
/// For particle i and its neighbours j within r = radiusFactor * h (i itself included), with
/// weights w_ij = 1 - (|x_i - x_j| / r)^3:
///   x_w = sum_j w_ij x_j / sum_j w_ij,
///   C   = sum_j w_ij (x_j - x_w)(x_j - x_w)^T / sum_j w_ij,
/// the kernel centre is first c_i = (1 - smoothing) x_i + smoothing x_w, then, when inflation
/// mu < 0, c_i + mu (sum_j w_ij c_j / sum_j w_ij - c_i) (Taubin's inflating step, over the
/// first centres with the same weights); and with the eigenvalues
/// s1 >= s2 >= s3 of C and their unit eigenvectors e_k, the kernel's semi-axes are a_k h
/// along e_k with a_k = max(s_k, s1 / maxStretch) / s1: the longest axis is h, so a particle
/// inside the fluid (an isotropic neighbourhood) keeps the sphere of the isotropic kernel,
/// and one on the free surface becomes a disc along it. A particle with fewer than
/// minNeighbours neighbours gets a sphere of radius isolatedScale h. The kernel is
/// W(r) = W_poly6(|G r|, h) / (a1 a2 a3) with G = sum_k e_k e_k^T / a_k, which integrates
/// to one like W_poly6, so mass is kept.
///
/// Yu and Turk scale the axes by a constant k_s fitted to their scenes; normalising by the
/// longest axis instead needs no constant and never makes a kernel larger than the
/// isotropic one (docs/surfacing.md).
///
/// Deterministic: every particle's ellipsoid is computed on its own, its neighbours visited
/// in a fixed order, so the result does not depend on the thread count.

#include "volume/Errors.h"
#include "volume/ParticleView.h"

#include <cstddef>
#include <vector>

namespace sph::volume {

/// The ellipsoids of a set of particles, in the particles' order.
struct Ellipsoids {
    std::vector<float> centres; ///< 3 per particle: the smoothed kernel centre, m
    /// 3 per particle: a1 >= a2 >= a3, the semi-axes in kernel supports h (in (0, 1]).
    std::vector<float> axes;
    /// 6 per particle: M = G^T G = sum_k e_k e_k^T / a_k^2 as xx, yy, zz, xy, xz, yz; a point
    /// at offset r from the centre lies inside the kernel when r^T M r < h^2.
    std::vector<float> form;
    /// 3 per particle: the kernel's half extent along x, y, z, in h (sqrt of diag(M^-1)).
    std::vector<float> extent;
    std::size_t isolated = 0; ///< particles with too few neighbours (spheres)
};

/// Throws RasterError naming the first bad field of @a s.
void validate(const AnisotropySettings& s);

/// The ellipsoids of the particles of @a view for kernel support @a supportRadius (m).
/// @throw RasterError for bad settings, non-finite positions, or positions so far from the
///        origin (in neighbourhood radii) that the cell keys overflow.
Ellipsoids computeEllipsoids(const ParticleView& view, float supportRadius,
                             const AnisotropySettings& settings);

} // namespace sph::volume
