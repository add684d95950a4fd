// Tests of the JSON scene reader: exact values, defaults, every kind of error (table-driven
// over tests/data/scenes/bad/*.json with sibling .expected files), --set overrides, and the
// generated docs/scene-format.md being in sync with the parameter table.

#include "solver/SceneParams.h"
#include "solver/SceneReader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sph;

namespace {

const std::string kData = SPH_TEST_DATA;
const std::string kScenes = kData + "/scenes";

const std::string kMinimal = R"({
  "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
  "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}]
})";

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// what() of the SceneError thrown by reading @a text as "test.json", or "" if none.
std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        readSceneText(text, "test.json", overrides);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

std::string errorOfFile(const std::string& path, const std::vector<std::string>& overrides = {}) {
    try {
        readScene(path, overrides);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

void expectVec(const Vec3& v, float x, float y, float z) {
    EXPECT_EQ(v[0], x);
    EXPECT_EQ(v[1], y);
    EXPECT_EQ(v[2], z);
}

} // namespace

TEST(SceneReader, FullSceneHasExactValues) {
    const std::string path = kScenes + "/good/full.json";
    const Scene s = readScene(path);
    EXPECT_EQ(s.name, "full_scene");
    EXPECT_EQ(s.sourcePath, path);
    EXPECT_EQ(s.description, "Every key set to a value that is not its default.");
    EXPECT_EQ(s.particleSpacing, 0.025f);
    EXPECT_EQ(s.kernelRadiusFactor, 2.5f);
    expectVec(s.gravity, 0.5f, -9.5f, 0.25f);
    expectVec(s.container.min, -1, 0, -0.5f);
    expectVec(s.container.max, 2, 1.5f, 0.5f);

    EXPECT_EQ(s.fluid.restDensity, 998.5f);
    EXPECT_EQ(s.fluid.viscosity, 0.005f);
    EXPECT_EQ(s.fluid.viscosityModel, ViscosityModel::Mueller2003);
    EXPECT_EQ(s.fluid.speedOfSound, 40.0f);
    EXPECT_EQ(s.fluid.taitGamma, 6.5f);
    EXPECT_EQ(s.fluid.negativePressure, NegativePressure::Scale);
    EXPECT_EQ(s.fluid.negativePressureScale, 0.25f);
    EXPECT_EQ(s.fluid.surfaceTensionModel, SurfaceTensionModel::Akinci2013);
    EXPECT_EQ(s.fluid.surfaceTension, 1.5f);
    EXPECT_EQ(s.fluid.adhesion, 0.75f);
    EXPECT_EQ(s.fluid.boundaryViscosity, 0.002f);

    ASSERT_EQ(s.fluidBlocks.size(), 2u);
    EXPECT_EQ(s.fluidBlocks[0].shape.kind, Shape::Kind::Box);
    expectVec(s.fluidBlocks[0].shape.box.min, -1, 0, -0.5f);
    expectVec(s.fluidBlocks[0].shape.box.max, 0, 1, 0.5f);
    expectVec(s.fluidBlocks[0].velocity, 1, 0, -0.5f);
    EXPECT_EQ(s.fluidBlocks[1].shape.kind, Shape::Kind::Sphere);
    expectVec(s.fluidBlocks[1].shape.center, 1, 0.75f, 0);
    EXPECT_EQ(s.fluidBlocks[1].shape.radius, 0.25f);
    expectVec(s.fluidBlocks[1].velocity, 0, 0, 0);

    ASSERT_EQ(s.obstacles.size(), 2u);
    EXPECT_EQ(s.obstacles[0].kind, Shape::Kind::Box);
    expectVec(s.obstacles[0].box.min, 0.5f, 0, -0.25f);
    expectVec(s.obstacles[0].box.max, 0.75f, 0.5f, 0.25f);
    EXPECT_EQ(s.obstacles[1].kind, Shape::Kind::Sphere);
    expectVec(s.obstacles[1].center, 1.5f, 0.2f, 0);
    EXPECT_EQ(s.obstacles[1].radius, 0.2f);

    ASSERT_EQ(s.forces.size(), 3u);
    const ForceField& u = s.forces[0];
    EXPECT_EQ(u.kind, ForceField::Kind::Uniform);
    expectVec(u.acceleration, 3, 0, 0);
    EXPECT_EQ(u.startTime, 0.5f);
    EXPECT_EQ(u.endTime, 1.5f);
    EXPECT_TRUE(u.hasRegion);
    expectVec(u.region.min, 0, 0, -0.5f);
    expectVec(u.region.max, 2, 1.5f, 0.5f);
    const ForceField& p = s.forces[1];
    EXPECT_EQ(p.kind, ForceField::Kind::Point);
    expectVec(p.center, 1, 1, 0);
    EXPECT_EQ(p.strength, -4.0f);
    EXPECT_EQ(p.radius, 0.5f);
    EXPECT_EQ(p.falloff, ForceField::Falloff::Linear);
    EXPECT_EQ(p.startTime, 0.0f);
    EXPECT_EQ(p.endTime, std::numeric_limits<float>::infinity());
    EXPECT_FALSE(p.hasRegion);
    const ForceField& v = s.forces[2];
    EXPECT_EQ(v.kind, ForceField::Kind::Vortex);
    expectVec(v.center, 0.5f, 0, 0);
    expectVec(v.axis, 0, 1, 0); // [0, 2, 0] normalised
    EXPECT_EQ(v.strength, 2.5f);
    EXPECT_EQ(v.radius, 1.0f);
    EXPECT_EQ(v.falloff, ForceField::Falloff::InverseSquare);
    EXPECT_EQ(v.startTime, 1.0f);

    EXPECT_EQ(s.time.fps, 30.0);
    EXPECT_EQ(s.time.frames, 45);
    EXPECT_EQ(s.time.timeStepScale, 0.5f);
    EXPECT_EQ(s.time.maxTimeStep, 0.002f);
    EXPECT_EQ(s.output.voxelSize, 0.01f);
    EXPECT_EQ(s.voxelSize(), 0.01f);
    EXPECT_EQ(s.supportRadius(), 2.5f * 0.025f);
}

TEST(SceneReader, DefaultsApplied) {
    const std::string path = kScenes + "/good/minimal.json";
    const Scene s = readScene(path);
    const Scene d;
    EXPECT_EQ(s.name, "minimal"); // the file's stem
    EXPECT_EQ(s.sourcePath, path);
    EXPECT_EQ(s.description, "");
    EXPECT_EQ(s.particleSpacing, 0.02f);
    EXPECT_EQ(s.kernelRadiusFactor, 2.0f);
    expectVec(s.gravity, 0, -9.81f, 0);
    EXPECT_EQ(s.fluid.restDensity, d.fluid.restDensity);
    EXPECT_EQ(s.fluid.viscosity, d.fluid.viscosity);
    EXPECT_EQ(s.fluid.speedOfSound, d.fluid.speedOfSound);
    EXPECT_EQ(s.fluid.taitGamma, d.fluid.taitGamma);
    EXPECT_EQ(s.fluid.negativePressure, NegativePressure::Clamp);
    EXPECT_EQ(s.fluid.negativePressureScale, 0.0f);
    EXPECT_EQ(s.fluid.surfaceTensionModel, SurfaceTensionModel::None);
    EXPECT_EQ(s.fluid.surfaceTension, 0.0f);
    EXPECT_EQ(s.fluid.adhesion, 0.0f);
    EXPECT_EQ(s.fluid.boundaryViscosity, 0.0f);
    ASSERT_EQ(s.fluidBlocks.size(), 1u);
    expectVec(s.fluidBlocks[0].velocity, 0, 0, 0);
    EXPECT_TRUE(s.obstacles.empty());
    EXPECT_TRUE(s.forces.empty());
    EXPECT_EQ(s.time.fps, 60.0);
    EXPECT_EQ(s.time.frames, 120);
    EXPECT_EQ(s.time.timeStepScale, 1.0f);
    EXPECT_EQ(s.time.maxTimeStep, 1.0f / 240.0f);
    EXPECT_EQ(s.output.voxelSize, 0.0f);
    EXPECT_EQ(s.voxelSize(), 0.01f);
}

TEST(SceneReader, ForceDefaults) {
    const Scene s = readSceneText(R"({
      "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}],
      "forces": [{"type": "vortex", "center": [0.5, 0, 0.5], "strength": 3}]})",
                                  "dir/forces.json");
    EXPECT_EQ(s.name, "forces");
    ASSERT_EQ(s.forces.size(), 1u);
    const ForceField& f = s.forces[0];
    expectVec(f.axis, 0, 1, 0);
    EXPECT_EQ(f.radius, std::numeric_limits<float>::infinity());
    EXPECT_EQ(f.falloff, ForceField::Falloff::None);
    EXPECT_EQ(f.startTime, 0.0f);
    EXPECT_EQ(f.endTime, std::numeric_limits<float>::infinity());
    EXPECT_FALSE(f.hasRegion);
}

