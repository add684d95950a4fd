#pragma once
/// @file ParticleView.h
/// The solver's particles as the volume stage sees them: borrowed arrays, no copy, no
/// dependency on solver/ types. Positions and velocities are xyz-interleaved floats, so an
/// std::vector<Eigen::Vector3f> can be passed as `reinterpret_cast<const float*>(v.data())`.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

namespace sph::volume {

struct ParticleView {
    std::size_t count = 0;
    const float* positions = nullptr;   ///< 3 * count floats, m
    const float* velocities = nullptr;  ///< 3 * count floats, m/s (may be null)
    const float* densities = nullptr;   ///< count floats, SPH density rho_i, kg/m^3 (may be null)
    const std::uint32_t* ids = nullptr; ///< count stable particle ids (may be null)
};

/// Which kernel shape the rasteriser gives each particle.
enum class SurfaceKernel {
    /// The SPH interpolation itself: a sphere of radius h around every particle.
    Isotropic,
    /// Yu and Turk 2013: each particle's kernel is an ellipsoid fitted to its neighbours
    /// (flat along the free surface, a sphere in the bulk), centred on a smoothed position
    /// (Anisotropy.h). Smoother surfaces; the grid is no longer the solver's density.
    Anisotropic,
};

/// The isotropic kernel's radial shape: the solver's density kernel (kernel.type), so that
/// the `density` grid is the solver's density interpolated (solver/Kernels.h defines the
/// same three; the rasteriser evaluates them on its voxel rows, Rasterize.cc).
enum class DensityKernel {
    Poly6,       ///< 315 / (64 pi h^3) (1 - q^2)^3, q = r / h: kernel.type mueller2003
    CubicSpline, ///< 8 / (pi h^3) (6 q^3 - 6 q^2 + 1) for q <= 1/2, 16 / (pi h^3) (1 - q)^3
    WendlandC2,  ///< 21 / (2 pi h^3) (1 - q)^4 (1 + 4 q)
};

/// "poly6", "cubicSpline" or "wendlandC2" (the frame metadata `densityKernel`).
inline const char* densityKernelName(DensityKernel k) {
    return k == DensityKernel::CubicSpline  ? "cubicSpline"
           : k == DensityKernel::WendlandC2 ? "wendlandC2"
                                            : "poly6";
}

/// The kernel named @a name by densityKernelName(); false (and @a k unchanged) for another.
inline bool densityKernelNamed(const std::string& name, DensityKernel& k) {
    for (DensityKernel c :
         {DensityKernel::Poly6, DensityKernel::CubicSpline, DensityKernel::WendlandC2})
        if (name == densityKernelName(c)) {
            k = c;
            return true;
        }
    return false;
}

/// The knobs of the anisotropic kernel (Yu and Turk 2013, section 5; their names in brackets).
struct AnisotropySettings {
    /// Radius of the neighbourhood whose weighted covariance shapes a particle's kernel, in
    /// kernel supports h (r_i = 2 h_i in the paper, h_i the isotropic kernel's support).
    float radiusFactor = 2.0f;
    /// How far a particle's kernel centre moves to the weighted mean of its neighbourhood
    /// [lambda], in [0, 1]: 0 keeps the particle positions.
    float smoothing = 0.9f;
    /// The inflating step that follows [Taubin 1995's mu], <= 0: each centre moves
    /// -inflation of the way back from the weighted mean of its neighbours' smoothed centres
    /// (same weights). 0, the default, is Yu and Turk's single step, which shrinks the fluid
    /// most; with mu < -lambda the pair damps particle-scale noise and shrinks it less, but
    /// shows ridges along walls at coarse resolutions (docs/surfacing.md).
    float inflation = 0.0f;
    /// The largest ratio of the kernel's longest to its shortest axis [k_r], >= 1.
    float maxStretch = 4.0f;
    /// Fewer neighbours than this (not counting the particle) and the kernel is a sphere of
    /// isolatedScale h [N_epsilon, k_n]: a splash drop, whose covariance means nothing.
    int minNeighbours = 25;
    float isolatedScale = 0.5f; ///< in (0, 1]
};

/// How the particles are turned into grids: the solver's own kernel and constants, so the
/// `density` grid is the SPH interpolation rho(x) / rho0 = sum_j m W(x - x_j, h) / rho0 with
/// W the run's density kernel (densityKernel; the anisotropic kernel is poly6's ellipsoid).
struct RasterSettings {
    float voxelSize = 0.01f;       ///< m
    float supportRadius = 0.04f;   ///< kernel support h, m
    float particleMass = 1.0f;     ///< m, kg
    float restDensity = 1000.0f;   ///< rho0, kg/m^3
    float particleSpacing = 0.02f; ///< d, m (metadata, level-set width)
    /// Voxels whose density rho/rho0 is at or below this stay inactive (and so do their `vel`
    /// voxels), so files stay small; 0 keeps every voxel within h of a particle. In [0, 1).
    float pruneBelow = 0.0f;
    SurfaceKernel kernel = SurfaceKernel::Isotropic;
    /// The isotropic kernel's shape (poly6 has the fastest rows: one multiply and one fused
    /// multiply-add a voxel; the others take a square root and a few more).
    DensityKernel densityKernel = DensityKernel::Poly6;
    AnisotropySettings anisotropy; ///< used with SurfaceKernel::Anisotropic
    /// One share of the work among processes (sph_sim under mpirun): with shareAxis 0, 1 or
    /// 2, only the leaves whose origin's coordinate along that axis (m) lies in
    /// [shareFrom, shareTo) are made. The shares of intervals that cover the axis, merged
    /// (mergeLeaves()), are the grids of one rasterisation of all; each share needs only the
    /// particles within shareReach() of its interval (a subsequence of the whole frame's, in
    /// the same order), so a process rasterises its slab from its particles and halo.
    /// -1 (the default): every leaf.
    int shareAxis = -1;
    double shareFrom = -std::numeric_limits<double>::infinity();
    double shareTo = std::numeric_limits<double>::infinity();
};

/// How far below shareFrom and above shareTo (m) a share's particles must reach: a particle
/// farther from the interval changes none of its leaves. Isotropic: the kernel's support and
/// a leaf above; anisotropic: the neighbourhoods of the kernels that reach them too.
struct ShareReach {
    double below = 0.0, above = 0.0;
};
ShareReach shareReach(const RasterSettings& settings);

/// How far inside the isotropic kernel's iso surface the kernel of @a settings puts a flat
/// free surface (m; 0 for the isotropic kernel): both kernels rasterise the same lattice
/// half-spaces (spacing settings.particleSpacing, deep and wide enough that their edges do not
/// reach the measured patch), and this is the difference of their iso crossings at
/// @a isoValue over a patch of 4 x 4 spacings at the middle of the top, averaged over 16
/// orientations and offsets of the lattice against the cutting plane (a Halton sequence
/// through Shoemake's uniform rotations): a fluid's surface cuts its particles at any angle,
/// not only along a lattice plane (where the shift is 10% larger). The anisotropic kernel's
/// centres move inwards where a neighbourhood is one-sided (about 0.9 d at a flat surface);
/// offsetting its `surface` by this gives a flat surface back the isotropic kernel's place,
/// and so the fluid its volume, while the smoothing stays (docs/surfacing.md).
/// @throw RasterError for bad settings.
float flatSurfaceShift(const RasterSettings& settings, float isoValue = 0.5f); // Surface.cc

/// "isotropic" or "anisotropic" (the scene key output.surfaceKernel and the frame metadata).
inline const char* surfaceKernelName(SurfaceKernel k) {
    return k == SurfaceKernel::Anisotropic ? "anisotropic" : "isotropic";
}

/// Written as file and grid metadata.
struct FrameMetadata {
    int frame = 1;            ///< 1-based frame number, as in the file name
    double time = 0.0;        ///< simulated time of the frame, s
    double fps = 60.0;
    std::string sceneName;
    float isoValue = 0.5f;    ///< suggested iso value of `density` for meshing
};

} // namespace sph::volume
