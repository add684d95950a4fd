#include "SceneParams.h"

#include "SceneReader.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <utility>

namespace sph {
namespace scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Range any() {
    return {};
}
Range atLeast(double lo) {
    return {lo, kInf, false, false};
}
Range above(double lo) {
    return {lo, kInf, true, false};
}
Range closed(double lo, double hi) {
    return {lo, hi, false, false};
}
Range leftOpen(double lo, double hi) {
    return {lo, hi, true, false};
}

template <class T> using Ref = std::function<T&(Scene&, int)>;

/// A Param under construction, with chainable modifiers.
struct P {
    Param p;
    P&& req() && {
        p.required = true;
        return std::move(*this);
    }
    P&& only(std::vector<std::string> v) && {
        p.variants = std::move(v);
        return std::move(*this);
    }
    P&& def(std::string t) && {
        p.defaultText = std::move(t);
        return std::move(*this);
    }
    /// Written back only when not 0 (a key that is one of two alternatives, 0 when unset).
    P&& absentWhenZero() && {
        p.get = [get = std::move(p.get)](const Scene& s, int i) {
            Json v = get(s, i);
            return v.is_number() && v.get<double>() == 0.0 ? Json() : v;
        };
        return std::move(*this);
    }
    P&& setter(std::function<void(Scene&, int, const Json&)> f) && {
        p.set = std::move(f);
        return std::move(*this);
    }
};

P make(std::string path, ParamType type, std::string unit, std::string meaning) {
    P x;
    x.p.path = std::move(path);
    x.p.type = type;
    x.p.unit = std::move(unit);
    x.p.meaning = std::move(meaning);
    return x;
}

P object(std::string path, std::string meaning) {
    return make(std::move(path), ParamType::Object, "", std::move(meaning));
}

template <class T>
P number(std::string path, std::string unit, Range r, std::string meaning, Ref<T> ref) {
    P x = make(std::move(path), ParamType::Number, std::move(unit), std::move(meaning));
    x.p.range = r;
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        ref(s, i) = static_cast<T>(v.get<double>());
    };
    x.p.get = [ref](const Scene& s, int i) {
        const T v = ref(const_cast<Scene&>(s), i);
        return std::isfinite(v) ? Json(v) : Json();
    };
    return x;
}

P integer(std::string path, std::string unit, Range r, std::string meaning, Ref<int> ref) {
    P x = make(std::move(path), ParamType::Integer, std::move(unit), std::move(meaning));
    x.p.range = r;
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        ref(s, i) = static_cast<int>(std::llround(v.get<double>()));
    };
    x.p.get = [ref](const Scene& s, int i) { return Json(ref(const_cast<Scene&>(s), i)); };
    return x;
}

P vec3(std::string path, std::string unit, std::string meaning, Ref<Vec3> ref) {
    P x = make(std::move(path), ParamType::Vec3, std::move(unit), std::move(meaning));
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        ref(s, i) = Vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
    };
    x.p.get = [ref](const Scene& s, int i) {
        const Vec3& v = ref(const_cast<Scene&>(s), i);
        return Json::array({v[0], v[1], v[2]});
    };
    return x;
}

P text(std::string path, std::string meaning, Ref<std::string> ref) {
    P x = make(std::move(path), ParamType::String, "", std::move(meaning));
    x.p.set = [ref](Scene& s, int i, const Json& v) { ref(s, i) = v.get<std::string>(); };
    x.p.get = [ref](const Scene& s, int i) { return Json(ref(const_cast<Scene&>(s), i)); };
    return x;
}

template <class E>
P choice(std::string path, std::string meaning, std::vector<std::pair<std::string, E>> names,
         Ref<E> ref) {
    P x = make(std::move(path), ParamType::Enum, "", std::move(meaning));
    for (const auto& n : names)
        x.p.choices.push_back(n.first);
    x.p.set = [ref, names](Scene& s, int i, const Json& v) {
        for (const auto& n : names)
            if (n.first == v.get<std::string>())
                ref(s, i) = n.second;
    };
    x.p.get = [ref, names](const Scene& s, int i) {
        for (const auto& n : names)
            if (n.second == ref(const_cast<Scene&>(s), i))
                return Json(n.first);
        return Json();
    };
    return x;
}

template <class T>
P array(std::string path, std::string meaning, std::function<std::vector<T>&(Scene&)> ref) {
    P x = make(std::move(path), ParamType::Array, "", std::move(meaning));
    x.p.set = [ref](Scene& s, int, const Json& v) { ref(s).resize(v.size()); };
    x.p.get = [ref](const Scene& s, int) { return Json(ref(const_cast<Scene&>(s)).size()); };
    return x;
}

P numberList(std::string path, std::string unit, Range r, std::string meaning,
             Ref<std::vector<float>> ref) {
    P x = make(std::move(path), ParamType::NumberList, std::move(unit), std::move(meaning));
    x.p.range = r;
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        std::vector<float>& out = ref(s, i);
        out.clear();
        for (const Json& e : v)
            out.push_back(e.get<float>());
    };
    x.p.get = [ref](const Scene& s, int i) {
        const std::vector<float>& l = ref(const_cast<Scene&>(s), i);
        return l.empty() ? Json() : Json(l);
    };
    return x;
}

P vec3List(std::string path, std::string unit, std::string meaning, Ref<std::vector<Vec3>> ref) {
    P x = make(std::move(path), ParamType::Vec3List, std::move(unit), std::move(meaning));
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        std::vector<Vec3>& out = ref(s, i);
        out.clear();
        for (const Json& e : v)
            out.emplace_back(e[0].get<float>(), e[1].get<float>(), e[2].get<float>());
    };
    x.p.get = [ref](const Scene& s, int i) {
        const std::vector<Vec3>& l = ref(const_cast<Scene&>(s), i);
        if (l.empty())
            return Json();
        Json out = Json::array();
        for (const Vec3& v : l)
            out.push_back(Json::array({v[0], v[1], v[2]}));
        return out;
    };
    return x;
}

P rotationList(std::string path, std::string meaning, Ref<std::vector<Eigen::Vector4f>> ref) {
    P x = make(std::move(path), ParamType::RotationList, "degrees", std::move(meaning));
    x.p.range = closed(-3600, 3600); // the angle
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        std::vector<Eigen::Vector4f>& out = ref(s, i);
        out.clear();
        for (const Json& e : v)
            out.emplace_back(e[0].get<float>(), e[1].get<float>(), e[2].get<float>(),
                             e[3].get<float>());
    };
    x.p.get = [ref](const Scene& s, int i) {
        const std::vector<Eigen::Vector4f>& l = ref(const_cast<Scene&>(s), i);
        if (l.empty())
            return Json();
        Json out = Json::array();
        for (const Eigen::Vector4f& v : l)
            out.push_back(Json::array({v[0], v[1], v[2], v[3]}));
        return out;
    };
    return x;
}