TEST(SceneReader, RadiusInsteadOfSpacing) {
    const Scene s = readScene(kScenes + "/good/radius.json"); // also has comments
    EXPECT_EQ(s.particleSpacing, 0.025f);
    EXPECT_EQ(s.fluidBlocks[0].shape.kind, Shape::Kind::Sphere);
    EXPECT_EQ(s.fluidBlocks[0].shape.radius, 0.25f);
}

TEST(SceneReader, NumbersWrittenAsIntegersOrFloats) {
    const Scene s =
        readSceneText(kMinimal, "t.json", {"time.frames=1.0e2", "fluid.restDensity=1000"});
    EXPECT_EQ(s.time.frames, 100);
    EXPECT_EQ(s.fluid.restDensity, 1000.0f);
}

// Every file in tests/data/scenes/bad/ must fail with the message in its sibling .expected
// file: the exact what(), with {file} standing for the scene's path, or "contains: TEXT" for
// messages that depend on the machine.
TEST(SceneReader, BadScenesGiveTheirExpectedMessage) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(kScenes + "/bad"))
        if (entry.path().extension() == ".json")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 25u);
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        const std::string actual = errorOfFile(file.string());
        fs::path expectedPath = file;
        expectedPath.replace_extension(".expected");
        if (!fs::exists(expectedPath)) {
            ADD_FAILURE() << "no " << expectedPath << "; message: " << actual;
            continue;
        }
        std::string expected = readFile(expectedPath.string());
        while (!expected.empty() && expected.back() == '\n')
            expected.pop_back();
        const std::string contains = "contains: ";
        if (expected.rfind(contains, 0) == 0) {
            // Every line "contains: text" is a part the message must hold.
            EXPECT_NE(actual.find(file.string() + ": "), std::string::npos) << actual;
            std::istringstream lines(expected);
            for (std::string line; std::getline(lines, line);) {
                ASSERT_EQ(line.rfind(contains, 0), 0u) << "every line must start with contains:";
                EXPECT_NE(actual.find(line.substr(contains.size())), std::string::npos) << actual;
            }
        } else {
            const auto at = expected.find("{file}");
            ASSERT_NE(at, std::string::npos) << "expected text must start with {file}";
            expected.replace(at, 6, file.string());
            EXPECT_EQ(actual, expected);
        }
    }
}

