#pragma once
/// @file Scene.h
/// A scene as plain data: everything `sph_sim` needs to set up and run a simulation.
/// Defaults live here, in the declarations; the JSON reader (SceneReader.h) fills these
/// structs and validates them, and docs/scene-format.md documents every key.
/// Units are SI throughout: metres, seconds, kilograms.

#include "Kernels.h"

#include <geometry/SolidFwd.h>
#include <geometry/Types.h>

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace sph {

/// Where a mesh file's coordinates go: scaled (per axis) about the origin, then rotated by
/// `degrees` about `axis`, then translated.
struct MeshTransform {
    Vec3 translate = Vec3::Zero();    ///< m
    Vec3 rotateAxis = Vec3(0, 1, 0);  ///< any length but zero
    float rotateDegrees = 0.0f;       ///< right-handed about rotateAxis
    Vec3 scale = Vec3::Ones();        ///< factors per axis, each > 0
};

/// How an obstacle moves: the scene's `motion` keys as plain data; motionOf() makes the
/// geometry::RigidMotion. The obstacle as the scene places it is the body; a pose at time t
/// carries it, x(t) = R(t) (x - pivot) + pivot + d(t).
struct Motion {
    enum class Kind { Still, Keyframes, Rotation, Oscillation };
    enum class Interpolation { Linear, Smooth };
    Kind kind = Kind::Still;
    /// Keyframes: the key times (s, increasing), and per key a translation d (m) and a
    /// rotation about the pivot (axis x, y, z and degrees); an empty list means none.
    std::vector<float> times;
    std::vector<Vec3> translations;
    std::vector<Eigen::Vector4f> rotations;
    Interpolation interpolation = Interpolation::Linear;
    /// Keyframes and Rotation: the point the obstacle turns about. The reader sets it to the
    /// centre of the obstacle's bounds when the scene does not give it.
    Vec3 pivot = Vec3::Zero();
    Vec3 axis = Vec3(0, 1, 0);        ///< Rotation (normalised by the reader)
    float degreesPerSecond = 0.0f;    ///< Rotation, right-handed about axis
    Vec3 direction = Vec3(1, 0, 0);   ///< Oscillation (normalised by the reader)
    float amplitude = 0.0f;           ///< Oscillation, m
    float frequency = 0.0f;           ///< Oscillation, Hz
    float phaseDegrees = 0.0f;        ///< Oscillation: d(t) = A sin(2 pi f t + phase)
    /// Oscillation: the amplitude rises from 0 to A over this long, as (1 - cos(pi t / ramp))
    /// / 2 (s; 0: full amplitude from t = 0).
    float rampTime = 0.0f;

    bool moves() const { return kind != Kind::Still; }
};

/// A shape used for fluid blocks and obstacles. Everything that asks where a shape is (sampling,
/// boundary particles, collisions, containment checks) asks its solid (solidOf()).
struct Shape {
    enum class Kind { Box, Sphere, Cylinder, Mesh };
    Kind kind = Kind::Box;
    Box box;                          ///< Kind::Box
    Vec3 center = Vec3::Zero();       ///< Kind::Sphere, Kind::Cylinder
    float radius = 0.0f;              ///< Kind::Sphere, Kind::Cylinder
    Vec3 axis = Vec3(0, 1, 0);        ///< Kind::Cylinder (normalised by the reader)
    float height = 0.0f;              ///< Kind::Cylinder, end to end
    std::string file;                 ///< Kind::Mesh: as the scene gives it
    MeshTransform transform;          ///< Kind::Mesh
    Motion motion;                    ///< obstacles only
    /// Obstacles only: how their boundary particles are placed (docs/physics.md, "Boundaries").
    enum class Sampling {
        Lattice,  ///< the fluid's lattice points inside the solid within the kernel support
        Surface,  ///< one layer on the surface, each with its own volume (Akinci et al. 2012)
    };
    Sampling sampling = Sampling::Lattice;
    /// The solid, built once by the scene reader (a mesh's is read from `file`); empty for a
    /// shape made in code, for which solidOf() builds a box, sphere or cylinder.
    geometry::SolidPtr solid;
};

/// The solid of @a shape: shape.solid when set, else a new box, sphere or cylinder.
/// @throw geometry::GeometryError for a mesh shape that has no solid (never read).
geometry::SolidPtr solidOf(const Shape& shape);

/// The solid of @a shape where its motion has carried it at time @a t (solidOf(shape) itself
/// for a shape that does not move).
geometry::SolidPtr solidAt(const Shape& shape, double t);

/// A block of fluid particles, sampled on a cubic lattice of the scene's particle spacing.
struct FluidBlock {
    Shape shape;
    Vec3 velocity = Vec3::Zero();     ///< initial velocity, m/s
};

/// A nozzle that emits fluid (inflow): particles enter on a square lattice of the particle
/// spacing in the nozzle's plane, one layer each time the previous one has moved a spacing
/// on, all with the velocity `speed` along `direction`. The layers are timed from the scene
/// alone (layer k enters at start + (k + 1/2) d / speed), so emission needs no state of its own.
struct Source {
    enum class Kind { Disc, Rectangle };
    Kind kind = Kind::Disc;
    Vec3 center = Vec3::Zero();         ///< centre of the nozzle, m
    Vec3 direction = Vec3(0, -1, 0);    ///< where the fluid goes (normalised by the reader)
    float radius = 0.0f;                ///< Disc, m
    float width = 0.0f, height = 0.0f;  ///< Rectangle, m
    /// Rectangle: the direction of its width (projected into the nozzle's plane); zero means
    /// the automatic choice of sourceFrame().
    Vec3 widthDirection = Vec3::Zero();
    float speed = 0.0f;                 ///< m/s; 0 when the scene gives `flowRate` instead
    float flowRate = 0.0f;              ///< m^3/s; 0 when the scene gives `speed`
    float startTime = 0.0f;             ///< s, emits for startTime <= t < endTime
    float endTime = std::numeric_limits<float>::infinity();
};

/// A region that removes the fluid particles that enter it (outflow), while it is active.
struct Sink {
    Shape shape;
    float startTime = 0.0f;             ///< s, removes for startTime <= t < endTime
    float endTime = std::numeric_limits<float>::infinity();
};

/// The faces of the container, as indices into Scene::openFaces: 2 axis + (1 for the max side).
enum class Face { MinX, MaxX, MinY, MaxY, MinZ, MaxZ };

/// How the Tait pressure is treated where the density falls below rest (free surface).
enum class NegativePressure {
    Clamp,   ///< p = max(p, 0): no tensile forces (default; avoids clumping at the surface)
    Scale,   ///< p < 0 multiplied by negativePressureScale
    Allow,   ///< p used as computed
};

/// The pressure the fluid starts with.
/// How the weakly compressible model finds each particle's density (strings in the scene file).
enum class DensityEquation {
    Summation,  ///< rho_i = sum_j m W_ij every sub-step (eq. 8, the seed's)
    Continuity, ///< D rho_i / Dt = sum_j m v_ij . grad W_ij integrated, with delta-SPH diffusion
};

enum class InitialPressure {
    /// Hydrostatic where the fluid rests on something: in every lattice column along gravity,
    /// a run of fluid whose lower end touches the container or an obstacle is compressed
    /// along gravity so that each particle has the Tait density of its depth below the run's
    /// top, rho = rho0 (1 + rho0 g depth / B)^(1/gamma). Needs gravity along a coordinate
    /// axis; fluid that hangs free, and every particle under other gravity, starts as `Zero`.
    Hydrostatic,
    Zero,   ///< the uncompressed lattice: rest density, no pressure
};

/// Surface tension model names (strings in the scene file).
enum class SurfaceTensionModel { None, Akinci2013 };

/// Viscosity model names (strings in the scene file).
enum class ViscosityModel {
    Mueller2003,   ///< eq. (12) with the Mueller et al. 2003 viscosity-kernel Laplacian
};

struct FluidSettings {
    float restDensity = 1000.0f;          ///< rho0, kg/m^3
    float viscosity = 0.01f;              ///< dynamic viscosity mu, Pa s
    ViscosityModel viscosityModel = ViscosityModel::Mueller2003;
    float speedOfSound = 30.0f;           ///< c_s in the Tait equation, m/s
    float taitGamma = 7.0f;              ///< exponent gamma of the Tait equation
    NegativePressure negativePressure = NegativePressure::Clamp;
    InitialPressure initialPressure = InitialPressure::Hydrostatic;
    float negativePressureScale = 0.0f;   ///< factor for NegativePressure::Scale, in [0, 1]
    SurfaceTensionModel surfaceTensionModel = SurfaceTensionModel::None;
    float surfaceTension = 0.0f;          ///< gamma of Akinci 2013, dimensionless
    float adhesion = 0.0f;                ///< beta of Akinci 2013 (fluid-boundary), 0 = off
    float boundaryViscosity = 0.0f;       ///< dynamic viscosity against walls, Pa s
    /// alpha of the artificial viscosity of Monaghan 1992 as used by Becker and Teschner 2007
    /// (WCSPH): damps the acoustic noise that the poly6/spiky kernel pair would otherwise
    /// pump up; 0 = off. Dimensionless, typically 0.01 to 0.5.
    float artificialViscosity = 0.05f;
    DensityEquation densityEquation = DensityEquation::Summation;
    /// delta of the density diffusion (Molteni and Colagrossi 2009, with the hydrostatic
    /// correction of Fourtakas et al. 2019) in the continuity equation; 0 = none.
    float densityDiffusion = 0.1f;
};

/// An external force field, on top of gravity. Each acts as an acceleration (m/s^2).
struct ForceField {
    enum class Kind {
        Uniform,   ///< constant acceleration `acceleration` (wind)
        Point,     ///< towards `center` (strength > 0 attracts, < 0 repels)
        Vortex,    ///< tangential about the line through `center` along `axis`
    };
    enum class Falloff {
        None,          ///< full strength everywhere within `radius`
        Linear,        ///< strength * (1 - d / radius)
        InverseSquare, ///< strength * c^2 / (c^2 + d^2), c = coreRadius: ~(c/d)^2 far away
    };
    Kind kind = Kind::Uniform;
    Vec3 acceleration = Vec3::Zero(); ///< Uniform
    Vec3 center = Vec3::Zero();       ///< Point, Vortex
    Vec3 axis = Vec3(0, 1, 0);        ///< Vortex (normalised by the reader)
    float strength = 0.0f;            ///< Point, Vortex: m/s^2 at the reference distance
    float radius = std::numeric_limits<float>::infinity(); ///< Point, Vortex: range, m
    Falloff falloff = Falloff::None;
    float coreRadius = 0.05f;         ///< InverseSquare: distance c of the soft core, m
    float startTime = 0.0f;           ///< s, active for startTime <= t < endTime
    float endTime = std::numeric_limits<float>::infinity();
    bool hasRegion = false;           ///< if set, acts only on particles inside `region`
    Box region;
};

/// The pressure solver (strings in the scene file).
enum class PressureSolverKind {
    Wcsph, ///< weakly compressible, the seed's (pressure/Wcsph.h)
    Dfsph, ///< divergence-free SPH of Bender and Koschier 2017 (pressure/Dfsph.h)
};

/// How DFSPH's constant-density solve corrects a density error (docs/physics.md, "DFSPH").
enum class DensityCorrection {
    Velocity, ///< Bender and Koschier: the correcting velocity stays the particles' velocity
    Position, ///< post-stabilisation: it moves the particles; their velocity is projected
};

struct PressureSettings {
    PressureSolverKind solver = PressureSolverKind::Wcsph;
    float maxDensityError = 0.01f;     ///< DFSPH: mean compression left, percent
    float maxDivergenceError = 0.1f;   ///< DFSPH: mean compression rate x dt left, percent
    int minIterations = 2;             ///< DFSPH: of the constant-density solve
    int maxIterations = 100;           ///< DFSPH: of the constant-density solve
    int maxDivergenceIterations = 100; ///< DFSPH; 0 turns the divergence solve off
    float cflNumber = 0.4f;            ///< DFSPH: largest displacement per sub-step, spacings
    DensityCorrection densityCorrection = DensityCorrection::Velocity; ///< DFSPH
};

struct TimeSettings {
    double fps = 60.0;                ///< frames per simulated second
    int frames = 120;                 ///< number of frames to write
    float timeStepScale = 1.0f;       ///< factor on the sub-step rule (4.1.2), in (0, 1]
    float maxTimeStep = 1.0f / 240.0f;///< upper bound on a sub-step, s
    /// Before frame 1, the fluid relaxes this long with its velocities damped (s; 0: not);
    /// Simulation::settle().
    double settle = 0.0;
    double settleDamping = 0.05; ///< the damping's time constant while settling, s
};

/// The kernel the frames' density grid is rasterised with (sph::volume::SurfaceKernel).
enum class SurfaceKernel { Isotropic, Anisotropic };

struct OutputSettings {
    float voxelSize = 0.0f;           ///< m; 0 = half the particle spacing
    SurfaceKernel surfaceKernel = SurfaceKernel::Isotropic;
    /// The anisotropic kernel's neighbourhood radius in supports, centre smoothing, the
    /// inflating step after it and the largest axis ratio (sph::volume::AnisotropySettings; Yu and Turk's values).
    float anisotropyRadius = 2.0f;
    float anisotropySmoothing = 0.9f;
    float anisotropyInflation = 0.0f;
    float anisotropyMaxStretch = 4.0f;
};

struct Scene {
    std::string name;                 ///< default: the scene file's stem
    std::string sourcePath;           ///< the file it was read from (for messages)
    std::string description;          ///< free text from the scene file
    float particleSpacing = 0.02f;    ///< lattice spacing d of the initial fluid, m
    float kernelRadiusFactor = 2.0f;  ///< support radius h = factor * spacing
    KernelType kernelType = KernelType::Mueller2003; ///< density and gradient kernels
    Vec3 gravity = Vec3(0.0f, -9.81f, 0.0f); ///< m/s^2
    Box container{Vec3(0, 0, 0), Vec3(1, 1, 1)}; ///< fluid stays inside this box
    std::vector<FluidBlock> fluidBlocks;
    /// Faces of the container without a wall (indexed by Face): fluid that crosses one leaves
    /// the simulation.
    std::array<bool, 6> openFaces{};
    std::vector<Shape> obstacles;     ///< solids inside the container, still or moving
    std::vector<Source> sources;      ///< inflows
    std::vector<Sink> sinks;          ///< outflows
    std::vector<ForceField> forces;
    FluidSettings fluid;
    PressureSettings pressure;
    TimeSettings time;
    OutputSettings output;
    /// What the reader noticed but accepted (an open or inside-out mesh), one line each,
    /// "file: /json/pointer: what"; sph_sim prints them.
    std::vector<std::string> warnings;

    bool open(int axis, bool maxSide) const { return openFaces[2 * axis + (maxSide ? 1 : 0)]; }
    /// Whether the number of fluid particles can change during a run.
    bool particleCountChanges() const {
        bool anyOpen = false;
        for (bool o : openFaces) anyOpen = anyOpen || o;
        return anyOpen || !sources.empty() || !sinks.empty();
    }

    float supportRadius() const { return kernelRadiusFactor * particleSpacing; }
    float voxelSize() const { return output.voxelSize > 0 ? output.voxelSize : 0.5f * particleSpacing; }
};

} // namespace sph