/// The container's open faces: a list of face names.
P faceList(std::string path, std::string meaning) {
    static const char* const kNames[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
    P x = make(std::move(path), ParamType::EnumList, "", std::move(meaning));
    for (const char* n : kNames)
        x.p.choices.push_back(n);
    x.p.set = [](Scene& s, int, const Json& v) {
        s.openFaces.fill(false);
        for (const Json& e : v)
            for (int f = 0; f < 6; ++f)
                if (e.get<std::string>() == kNames[f])
                    s.openFaces[f] = true;
    };
    x.p.get = [](const Scene& s, int) {
        Json out = Json::array();
        for (int f = 0; f < 6; ++f)
            if (s.openFaces[f])
                out.push_back(kNames[f]);
        return out.empty() ? Json() : out;
    };
    return x;
}

/// The keys of an obstacle's `motion` at `prefix` ("obstacles[]").
void addMotion(std::vector<Param>& t, const std::string& prefix, Ref<Shape> shape) {
    using M = Motion;
    const std::string m = prefix + ".motion";
    auto motion = [shape](Scene& s, int i) -> M& { return shape(s, i).motion; };
    t.push_back(object(m, "How the obstacle moves; without this object it stays still. The "
                          "obstacle as placed above is the body that the motion carries: at "
                          "time t it is at R(t) (x - pivot) + pivot + d(t). Its boundary "
                          "particles move with it (their velocity enters the pressure, the "
                          "artificial and the wall viscosity), and it must stay within the "
                          "container's wall layers at every frame.")
                    .def("still")
                    .p);
    t.back().present = [motion](const Scene& s, int i) {
        return motion(const_cast<Scene&>(s), i).moves();
    };
    t.push_back(choice<M::Kind>(m + ".type",
                                "`keyframes`: through keys of translation and rotation; "
                                "`rotation`: turning at a constant rate about an axis; "
                                "`oscillation`: d(t) = direction amplitude sin(2 pi frequency t "
                                "+ phase); `still`: not moving.",
                                {{"still", M::Kind::Still},
                                 {"keyframes", M::Kind::Keyframes},
                                 {"rotation", M::Kind::Rotation},
                                 {"oscillation", M::Kind::Oscillation}},
                                [motion](Scene& s, int i) -> M::Kind& { return motion(s, i).kind; })
                    .req()
                    .p);
    t.back().discriminator = true;
    t.push_back(numberList(m + ".times", "s", atLeast(0),
                           "Times of the keys, increasing. Before the first key the obstacle "
                           "holds the first key's pose, after the last the last key's.",
                           [motion](Scene& s, int i) -> std::vector<float>& {
                               return motion(s, i).times;
                           })
                    .only({"keyframes"})
                    .req()
                    .p);
    t.back().nonEmpty = true;
    t.push_back(vec3List(m + ".translations", "m",
                         "Translation d of each key, one per time.",
                         [motion](Scene& s, int i) -> std::vector<Vec3>& {
                             return motion(s, i).translations;
                         })
                    .only({"keyframes"})
                    .def("none")
                    .p);
    t.push_back(rotationList(m + ".rotations",
                             "Rotation of each key about `pivot`, one per time: an axis (any "
                             "length, not zero where the angle is not) and an angle in degrees, "
                             "`[x, y, z, degrees]`; between keys the shorter way (slerp).",
                             [motion](Scene& s, int i) -> std::vector<Eigen::Vector4f>& {
                                 return motion(s, i).rotations;
                             })
                    .only({"keyframes"})
                    .def("none")
                    .p);
    t.push_back(choice<M::Interpolation>(
                    m + ".interpolation",
                    "Between keys: `linear` (constant velocity a segment) or `smooth` "
                    "(translations on a Catmull-Rom spline through the keys, velocity "
                    "continuous).",
                    {{"linear", M::Interpolation::Linear}, {"smooth", M::Interpolation::Smooth}},
                    [motion](Scene& s, int i) -> M::Interpolation& {
                        return motion(s, i).interpolation;
                    })
                    .only({"keyframes"})
                    .p);
    t.push_back(vec3(m + ".pivot", "m",
                     "The point the obstacle turns about (`rotation`: a point on its axis).",
                     [motion](Scene& s, int i) -> Vec3& { return motion(s, i).pivot; })
                    .only({"keyframes", "rotation"})
                    .def("centre of the obstacle's bounds")
                    .p);
    t.push_back(vec3(m + ".axis", "", "Axis of the rotation (any length but zero).",
                     [motion](Scene& s, int i) -> Vec3& { return motion(s, i).axis; })
                    .only({"rotation"})
                    .p);
    t.push_back(number<float>(m + ".degreesPerSecond", "degrees/s", closed(-1e6, 1e6),
                              "Rate of turning, right-handed about `axis`.",
                              [motion](Scene& s, int i) -> float& {
                                  return motion(s, i).degreesPerSecond;
                              })
                    .only({"rotation"})
                    .req()
                    .p);
    t.push_back(vec3(m + ".direction", "", "Direction of the oscillation (any length but zero).",
                     [motion](Scene& s, int i) -> Vec3& { return motion(s, i).direction; })
                    .only({"oscillation"})
                    .p);
    t.push_back(number<float>(m + ".amplitude", "m", atLeast(0),
                              "Amplitude A: the obstacle moves between -A and A.",
                              [motion](Scene& s, int i) -> float& { return motion(s, i).amplitude; })
                    .only({"oscillation"})
                    .req()
                    .p);
    t.push_back(number<float>(m + ".frequency", "Hz", above(0), "Frequency f.",
                              [motion](Scene& s, int i) -> float& { return motion(s, i).frequency; })
                    .only({"oscillation"})
                    .req()
                    .p);
    t.push_back(number<float>(m + ".phase", "degrees", closed(-3600, 3600),
                              "Phase at t = 0 (0: starts at rest position moving along "
                              "`direction`; 90: starts at +A, at rest).",
                              [motion](Scene& s, int i) -> float& {
                                  return motion(s, i).phaseDegrees;
                              })
                    .only({"oscillation"})
                    .p);
    t.push_back(number<float>(m + ".rampTime", "s", closed(0, 1e6),
                              "The amplitude rises from 0 to `amplitude` over this long, as "
                              "(1 - cos(pi t / rampTime)) / 2: a wave paddle that starts "
                              "from rest instead of at full speed (0: no ramp).",
                              [motion](Scene& s, int i) -> float& { return motion(s, i).rampTime; })
                    .only({"oscillation"})
                    .p);
}

const std::vector<std::pair<std::string, Shape::Kind>> kShapes = {
    {"box", Shape::Kind::Box},
    {"sphere", Shape::Kind::Sphere},
    {"cylinder", Shape::Kind::Cylinder},
    {"mesh", Shape::Kind::Mesh}};

/// A number for all three components or an array of three ("scale": 2 or [1, 2, 1]).
P numberOrVec3(std::string path, std::string unit, Range r, std::string meaning, Ref<Vec3> ref) {
    P x = make(std::move(path), ParamType::NumberOrVec3, std::move(unit), std::move(meaning));
    x.p.range = r;
    x.p.set = [ref](Scene& s, int i, const Json& v) {
        ref(s, i) = v.is_number() ? Vec3::Constant(v.get<float>())
                                  : Vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
    };
    x.p.get = [ref](const Scene& s, int i) {
        const Vec3& v = ref(const_cast<Scene&>(s), i);
        if (v[0] == v[1] && v[1] == v[2])
            return Json(v[0]);
        return Json::array({v[0], v[1], v[2]});
    };
    return x;
}

/// The keys of a shape (fluid block or obstacle) at `prefix` ("fluidBlocks[]").
void addShape(std::vector<Param>& t, const std::string& prefix, const std::string& what,
              Ref<Shape> shape) {
    t.push_back(
        choice<Shape::Kind>(prefix + ".shape", "Shape of the " + what + ".", kShapes,
                            [shape](Scene& s, int i) -> Shape::Kind& { return shape(s, i).kind; })
            .req()
            .p);
    t.back().discriminator = true;
    t.push_back(vec3(prefix + ".min", "m", "Lower corner of the box.",
                     [shape](Scene& s, int i) -> Vec3& { return shape(s, i).box.min; })
                    .only({"box"})
                    .req()
                    .p);
    t.push_back(vec3(prefix + ".max", "m",
                     "Upper corner of the box; greater than `min` on every axis.",
                     [shape](Scene& s, int i) -> Vec3& { return shape(s, i).box.max; })
                    .only({"box"})
                    .req()
                    .p);
    t.push_back(vec3(prefix + ".center", "m", "Centre of the sphere, or of the cylinder's axis.",
                     [shape](Scene& s, int i) -> Vec3& { return shape(s, i).center; })
                    .only({"sphere", "cylinder"})
                    .req()
                    .p);
    t.push_back(number<float>(prefix + ".radius", "m", above(0),
                              "Radius of the sphere or the cylinder.",
                              [shape](Scene& s, int i) -> float& { return shape(s, i).radius; })
                    .only({"sphere", "cylinder"})
                    .req()
                    .p);
    t.push_back(vec3(prefix + ".axis", "", "Direction of the cylinder's axis (any length but zero).",
                     [shape](Scene& s, int i) -> Vec3& { return shape(s, i).axis; })
                    .only({"cylinder"})
                    .p);
    t.push_back(number<float>(prefix + ".height", "m", above(0),
                              "Length of the cylinder along its axis, cap to cap (centred on "
                              "`center`).",
                              [shape](Scene& s, int i) -> float& { return shape(s, i).height; })
                    .only({"cylinder"})
                    .req()
                    .p);
    t.push_back(text(prefix + ".file",
                     "Mesh file (OBJ, PLY, STL, OFF); a relative path is relative to the scene "
                     "file. Its inside is decided by the generalised winding number, so open "
                     "seams, duplicated vertices and inside-out or mixed faces still work (with a "
                     "warning).",
                     [shape](Scene& s, int i) -> std::string& { return shape(s, i).file; })
                    .only({"mesh"})
                    .req()
                    .p);
    t.push_back(object(prefix + ".transform",
                       "Placement of the mesh: scaled about the origin, then rotated, then "
                       "translated.")
                    .only({"mesh"})
                    .def("none")
                    .p);
    t.push_back(vec3(prefix + ".transform.translate", "m", "Translation, applied last.",
                     [shape](Scene& s, int i) -> Vec3& { return shape(s, i).transform.translate; })
                    .p);
    t.push_back(object(prefix + ".transform.rotate",
                       "Rotation by `degrees` about `axis` (right-handed), after the scale.")
                    .def("none")
                    .p);
    t.push_back(vec3(prefix + ".transform.rotate.axis", "", "Axis of the rotation (any length but zero).",
                     [shape](Scene& s, int i) -> Vec3& { return shape(s, i).transform.rotateAxis; })
                    .p);
    t.push_back(number<float>(prefix + ".transform.rotate.degrees", "degrees", closed(-3600, 3600),
                              "Angle of the rotation.",
                              [shape](Scene& s, int i) -> float& {
                                  return shape(s, i).transform.rotateDegrees;
                              })
                    .p);
    t.push_back(numberOrVec3(prefix + ".transform.scale", "", above(0),
                             "Scale factor about the origin: one number, or one per axis.",
                             [shape](Scene& s, int i) -> Vec3& { return shape(s, i).transform.scale; })
                    .p);
}

std::vector<Param> buildTable() {
    std::vector<Param> t;
    auto add = [&t](P&& x) { t.push_back(std::move(x.p)); };
    using S = Scene;

    add(text("name", "Name of the scene (for messages and statistics).",
             [](S& s, int) -> std::string& { return s.name; })
            .def("the file's stem"));
    add(text("description", "Free text, ignored by the simulator.",
             [](S& s, int) -> std::string& { return s.description; }));
    add(vec3("gravity", "m/s^2", "Gravitational acceleration.",
             [](S& s, int) -> Vec3& { return s.gravity; }));

    add(object("particles",
               "Resolution of the fluid: give exactly one of `spacing` and `radius`."));
    add(number<float>("particles.spacing", "m", above(0),
                      "Lattice spacing d of the initial fluid particles (and of the boundary "
                      "particles).",
                      [](S& s, int) -> float& { return s.particleSpacing; }));
    add(make("particles.radius", ParamType::Number, "m",
             "Particle radius r, instead of `spacing`: the spacing is 2 r.")
            .def("-")
            .setter([](S& s, int, const Json& v) {
                s.particleSpacing = 2.0f * static_cast<float>(v.get<double>());
            }));
    t.back().range = above(0);

    add(object("kernel", "The SPH smoothing kernels."));
    add(number<float>("kernel.supportFactor", "", closed(1.5, 4),
                      "Support radius h of the kernels in particle spacings: h = supportFactor d.",
                      [](S& s, int) -> float& { return s.kernelRadiusFactor; }));
    add(choice<KernelType>(
        "kernel.type",
        "Kernels of densities and pressure gradients: `mueller2003` poly6 and spiky (the "
        "seed's pair), `cubicSpline` the cubic spline for both, `wendlandC2` the Wendland C2 "
        "kernel for both. Viscosity, surface tension and the frames' density grid keep their "
        "own kernels (docs/physics.md).",
        {{kernelName(KernelType::Mueller2003), KernelType::Mueller2003},
         {kernelName(KernelType::CubicSpline), KernelType::CubicSpline},
         {kernelName(KernelType::WendlandC2), KernelType::WendlandC2}},
        [](S& s, int) -> KernelType& { return s.kernelType; }));

    add(object("container", "The box that holds the fluid; its walls are boundary particles.")
            .req());
    add(vec3("container.min", "m", "Lower corner.", [](S& s, int) -> Vec3& {
            return s.container.min;
        }).req());
    add(vec3("container.max", "m", "Upper corner; greater than `min` on every axis.",
             [](S& s, int) -> Vec3& { return s.container.max; })
            .req());
    add(faceList("container.open",
                 "Faces without a wall, from `\"-x\"`, `\"+x\"`, `\"-y\"`, `\"+y\"`, "
                 "`\"-z\"`, `\"+z\"` (`\"-x\"` is the face at `min` x): fluid that crosses one "
                 "leaves the simulation (an outflow).")
            .def("none (closed)"));

    add(object("fluid", "Material of the fluid."));
    add(number<float>("fluid.restDensity", "kg/m^3", above(0), "Rest density rho0.",
                      [](S& s, int) -> float& { return s.fluid.restDensity; }));
    add(number<float>("fluid.viscosity", "Pa s", atLeast(0), "Dynamic viscosity mu.",
                      [](S& s, int) -> float& { return s.fluid.viscosity; }));
    add(choice<ViscosityModel>(
        "fluid.viscosityModel",
        "Viscosity force: `mueller2003` uses the viscosity-kernel Laplacian of Mueller et al. "
        "2003.",
        {{"mueller2003", ViscosityModel::Mueller2003}},
        [](S& s, int) -> ViscosityModel& { return s.fluid.viscosityModel; }));
    add(number<float>("fluid.speedOfSound", "m/s", above(0),
                      "Speed of sound c_s of the Tait equation, B = rho0 c_s^2 / gamma; about 10 "
                      "times the fastest flow keeps density errors near 1%.",
                      [](S& s, int) -> float& { return s.fluid.speedOfSound; }));
    add(number<float>("fluid.taitGamma", "", closed(1, 15), "Exponent gamma of the Tait equation.",
                      [](S& s, int) -> float& { return s.fluid.taitGamma; }));
    add(choice<NegativePressure>(
        "fluid.negativePressure",
        "Pressure below rest density (free surface): `clamp` sets it to 0, `scale` multiplies it "
        "by `negativePressureScale`, `allow` keeps it (tensile forces).",
        {{"clamp", NegativePressure::Clamp},
         {"scale", NegativePressure::Scale},
         {"allow", NegativePressure::Allow}},
        [](S& s, int) -> NegativePressure& { return s.fluid.negativePressure; }));
    add(choice<InitialPressure>(
        "fluid.initialPressure",
        "Pressure at the start: `hydrostatic` compresses each lattice column of fluid that rests "
        "on the container or an obstacle along gravity so that every particle starts with the "
        "Tait density of its depth below the column's top (gravity along a coordinate axis "
        "only; other fluid starts as with `zero`); `zero` starts on the uncompressed lattice at "
        "rest density, which makes a resting pool oscillate.",
        {{"hydrostatic", InitialPressure::Hydrostatic}, {"zero", InitialPressure::Zero}},
        [](S& s, int) -> InitialPressure& { return s.fluid.initialPressure; }));
    add(number<float>("fluid.negativePressureScale", "", closed(0, 1),
                      "Factor on negative pressure when `negativePressure` is `scale`.",
                      [](S& s, int) -> float& { return s.fluid.negativePressureScale; }));
    add(object("fluid.surfaceTension",
               "Surface tension. Without this object there is none; with it, `model` is "
               "required."));
    add(choice<SurfaceTensionModel>(
            "fluid.surfaceTension.model",
            "`none`, or `akinci2013`: cohesion and curvature forces of Akinci et al. 2013.",
            {{"none", SurfaceTensionModel::None}, {"akinci2013", SurfaceTensionModel::Akinci2013}},
            [](S& s, int) -> SurfaceTensionModel& { return s.fluid.surfaceTensionModel; })
            .req());
    t.back().discriminator = true;
    add(number<float>("fluid.surfaceTension.coefficient", "", atLeast(0),
                      "Surface tension coefficient gamma of Akinci et al. 2013.",
                      [](S& s, int) -> float& { return s.fluid.surfaceTension; })
            .only({"akinci2013"})
            .req());
    add(number<float>(
        "fluid.adhesion", "", atLeast(0),
        "Adhesion beta of Akinci et al. 2013 between fluid and walls/obstacles; 0 is off.",
        [](S& s, int) -> float& { return s.fluid.adhesion; }));
    add(number<float>("fluid.boundaryViscosity", "Pa s", atLeast(0),
                      "Dynamic viscosity against walls and obstacles; 0 is free slip.",
                      [](S& s, int) -> float& { return s.fluid.boundaryViscosity; }));
    add(number<float>("fluid.artificialViscosity", "", atLeast(0),
                      "alpha of the artificial viscosity of Monaghan 1992 as Becker and Teschner "
                      "2007 use it with the Tait equation: damps the acoustic noise of weakly "
                      "compressible SPH; 0 is off, typical 0.01 to 0.5.",
                      [](S& s, int) -> float& { return s.fluid.artificialViscosity; }));
    add(choice<DensityEquation>(
        "fluid.densityEquation",
        "How each particle's density is found: `summation` sums the kernel over the neighbours "
        "every sub-step (the seed's eq. 8; the free surface is under-dense); `continuity` "
        "integrates D rho / Dt = sum_j m v_ij . grad W_ij from the start (the free surface "
        "stays at rest density), with the density diffusion `densityDiffusion`.",
        {{"summation", DensityEquation::Summation}, {"continuity", DensityEquation::Continuity}},
        [](S& s, int) -> DensityEquation& { return s.fluid.densityEquation; }));
    t.back().discriminator = true;
    add(number<float>("fluid.densityDiffusion", "", closed(0, 1),
                      "delta of the delta-SPH density diffusion (Molteni and Colagrossi 2009) "
                      "with the hydrostatic correction of Fourtakas et al. 2019; 0 is none, "
                      "0.1 is usual.",
                      [](S& s, int) -> float& { return s.fluid.densityDiffusion; })
            .only({"continuity"}));

    add(object("pressure", "The pressure solver and its settings."));
    add(choice<PressureSolverKind>(
        "pressure.solver",
        "`wcsph`: weakly compressible SPH, pressure from the Tait equation of state (the "
        "seed's; the sub-step is bound by the speed of sound); `dfsph`: divergence-free SPH "
        "(Bender and Koschier 2017), two pressure solves per sub-step and a sub-step bound by "
        "the flow speed (`cflNumber`). docs/physics.md compares them.",
        {{"wcsph", PressureSolverKind::Wcsph}, {"dfsph", PressureSolverKind::Dfsph}},
        [](S& s, int) -> PressureSolverKind& { return s.pressure.solver; }));
    t.back().discriminator = true;
    add(number<float>("pressure.maxDensityError", "%", above(0),
                      "DFSPH: the constant-density solve iterates until the mean compression "
                      "left over all particles is at most this.",
                      [](S& s, int) -> float& { return s.pressure.maxDensityError; })
            .only({"dfsph"}));
    add(number<float>("pressure.maxDivergenceError", "%", above(0),
                      "DFSPH: the divergence solve iterates until the mean compression rate "
                      "left, times a sub-step, is at most this (particles with full "
                      "neighbourhoods).",
                      [](S& s, int) -> float& { return s.pressure.maxDivergenceError; })
            .only({"dfsph"}));
    add(integer("pressure.minIterations", "", closed(0, 1e4),
                "DFSPH: fewest iterations of the constant-density solve.",
                [](S& s, int) -> int& { return s.pressure.minIterations; })
            .only({"dfsph"}));
    add(integer("pressure.maxIterations", "", closed(1, 1e4),
                "DFSPH: most iterations of the constant-density solve (statistics count the "
                "solves that stop here).",
                [](S& s, int) -> int& { return s.pressure.maxIterations; })
            .only({"dfsph"}));
    add(integer("pressure.maxDivergenceIterations", "", closed(0, 1e4),
                "DFSPH: most iterations of the divergence solve; 0 turns it off.",
                [](S& s, int) -> int& { return s.pressure.maxDivergenceIterations; })
            .only({"dfsph"}));
    add(number<float>("pressure.cflNumber", "", leftOpen(0, 1),
                      "DFSPH: the sub-step is the longest in which no particle moves more than "
                      "this many particle spacings (v dt + a dt^2), and at most "
                      "`time.maxTimeStep`.",
                      [](S& s, int) -> float& { return s.pressure.cflNumber; })
            .only({"dfsph"}));
    add(choice<DensityCorrection>(
            "pressure.densityCorrection",
            "DFSPH: what the constant-density solve's correction of a density error becomes. "
            "`velocity` (Bender and Koschier): the particles keep the velocity that moved them "
            "back to rest density, and the divergence solve takes it out at the next sub-step; "
            "`position` (post-stabilisation, Cline and Pai 2003): the correction moves the "
            "particles, and their velocity is that of a second solve, of the compression rate "
            "alone, which replaces the divergence solve (the same number of solves). `position` "
            "does not feed the density errors of every sub-step into the motion: water at rest "
            "settles (docs/physics.md, \"DFSPH\"); one process only (docs/parallel.md).",
            {{"velocity", DensityCorrection::Velocity}, {"position", DensityCorrection::Position}},
            [](S& s, int) -> DensityCorrection& { return s.pressure.densityCorrection; })
            .only({"dfsph"}));

    add(array<FluidBlock>("fluidBlocks",
                          "The initial fluid: the union of these shapes, sampled on the lattice of "
                          "the particle spacing, outside obstacles. Needs at least one element "
                          "unless the scene has `sources`.",
                          [](S& s) -> std::vector<FluidBlock>& { return s.fluidBlocks; })
            .def("**required** without `sources`"));
    addShape(t, "fluidBlocks[]", "block",
             [](S& s, int i) -> Shape& { return s.fluidBlocks[i].shape; });
    add(vec3("fluidBlocks[].velocity", "m/s", "Initial velocity of the block's particles.",
             [](S& s, int i) -> Vec3& { return s.fluidBlocks[i].velocity; }));

    add(array<Shape>("obstacles", "Solids inside the container, still or moving.",
                     [](S& s) -> std::vector<Shape>& { return s.obstacles; }));
    addShape(t, "obstacles[]", "obstacle", [](S& s, int i) -> Shape& { return s.obstacles[i]; });
    add(choice<Shape::Sampling>(
        "obstacles[].boundary",
        "How the obstacle's boundary particles are placed: `lattice`, the fluid's lattice points "
        "inside the solid within the kernel support (exact rest density beside a flat wall); "
        "`surface`, one layer sampled on the surface, each with its own volume (Akinci et al. "
        "2012), for walls thinner than the support (docs/physics.md, \"Boundaries\").",
        {{"lattice", Shape::Sampling::Lattice}, {"surface", Shape::Sampling::Surface}},
        [](S& s, int i) -> Shape::Sampling& { return s.obstacles[i].sampling; }));
    addMotion(t, "obstacles[]", [](S& s, int i) -> Shape& { return s.obstacles[i]; });

    using Src = Source;
    add(array<Src>("sources",
                   "Inflows: nozzles that emit fluid. Particles enter on a square lattice of the "
                   "particle spacing in the nozzle's plane, a layer each time the one before has "
                   "moved a spacing on, and a lattice point closer than 3/4 spacing to fluid "
                   "already there (or inside an obstacle) is skipped.",
                   [](S& s) -> std::vector<Src>& { return s.sources; }));
    add(choice<Src::Kind>("sources[].shape",
                          "`disc` (`radius`) or `rectangle` (`width` by `height`).",
                          {{"disc", Src::Kind::Disc}, {"rectangle", Src::Kind::Rectangle}},
                          [](S& s, int i) -> Src::Kind& { return s.sources[i].kind; })
            .req());
    t.back().discriminator = true;
    add(vec3("sources[].center", "m", "Centre of the nozzle.",
             [](S& s, int i) -> Vec3& { return s.sources[i].center; })
            .req());
    add(vec3("sources[].direction", "", "Direction of the flow, normal to the nozzle (any "
             "length but zero).",
             [](S& s, int i) -> Vec3& { return s.sources[i].direction; }));
    add(number<float>("sources[].radius", "m", above(0), "Radius of the disc.",
                      [](S& s, int i) -> float& { return s.sources[i].radius; })
            .only({"disc"})
            .req());
    add(number<float>("sources[].width", "m", above(0),
                      "Width of the rectangle (round(width / spacing) lattice points, at least "
                      "one).",
                      [](S& s, int i) -> float& { return s.sources[i].width; })
            .only({"rectangle"})
            .req());
    add(number<float>("sources[].height", "m", above(0), "Height of the rectangle.",
                      [](S& s, int i) -> float& { return s.sources[i].height; })
            .only({"rectangle"})
            .req());
    add(vec3("sources[].widthDirection", "",
             "Direction of the rectangle's width (projected into the nozzle's plane; not along "
             "`direction`).",
             [](S& s, int i) -> Vec3& { return s.sources[i].widthDirection; })
            .only({"rectangle"})
            .def("the axis least aligned with `direction`"));
    add(number<float>("sources[].speed", "m/s", above(0),
                      "Speed of the emitted fluid; give exactly one of `speed` and `flowRate`. "
                      "Below fluid.speedOfSound.",
                      [](S& s, int i) -> float& { return s.sources[i].speed; })
            .def("-")
            .absentWhenZero());
    add(number<float>("sources[].flowRate", "m^3/s", above(0),
                      "Volume emitted per second, instead of `speed`: the speed is the flow rate "
                      "over the nozzle lattice's area (its points times spacing^2).",
                      [](S& s, int i) -> float& { return s.sources[i].flowRate; })
            .def("-")
            .absentWhenZero());
    add(number<float>("sources[].start", "s", atLeast(0), "Start of the emission.",
                      [](S& s, int i) -> float& { return s.sources[i].startTime; }));
    add(number<float>("sources[].end", "s", above(0),
                      "End of the emission (emits for start <= t < end); greater than `start`.",
                      [](S& s, int i) -> float& { return s.sources[i].endTime; })
            .def("unlimited"));

    add(array<Sink>("sinks", "Outflows: regions that remove the fluid particles in them.",
                    [](S& s) -> std::vector<Sink>& { return s.sinks; }));
    addShape(t, "sinks[]", "sink", [](S& s, int i) -> Shape& { return s.sinks[i].shape; });
    add(number<float>("sinks[].start", "s", atLeast(0), "Start of the removal.",
                      [](S& s, int i) -> float& { return s.sinks[i].startTime; }));
    add(number<float>("sinks[].end", "s", above(0),
                      "End of the removal (removes for start <= t < end); greater than `start`.",
                      [](S& s, int i) -> float& { return s.sinks[i].endTime; })
            .def("unlimited"));

    using F = ForceField;
    add(array<F>("forces", "External force fields, each an acceleration added to gravity.",
                 [](S& s) -> std::vector<F>& { return s.forces; }));
    add(choice<F::Kind>(
            "forces[].type",
            "`uniform`: constant acceleration (wind); `point`: towards `center` "
            "(strength > 0 attracts, < 0 repels); `vortex`: tangential about the "
            "line through `center` along `axis` (right-handed).",
            {{"uniform", F::Kind::Uniform}, {"point", F::Kind::Point}, {"vortex", F::Kind::Vortex}},
            [](S& s, int i) -> F::Kind& { return s.forces[i].kind; })
            .req());
    t.back().discriminator = true;
    add(vec3("forces[].acceleration", "m/s^2", "The constant acceleration.",
             [](S& s, int i) -> Vec3& { return s.forces[i].acceleration; })
            .only({"uniform"})
            .req());
    add(vec3("forces[].center", "m", "Centre of the attractor, or a point on the vortex axis.",
             [](S& s, int i) -> Vec3& { return s.forces[i].center; })
            .only({"point", "vortex"})
            .req());
    add(vec3("forces[].axis", "", "Direction of the vortex axis; not zero (normalised on reading).",
             [](S& s, int i) -> Vec3& { return s.forces[i].axis; })
            .only({"vortex"}));
    add(number<float>("forces[].strength", "m/s^2", any(),
                      "Acceleration at full strength (see `falloff`).",
                      [](S& s, int i) -> float& { return s.forces[i].strength; })
            .only({"point", "vortex"})
            .req());
    add(number<float>("forces[].radius", "m", above(0),
                      "Range: no force beyond this distance from the centre (or axis).",
                      [](S& s, int i) -> float& { return s.forces[i].radius; })
            .only({"point", "vortex"})
            .def("unlimited"));
    add(choice<F::Falloff>("forces[].falloff",
                           "`none`: full strength within `radius`; `linear`: strength (1 - d / "
                           "radius); `inverseSquare`: strength c^2 / (c^2 + d^2) with c = `coreRadius`.",
                           {{"none", F::Falloff::None},
                            {"linear", F::Falloff::Linear},
                            {"inverseSquare", F::Falloff::InverseSquare}},
                           [](S& s, int i) -> F::Falloff& { return s.forces[i].falloff; })
            .only({"point", "vortex"}));
    add(number<float>("forces[].coreRadius", "m", above(0),
                      "Soft core c of the `inverseSquare` falloff: full strength at the centre, "
                      "about strength (c / d)^2 far away.",
                      [](S& s, int i) -> float& { return s.forces[i].coreRadius; })
            .only({"point", "vortex"}));
    add(number<float>("forces[].start", "s", atLeast(0), "Start of the active time window.",
                      [](S& s, int i) -> float& { return s.forces[i].startTime; }));
    add(number<float>("forces[].end", "s", above(0),
                      "End of the active time window (active for start <= t < end); greater than "
                      "`start`.",
                      [](S& s, int i) -> float& { return s.forces[i].endTime; })
            .def("unlimited"));
    add(object("forces[].region", "If given, the force acts only on particles inside this box.")
            .def("everywhere")
            .setter([](S& s, int i, const Json&) { s.forces[i].hasRegion = true; }));
    t.back().present = [](const S& s, int i) { return s.forces[i].hasRegion; };
    add(vec3("forces[].region.min", "m", "Lower corner of the region.", [](S& s, int i) -> Vec3& {
            return s.forces[i].region.min;
        }).req());
    add(vec3("forces[].region.max", "m", "Upper corner of the region; greater than `min`.",
             [](S& s, int i) -> Vec3& { return s.forces[i].region.max; })
            .req());

    add(object("time", "Frames and sub-steps."));
    add(number<double>("time.fps", "1/s", above(0), "Frames per simulated second.",
                       [](S& s, int) -> double& { return s.time.fps; }));
    add(integer("time.frames", "", closed(1, 1e6), "Number of frames to simulate and write.",
                [](S& s, int) -> int& { return s.time.frames; }));
    add(number<float>("time.timeStepScale", "", leftOpen(0, 1),
                      "Factor on the sub-step rule dt = min(0.4 h / c_s, 0.25 sqrt(h m / max|F|)).",
                      [](S& s, int) -> float& { return s.time.timeStepScale; }));
    add(number<float>("time.maxTimeStep", "s", leftOpen(0, 1),
                      "Upper bound on a sub-step. With `pressure.solver` `dfsph` a shorter bound "
                      "is not more accurate: beside the walls the velocity form turns the density "
                      "error each solve leaves into motion of e d / dt, so a resting pool gets "
                      "noisier and waves lose more (docs/physics.md, \"Where the velocity form's "
                      "pump sits\").",
                      [](S& s, int) -> float& { return s.time.maxTimeStep; }));
    add(number<double>("time.settle", "s", closed(0, 3600),
                       "Before frame 1, the fluid relaxes this long with its velocities damped "
                       "(dynamic relaxation: obstacles still where they start, no source, sink or "
                       "open face at work), then starts at rest at t = 0 from the positions the "
                       "discrete model holds still: a resting pool or a flume stays calm where "
                       "the sampled lattice would first slosh and ring (docs/physics.md, "
                       "\"Settling before the first frame\"). 0: start from the sampled "
                       "lattice. A resumed run does not settle again.",
                       [](S& s, int) -> double& { return s.time.settle; }));
    add(number<double>("time.settleDamping", "s", leftOpen(0, 100),
                       "Time constant of the damping while settling: every sub-step multiplies "
                       "the velocities by exp(-dt / settleDamping). Motions slower than about "
                       "1 / (2 settleDamping) rad/s are overdamped and creep to rest at omega^2 "
                       "settleDamping; faster ones decay at 1 / (2 settleDamping) per second.",
                       [](S& s, int) -> double& { return s.time.settleDamping; }));

    add(object("output", "What is written per frame."));
    add(number<float>("output.voxelSize", "m", atLeast(0),
                      "Voxel size of the density grid; 0 means half the particle spacing.",
                      [](S& s, int) -> float& { return s.output.voxelSize; }));
    add(choice<SurfaceKernel>(
        "output.surfaceKernel",
        "Kernel of the frames' `density` and `surface` grids: `isotropic` is the SPH density "
        "(poly6 spheres); `anisotropic` gives each particle an ellipsoid fitted to its "
        "neighbours (Yu and Turk 2013), flat along the free surface, for smoother surfaces; "
        "its `surface` is moved out by the flat-surface shift (metadata `surfaceOffset`), "
        "so that it keeps the fluid's volume (docs/surfacing.md).",
        {{"isotropic", SurfaceKernel::Isotropic}, {"anisotropic", SurfaceKernel::Anisotropic}},
        [](S& s, int) -> SurfaceKernel& { return s.output.surfaceKernel; }));
    t.back().discriminator = true;
    add(number<float>("output.anisotropyRadius", "", leftOpen(0, 4),
                      "Radius of the neighbourhood that shapes each anisotropic kernel, in "
                      "kernel supports h.",
                      [](S& s, int) -> float& { return s.output.anisotropyRadius; })
            .only({"anisotropic"}));
    add(number<float>("output.anisotropySmoothing", "", closed(0, 1),
                      "How far each anisotropic kernel's centre moves to the weighted mean of "
                      "its neighbourhood (lambda of Yu and Turk): smoother, but the density's "
                      "iso surface shrinks (the `surface` grid's shift gives the volume back; "
                      "docs/surfacing.md).",
                      [](S& s, int) -> float& { return s.output.anisotropySmoothing; })
            .only({"anisotropic"}));
    add(number<float>("output.anisotropyInflation", "", closed(-1, 0),
                      "The inflating step after the smoothing (mu of Taubin 1995): each centre "
                      "moves back by -mu times the offset of its neighbours' mean; 0 is Yu and "
                      "Turk's smoothing alone (docs/surfacing.md).",
                      [](S& s, int) -> float& { return s.output.anisotropyInflation; })
            .only({"anisotropic"}));
    add(number<float>("output.anisotropyMaxStretch", "", atLeast(1),
                      "Largest ratio of an anisotropic kernel's longest to its shortest axis.",
                      [](S& s, int) -> float& { return s.output.anisotropyMaxStretch; })
            .only({"anisotropic"}));
    return t;
}

} // namespace