TEST(SceneReader, ErrorParts) {
    try {
        readSceneText(R"({"fluid": {"viscosity": -1}})", "a/b.json");
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.file(), "a/b.json");
        EXPECT_EQ(e.pointer(), "/fluid/viscosity");
        EXPECT_EQ(e.message(), "must be >= 0, got -1");
        EXPECT_STREQ(e.what(), "a/b.json: /fluid/viscosity: must be >= 0, got -1");
    }
}

TEST(SceneReader, FileErrors) {
    EXPECT_EQ(errorOfFile("/nonexistent/dir/scene.json"),
              "/nonexistent/dir/scene.json: cannot open: No such file or directory");
    EXPECT_EQ(errorOfFile(kScenes), kScenes + ": is a directory, not a scene file");
}

TEST(SceneReader, SyntaxErrorGivesLineAndColumn) {
    EXPECT_EQ(errorOf("{\n  \"a\": 1,\n  \"b\": }"),
              "test.json: line 3, column 8: not valid JSON: syntax error while parsing value - "
              "unexpected '}'; expected '[', '{', or a literal");
}

TEST(SceneReader, KeysWithSlashesAreEscapedInPointers) {
    EXPECT_EQ(errorOf(R"({"fluid": {"a/b~c": 1}})"),
              "test.json: /fluid/a~1b~0c: unknown key \"a/b~c\" (valid keys: \"restDensity\", "
              "\"viscosity\", \"viscosityModel\", \"speedOfSound\", \"taitGamma\", "
              "\"negativePressure\", \"initialPressure\", \"negativePressureScale\", \"surfaceTension\", "
              "\"adhesion\", \"boundaryViscosity\", \"artificialViscosity\", "
              "\"densityEquation\", \"densityDiffusion\")");
}

