#pragma once
/// @file Smoothing.h
/// Taubin's lambda/mu smoothing (Taubin 1995, "A signal processing approach to fair surface
/// design"): a shrinking Laplacian step with lambda > 0 and an inflating one with mu < -lambda,
/// so that the mesh's low frequencies (its shape and volume) pass and the high ones (the
/// lumps of single particles) are damped. Off by default in sph_surface (`--smooth N`).

#include "TriangleMesh.h"

namespace sph::surfacing {

struct SmoothingSettings {
    int iterations = 0;   ///< lambda/mu pairs; 0 = off
    float lambda = 0.5f;  ///< in (0, 1)
    float mu = -0.53f;    ///< < -lambda (pass band k_PB = 1/lambda + 1/mu, here 0.11)
    /// No vertex ends farther than this from where the mesher put it (world units; the
    /// grid's voxel size in sph_surface); <= 0: unlimited.
    float maxDisplacement = 0.0f;
};

/// @throw SettingsError for lambda outside (0, 1), mu >= -lambda or iterations < 0.
void checkSmoothing(const SmoothingSettings& settings);

/// Smooths @a mesh in place with the normal part of the umbrella Laplacian (the mean of each
/// vertex's neighbours along edges, minus the vertex, projected on its normal), every vertex
/// from the previous positions (so the result does not depend on the order or the thread
/// count); then offsets every vertex along its normal by (V0 - V) / area so that the enclosed
/// volume is the mesher's again (to first order), moves each vertex back within
/// maxDisplacement of its start and recomputes the normals (area-weighted). Vertices on an
/// open edge of the mesh stay where they are.
/// @throw SettingsError as checkSmoothing().
void taubinSmooth(TriangleMesh& mesh, const SmoothingSettings& settings);

} // namespace sph::surfacing