bool Range::contains(double v) const {
    if (loOpen ? !(v > lo) : !(v >= lo))
        return false;
    if (hiOpen ? !(v < hi) : !(v <= hi))
        return false;
    return true;
}

std::string Range::text() const {
    const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
    if (!hasLo && !hasHi)
        return "any";
    if (!hasHi)
        return (loOpen ? "> " : ">= ") + formatNumber(lo);
    if (!hasLo)
        return (hiOpen ? "< " : "<= ") + formatNumber(hi);
    return std::string(loOpen ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
           (hiOpen ? ")" : "]");
}

std::string Param::key() const {
    const auto dot = path.rfind('.');
    return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string Param::parent() const {
    const auto dot = path.rfind('.');
    return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

bool Param::appliesTo(const std::string& variant) const {
    if (variants.empty())
        return true;
    for (const std::string& v : variants)
        if (v == variant)
            return true;
    return false;
}

const std::vector<Param>& params() {
    static const std::vector<Param> table = buildTable();
    return table;
}

std::vector<const Param*> children(const std::string& objectPath) {
    std::vector<const Param*> out;
    for (const Param& p : params())
        if (p.parent() == objectPath)
            out.push_back(&p);
    return out;
}

const std::vector<std::string>& sceneChecks() {
    static const std::vector<std::string> checks = {
        "`particles` holds exactly one of `spacing` and `radius`.",
        "Every box (`container`, a box-shaped fluid block or obstacle, a force `region`) has "
        "`max` greater than `min` on every axis.",
        "The particle spacing is at most the container's size on every axis, and the container "
        "spans at most 1000000 spacings along each axis.",
        "Every fluid block and every obstacle lies inside the container (touching a wall is "
        "fine); a moving obstacle where its motion has it at t = 0.",
        "A moving obstacle's motion is well formed: key times increase, `translations` and "
        "`rotations` hold one entry per time, no rotation axis, `rotation` axis or "
        "`oscillation` direction is zero where it matters; and at every frame time (and every "
        "key time within the run) the obstacle's bounds stay within the container grown by its "
        "wall layers and one spacing.",
        "Every force has `start` < `end`, and every vortex a non-zero `axis`.",
        "With `pressure.solver` `dfsph`, `fluid.densityEquation` is not `continuity` (the "
        "weakly compressible solver's; `artificialViscosity`, `taitGamma`, `negativePressure` "
        "and `negativePressureScale` are accepted with a warning: they have no effect), and "
        "`pressure.minIterations` is at most `pressure.maxIterations`.",
        "The scene has at least one fluid block or source.",
        "Every source has exactly one of `speed` and `flowRate`, `start` < `end`, a non-zero "
        "`direction` (and a rectangle a `widthDirection` not along it), every point of its "
        "nozzle lattice inside the container, and an emission speed below fluid.speedOfSound "
        "(more than a tenth of it is a warning: density errors grow past about 1%).",
        "Every sink has `start` < `end` and overlaps the container.",
        "The memory estimate (200 bytes per fluid and boundary particle, from the sampler's "
        "upper bounds and what the sources emit over the run, plus 8 bytes per voxel of the density grid, about (spacing / voxelSize)^3 "
        "per fluid particle) is below the machine's physical memory.",
        "Every fluid block holds at least one particle of the lattice outside the obstacles "
        "(blocks overlapping each other share their particles).",
    };
    return checks;
}

const std::string& exampleScene() {
    static const std::string example = R"({
  "name": "dam_break_example",
  "description": "A water column collapsing against a sphere, with a gust of wind.",
  "particles": {"spacing": 0.02},
  "kernel": {"supportFactor": 2.0},
  "gravity": [0, -9.81, 0],
  "container": {"min": [0, 0, 0], "max": [1.6, 1.0, 0.6]},
  "fluid": {
    "restDensity": 1000,
    "viscosity": 0.005,
    "surfaceTension": {"model": "akinci2013", "coefficient": 1.0}
  },
  "fluidBlocks": [
    {"shape": "box", "min": [0, 0, 0], "max": [0.4, 0.8, 0.6]}
  ],
  "obstacles": [
    {"shape": "sphere", "center": [1.0, 0.15, 0.3], "radius": 0.15}
  ],
  "forces": [
    {"type": "uniform", "acceleration": [2, 0, 0], "start": 0.5, "end": 1.0,
     "region": {"min": [0.8, 0, 0], "max": [1.6, 1.0, 0.6]}}
  ],
  "time": {"fps": 60, "frames": 120},
  "output": {"voxelSize": 0}
}
)";
    return example;
}

std::string formatNumber(double v, bool asFloat) {
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    if (std::isnan(v))
        return "nan";
    char buf[40];
    if (v == std::floor(v) && std::fabs(v) < 1e16) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
        return buf;
    }
    for (int prec = 1; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        const double back = std::strtod(buf, nullptr);
        if (asFloat ? static_cast<float>(back) == static_cast<float>(v) : back == v)
            break;
    }
    return buf;
}

} // namespace scene