TEST(SceneReader, OverrideNumberStringArrayNested) {
    const Scene s = readSceneText(
        kMinimal, "t.json",
        {"fluid.viscosity=0.005", "time.frames=10", "fluid.surfaceTension.model=akinci2013",
         "fluid.surfaceTension.coefficient=2", "fluidBlocks.0.min=[0.1,0,0]", "gravity.1=-5",
         "name=sweep_3", "fluid.negativePressure=allow"});
    EXPECT_EQ(s.fluid.viscosity, 0.005f);
    EXPECT_EQ(s.time.frames, 10);
    EXPECT_EQ(s.fluid.surfaceTensionModel, SurfaceTensionModel::Akinci2013);
    EXPECT_EQ(s.fluid.surfaceTension, 2.0f);
    expectVec(s.fluidBlocks[0].shape.box.min, 0.1f, 0, 0);
    expectVec(s.gravity, 0, -5, 0);
    EXPECT_EQ(s.name, "sweep_3");
    EXPECT_EQ(s.fluid.negativePressure, NegativePressure::Allow);
}

TEST(SceneReader, OverridesApplyInOrderAndAppend) {
    const Scene s =
        readSceneText(kMinimal, "t.json",
                      {"time.frames=10", "time.frames=20",
                       R"(fluidBlocks.1={"shape":"sphere","center":[0.7,0.7,0.7],"radius":0.1})",
                       "obstacles.0={\"shape\":\"box\",\"min\":[0.8,0,0],\"max\":[1,0.1,0.1]}"});
    EXPECT_EQ(s.time.frames, 20);
    ASSERT_EQ(s.fluidBlocks.size(), 2u);
    EXPECT_EQ(s.fluidBlocks[1].shape.kind, Shape::Kind::Sphere);
    EXPECT_EQ(s.fluidBlocks[1].shape.radius, 0.1f);
    ASSERT_EQ(s.obstacles.size(), 1u);
}

TEST(SceneReader, OverrideReplacesAlternatives) {
    // The file gives spacing; --set particles.radius replaces it.
    const Scene a = readSceneText(R"({"particles": {"spacing": 0.02},
        "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
        "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}]})",
                                  "t.json", {"particles.radius=0.02"});
    EXPECT_EQ(a.particleSpacing, 0.04f);
    // A new shape drops the keys of the old one.
    const Scene b =
        readSceneText(kMinimal, "t.json",
                      {"fluidBlocks.0.shape=sphere", "fluidBlocks.0.center=[0.5,0.5,0.5]",
                       "fluidBlocks.0.radius=0.2"});
    EXPECT_EQ(b.fluidBlocks[0].shape.kind, Shape::Kind::Sphere);
    expectVec(b.fluidBlocks[0].shape.center, 0.5f, 0.5f, 0.5f);
}

TEST(SceneReader, OverrideErrors) {
    EXPECT_EQ(errorOf(kMinimal, {"fluid.viscosty=1"}),
              "--set fluid.viscosty=1: /fluid/viscosty: unknown key \"viscosty\" (did you mean "
              "\"viscosity\"?)");
    EXPECT_EQ(errorOf(kMinimal, {"fluid.viscosity=-1"}),
              "--set fluid.viscosity=-1: /fluid/viscosity: must be >= 0, got -1");
    EXPECT_EQ(errorOf(kMinimal, {"fluid.viscosity=abc"}),
              "--set fluid.viscosity=abc: /fluid/viscosity: expected a number, got a string");
    EXPECT_EQ(errorOf(kMinimal, {"fluid.viscosityModel=xsph"}),
              "--set fluid.viscosityModel=xsph: /fluid/viscosityModel: unknown viscosityModel "
              "\"xsph\"; valid: \"mueller2003\"");
    EXPECT_EQ(errorOf(kMinimal, {"time.frames"}), "--set time.frames: expected key.path=value");
    EXPECT_EQ(errorOf(kMinimal, {"=3"}), "--set =3: expected key.path=value");
    EXPECT_EQ(errorOf(kMinimal, {"time..frames=3"}),
              "--set time..frames=3: /time: empty key in the path");
    EXPECT_EQ(errorOf(kMinimal, {"fluid.viscosity.x=1"}),
              "--set fluid.viscosity.x=1: /fluid/viscosity: is a number, it has no key \"x\"");
    EXPECT_EQ(
        errorOf(kMinimal, {"fluidBlocks.x.min=[0,0,0]"}),
        "--set fluidBlocks.x.min=[0,0,0]: /fluidBlocks/x: expected an array index, got \"x\"");
    EXPECT_EQ(errorOf(kMinimal, {"fluidBlocks.3.min=[0,0,0]"}),
              "--set fluidBlocks.3.min=[0,0,0]: /fluidBlocks/3: index 3 is past the end of the "
              "array (1 elements)");
    EXPECT_EQ(errorOf(kMinimal, {"gravity.3=1"}),
              "--set gravity.3=1: /gravity/3: index 3 is past the end of the array (3 elements)");
    // Objects the override created are blamed on it: surfaceTension needs a coefficient.
    EXPECT_EQ(errorOf(kMinimal, {"fluid.surfaceTension.model=akinci2013"}),
              "--set fluid.surfaceTension.model=akinci2013: /fluid/surfaceTension: missing "
              "required key \"coefficient\"");
    // A valid override does not take the blame for an error elsewhere in the file.
    EXPECT_EQ(errorOf(R"({"container": {"min": [0, 0, 0], "max": [1, 1, 1]},
        "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}],
        "time": {"fps": -1}})",
                      {"time.frames=3"}),
              "test.json: /time/fps: must be > 0, got -1");
    // An override that moves a block out of the container.
    EXPECT_EQ(errorOf(kMinimal, {"fluidBlocks.0.max=[0.5,2,0.5]"}),
              "test.json: /fluidBlocks/0: the fluid block reaches outside the container along y: "
              "it spans [0, 0, 0] to [0.5, 2, 0.5], the container [0, 0, 0] to [1, 1, 1]");
}

// Any value for any key gives a valid scene or a SceneError, never another exception.
TEST(SceneReader, EveryKeyWithOddValuesFailsCleanly) {
    const std::string path = kScenes + "/good/full.json";
    const std::vector<std::string> values = {"null",
                                             "true",
                                             "x",
                                             "-1",
                                             "0",
                                             "0.5",
                                             "1e9",
                                             "-1e9",
                                             "1e-40",
                                             "[]",
                                             "[1,2]",
                                             "[0,0,0]",
                                             "[1e9,1e9,1e9]",
                                             "{}",
                                             "[{}]",
                                             "{\"shape\":\"sphere\"}"};
    int errors = 0, valid = 0;
    for (const scene::Param& p : scene::params()) {
        std::string key = p.path;
        for (std::size_t at; (at = key.find("[]")) != std::string::npos;)
            key.replace(at, 2, ".0");
        for (const std::string& v : values) {
            const std::string set = key + "=" + v;
            try {
                // A coarse spacing keeps the sampling cheap.
                readScene(path, {"particles.spacing=0.1", set});
                ++valid;
            } catch (const SceneError& e) {
                ++errors;
                EXPECT_NE(std::string(e.what()).find(": "), std::string::npos) << set;
            } catch (const std::exception& e) {
                ADD_FAILURE() << set << ": " << e.what();
            }
        }
    }
    EXPECT_GT(errors, 0);
    EXPECT_GT(valid, 0);
}

TEST(SceneReader, HostileInputFailsCleanly) {
    // Deep nesting where a string belongs: refused at the first level, no deep recursion.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    EXPECT_EQ(errorOf(R"({"description": )" + deep + "}"),
              "test.json: /description: expected a string, got an array");
    // Invalid UTF-8 in the file is a syntax error; in a --set key it is shown, not thrown.
    EXPECT_EQ(
        errorOf("{\"name\": \"\xff\"}").rfind("test.json: line 1, column 11: not valid JSON: ", 0),
        0u);
    EXPECT_EQ(errorOf(kMinimal, {"fluid.\xff=1"}),
              "--set fluid.\xff=1: /fluid/\xff: unknown key \"\xef\xbf\xbd\" (valid keys: "
              "\"restDensity\", \"viscosity\", \"viscosityModel\", \"speedOfSound\", "
              "\"taitGamma\", \"negativePressure\", \"initialPressure\", \"negativePressureScale\", "
              "\"surfaceTension\", \"adhesion\", \"boundaryViscosity\", "
              "\"artificialViscosity\", \"densityEquation\", \"densityDiffusion\")");
    const Scene s = readSceneText(kMinimal, "t.json", {"name=\xff"});
    EXPECT_EQ(s.name, "\xff");
    EXPECT_NE(sceneToJsonText(s).find("\"name\": \"\xef\xbf\xbd\""), std::string::npos);
}