namespace {

using scene::Json;
using scene::Param;
using scene::ParamType;

std::string variantOf(const Param& disc, const Scene& s, int index) {
    const Json v = disc.get(s, index);
    return v.is_string() ? v.get<std::string>() : std::string();
}

Json writeObject(const std::string& path, const Scene& s, int index) {
    Json out = Json::object();
    const std::vector<const Param*> kids = scene::children(path);
    std::string variant;
    for (const Param* k : kids)
        if (k->discriminator)
            variant = variantOf(*k, s, index);
    for (const Param* k : kids) {
        if (!k->appliesTo(variant))
            continue;
        if (k->type == ParamType::Object) {
            if (k->present && !k->present(s, index))
                continue;
            out[k->key()] = writeObject(k->path, s, index);
        } else if (k->type == ParamType::Array) {
            Json arr = Json::array();
            const std::size_t n = k->get(s, -1).get<std::size_t>();
            for (std::size_t i = 0; i < n; ++i)
                arr.push_back(writeObject(k->path + "[]", s, static_cast<int>(i)));
            out[k->key()] = arr;
        } else if (k->get) {
            Json v = k->get(s, index);
            if (!v.is_null())
                out[k->key()] = v;
        }
    }
    return out;
}

std::string cell(std::string s) {
    std::string out;
    for (char c : s)
        out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
}

std::string typeText(const Param& p) {
    switch (p.type) {
    case ParamType::Object:
        return "object";
    case ParamType::Array:
        return "array of objects";
    case ParamType::Number:
        return "number";
    case ParamType::Integer:
        return "integer";
    case ParamType::String:
        return "string";
    case ParamType::Enum:
        return "name";
    case ParamType::Vec3:
        return "[x, y, z]";
    case ParamType::NumberOrVec3:
        return "number or [x, y, z]";
    case ParamType::NumberList:
        return "array of numbers";
    case ParamType::Vec3List:
        return "array of [x, y, z]";
    case ParamType::RotationList:
        return "array of [x, y, z, degrees]";
    case ParamType::EnumList:
        return "array of names";
    }
    return "";
}

std::string valueText(const Json& v) {
    if (v.is_number())
        return "`" + scene::formatNumber(v.get<double>(), true) + "`";
    if (v.is_array()) {
        std::string out;
        for (const Json& e : v)
            out += (out.empty() ? "" : ", ") + scene::formatNumber(e.get<double>(), true);
        return "`[" + out + "]`";
    }
    return "`" + v.dump() + "`";
}

std::string defaultText(const Param& p, const Scene& docScene) {
    if (p.required)
        return "**required**";
    if (!p.defaultText.empty())
        return p.defaultText;
    if (p.type == ParamType::Object || p.type == ParamType::Array || !p.get)
        return "-";
    const Json v = p.get(docScene, 0);
    return v.is_null() ? "-" : valueText(v);
}

std::string rangeText(const Param& p) {
    if (p.type == ParamType::Enum || p.type == ParamType::EnumList) {
        std::string out;
        for (const std::string& c : p.choices)
            out += (out.empty() ? "`\"" : ", `\"") + c + "\"`";
        return out;
    }
    if (p.type == ParamType::Number || p.type == ParamType::Integer || p.type == ParamType::Vec3 ||
        p.type == ParamType::NumberOrVec3 || p.type == ParamType::NumberList ||
        p.type == ParamType::RotationList) {
        const std::string r = p.range.text();
        return r == "any" ? "" : r;
    }
    return "";
}

std::string section(const Param& p) {
    const std::string top = p.path.substr(0, p.path.find_first_of(".["));
    return p.type == ParamType::Object || p.type == ParamType::Array || top != p.path ? top : "";
}

} // namespace