TEST(SceneReader, AVortexAxisIsNormalisedOnceSoTheSceneRoundTrips) {
    // Found by fuzz/FuzzScene.cc: normalising [1, 2, 0] again moved it by one ulp.
    const Scene a = readSceneText(R"({
  "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
  "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.5, 0.5, 0.5]}],
  "forces": [{"type": "vortex", "center": [0.5, 0, 0.5], "axis": [1, 2, 0], "strength": 1}]
})", "axis.json");
    EXPECT_NEAR(a.forces.at(0).axis.norm(), 1.0f, 4e-7f);
    const std::string text = sceneToJsonText(a);
    const Scene b = readSceneText(text, "axis.json");
    EXPECT_EQ(b.forces.at(0).axis, a.forces.at(0).axis);
    EXPECT_EQ(sceneToJsonText(b), text);
}

TEST(SceneReader, RoundTripThroughJson) {
    const Scene a = readScene(kScenes + "/good/full.json");
    const std::string text = sceneToJsonText(a);
    const Scene b = readSceneText(text, "full.json");
    EXPECT_EQ(sceneToJsonText(b), text);
    EXPECT_EQ(b.name, "full_scene");
    EXPECT_EQ(b.forces[1].radius, 0.5f);
    EXPECT_EQ(b.forces[2].endTime, std::numeric_limits<float>::infinity());
    EXPECT_TRUE(b.forces[0].hasRegion);
    EXPECT_FALSE(b.forces[1].hasRegion);
    EXPECT_EQ(b.fluid.surfaceTension, 1.5f);
    EXPECT_EQ(b.time.maxTimeStep, 0.002f);
}

TEST(SceneFormatDoc, ExampleInTheDocumentIsValid) {
    const std::string md = sceneFormatMarkdown();
    const std::string open = "```json\n";
    const auto start = md.find(open);
    ASSERT_NE(start, std::string::npos);
    const auto end = md.find("```", start + open.size());
    ASSERT_NE(end, std::string::npos);
    const Scene s =
        readSceneText(md.substr(start + open.size(), end - start - open.size()), "example.json");
    EXPECT_EQ(s.name, "dam_break_example");
    EXPECT_EQ(s.fluid.surfaceTensionModel, SurfaceTensionModel::Akinci2013);
}

TEST(SceneFormatDoc, DocumentsEveryKeyWithDefaults) {
    const std::string md = sceneFormatMarkdown();
    for (const char* row : {
             "| `fluid.viscosity` | number | `0.01` | >= 0 | Pa s |",
             "| `kernel.supportFactor` | number | `2` | [1.5, 4] |",
             "| `gravity` | [x, y, z] | `[0, -9.81, 0]` |",
             "| `time.maxTimeStep` | number | `0.004166667` | (0, 1] | s |",
             "| `time.timeStepScale` | number | `1` | (0, 1] |",
             "| `container` | object | **required** |",
             "| `fluidBlocks[].shape` | name | **required** | `\"box\"`, `\"sphere\"`, `\"cylinder\"`, `\"mesh\"` |",
             "| `fluid.negativePressure` | name | `\"clamp\"` |",
             "| `forces[].radius` | number | unlimited | > 0 | m | *(type `point`, `vortex`)*",
         })
        EXPECT_NE(md.find(row), std::string::npos) << row;
}

TEST(SceneFormatDoc, CommittedDocumentIsInSync) {
    const std::string path = std::string(SPH_SOURCE_DIR) + "/docs/scene-format.md";
    const std::string generated = sceneFormatMarkdown();
    if (const char* update = std::getenv("SPH_UPDATE_SCENE_DOC"); update && *update == '1') {
        const std::string tmp = path + ".tmp";
        std::ofstream(tmp, std::ios::binary) << generated;
        fs::rename(tmp, path);
    }
    EXPECT_TRUE(readFile(path) == generated)
        << path << " is out of date with the parameter table in solver/SceneParams.cc.\n"
        << "Regenerate it: SPH_UPDATE_SCENE_DOC=1 test_scene_reader "
           "--gtest_filter=SceneFormatDoc.CommittedDocumentIsInSync\n"
        << "(or sph_sim --print-scene-format > docs/scene-format.md)";
}

// The scenes shipped in scenes/ are valid, with no warning (their meshes are clean).
TEST(SceneReader, ShippedScenesReadWithoutWarnings) {
    std::size_t n = 0;
    for (const auto& entry : fs::directory_iterator(std::string(SPH_SOURCE_DIR) + "/scenes")) {
        if (entry.path().extension() != ".json")
            continue;
        SCOPED_TRACE(entry.path().string());
        const Scene s = readScene(entry.path().string());
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
        ++n;
    }
    EXPECT_GE(n, 5u);
}