std::string sceneToJsonText(const Scene& scene) {
    return writeObject("", scene, -1).dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string sceneFormatMarkdown() {
    Scene docScene;
    docScene.fluidBlocks.resize(1);
    docScene.obstacles.resize(1);
    docScene.forces.resize(1);
    docScene.sources.resize(1);
    docScene.sinks.resize(1);

    std::ostringstream md;
    md << "# Scene format\n\n"
       << "<!-- Generated by sph::sceneFormatMarkdown() from the parameter table in\n"
          "     solver/SceneParams.cc, which also drives the reader: do not edit by hand.\n"
          "     Regenerate: sph_sim --print-scene-format > docs/scene-format.md\n"
          "     (or SPH_UPDATE_SCENE_DOC=1 test_scene_reader --gtest_filter=SceneFormatDoc.*) "
          "-->\n\n"
       << "A scene is one JSON object in a file; `sph_sim scene.json` runs it. `//` and `/* */`\n"
          "comments are allowed. Keys are lowerCamel; every key is optional unless marked\n"
          "**required**, and an unknown or repeated key anywhere is an error (for an unknown\n"
          "one the nearest known key is suggested). Units are SI: metres, seconds, kilograms.\n"
          "Shape, type and model names are strings. Every number must be finite and at most\n"
          "1e9 in magnitude; a vector `[x, y, z]` holds exactly three numbers, each in the\n"
          "stated range.\n\n"
          "The whole scene is checked before anything runs. A problem is reported as\n"
          "`file: /json/pointer: what is wrong` (a JSON syntax error as\n"
          "`file: line L, column C: not valid JSON: ...`), the program exits non-zero and writes\n"
          "nothing.\n\n"
          "In the tables, `fluidBlocks[].min` is the key `min` of each element of the array\n"
          "`fluidBlocks`. A key marked *(shape `box`)* applies only to elements of that shape\n"
          "(likewise `type` for forces and `model` for surface tension); giving it for another\n"
          "one is an error. Ranges: `[a, b]` includes both ends, `(a, b]` excludes a.\n";

    std::string current = "\x01";
    for (const Param& p : scene::params()) {
        const std::string sec = section(p);
        if (sec != current) {
            current = sec;
            md << "\n## " << (sec.empty() ? std::string("Top level") : "`" + sec + "`") << "\n\n"
               << "| Key | Type | Default | Range | Unit | Meaning |\n"
               << "|---|---|---|---|---|---|\n";
        }
        std::string meaning = p.meaning;
        if (!p.variants.empty()) {
            std::string disc;
            for (const Param* k : scene::children(p.parent()))
                if (k->discriminator)
                    disc = k->key();
            std::string names;
            for (const std::string& v : p.variants)
                names += (names.empty() ? "`" : ", `") + v + "`";
            meaning = "*(" + disc + " " + names + ")* " + meaning;
        }
        md << "| `" << p.path << "` | " << cell(typeText(p)) << " | "
           << cell(defaultText(p, docScene)) << " | " << cell(rangeText(p)) << " | " << cell(p.unit)
           << " | " << cell(meaning) << " |\n";
    }

    md << "\n## Checks on the whole scene\n\n"
          "After every key is valid, these are checked in this order:\n\n";
    int n = 0;
    for (const std::string& c : scene::sceneChecks())
        md << ++n << ". " << c << "\n";

    md << "\n## Overrides: `--set key.path=value`\n\n"
          "`sph_sim scene.json --set fluid.viscosity=0.005 --set time.frames=10` changes values\n"
          "without editing the file. The path is the dotted key path, with array elements by\n"
          "index (`fluidBlocks.0.min=[0,0,0]`, `gravity.1=-5`; the index one past the end appends\n"
          "an element). The value is read as JSON, or as a string if it is not JSON\n"
          "(`fluid.surfaceTension.model=akinci2013`); it replaces what the file has at that\n"
          "path (`fluid={...}` replaces the whole object). Objects on the path are created when\n"
          "missing. Setting `particles.spacing` removes `particles.radius` and vice versa, and\n"
          "setting a `shape`, `type` or `model` removes the keys that do not apply to the new "
          "one.\n"
          "Overrides are applied in order, then the scene is checked like a file; an error in an\n"
          "overridden value is reported as `--set key.path=value: /json/pointer: what is wrong`.\n";

    md << "\n## Example\n\n```json\n" << scene::exampleScene() << "```\n";
    return md.str();
}

} // namespace sph
