// Restart states (solver/Checkpoint.h, Simulation::state/restore): a restored simulation
// continues bit-identically, the file round-trips exactly, and every kind of damage is
// reported naming the file.

#include "solver/Checkpoint.h"
#include "solver/Simulation.h"

#include "Files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

using namespace sph;
namespace fs = std::filesystem;

namespace {

Scene smallScene() {
    Scene s;
    s.name = "small";
    s.particleSpacing = 0.02f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 0.2f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.16f, 0.24f, 0.16f)};
    s.fluidBlocks.push_back(b);
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 0.5f;
    return s;
}

void writeBytes(const fs::path& p, const std::string& b) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
}

bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

std::string errorOf(const fs::path& p) {
    try {
        readCheckpoint(p.string());
    } catch (const CheckpointError& e) {
        return e.what();
    }
    return "";
}

} // namespace

namespace {
/// smallScene() with the continuity density, whose carried density the state must hold.
Scene continuityScene() {
    Scene s = smallScene();
    s.fluid.densityEquation = DensityEquation::Continuity;
    return s;
}
} // namespace

class CheckpointContinues : public ::testing::TestWithParam<bool> {};

TEST_P(CheckpointContinues, RestoredSimulationContinuesBitIdentically) {
    const Scene scene = GetParam() ? continuityScene() : smallScene();
    Simulation straight(scene);
    for (int f = 0; f < 6; ++f) straight.advanceFrame();

    Simulation first(scene);
    for (int f = 0; f < 3; ++f) first.advanceFrame();
    const fs::path dir = sph::test::scratchDir("continue");
    const std::string path = (dir / "s.state").string();
    writeCheckpoint(path, Checkpoint{first.state(), checkpointSceneJson(first.scene()), "test"});

    const Checkpoint stored = readCheckpoint(path);
    // The continuity density is the one carried field; the summation has none.
    ASSERT_EQ(stored.state.fields.size(), GetParam() ? 1u : 0u);
    if (GetParam()) {
        EXPECT_EQ(stored.state.fields[0].name, "wcsph.density");
    }
    Simulation resumed(scene);
    resumed.restore(stored.state);
    EXPECT_EQ(resumed.frame(), 3);
    EXPECT_EQ(resumed.time(), first.time());
    // The recomputed densities are those the first run ended its frame with.
    ASSERT_EQ(resumed.fluid().rho, first.fluid().rho);
    for (int f = 0; f < 3; ++f) resumed.advanceFrame();
    EXPECT_EQ(resumed.time(), straight.time());
    EXPECT_EQ(resumed.fluid().id, straight.fluid().id);
    EXPECT_TRUE(sameBits(resumed.fluid().x, straight.fluid().x));
    EXPECT_TRUE(sameBits(resumed.fluid().v, straight.fluid().v));
    EXPECT_EQ(resumed.fluid().rho, straight.fluid().rho);
    fs::remove_all(dir);
    if (!GetParam()) return;
    // Without its field, or restored into the summation scene, the state is refused.
    SimulationState bare = stored.state;
    bare.fields.clear();
    EXPECT_THROW(Simulation(scene).restore(bare), std::invalid_argument);
    EXPECT_THROW(Simulation(smallScene()).restore(stored.state), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Density, CheckpointContinues, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                             return i.param ? "Continuity" : "Summation";
                         });

// DFSPH carries its warm starts ("dfsph.pressure", "dfsph.divergence"): a restored run
// continues bit-identically, and a state without them is refused.
TEST(Checkpoint, DfsphRestoredSimulationContinuesBitIdentically) {
    for (DensityCorrection form : {DensityCorrection::Velocity, DensityCorrection::Position}) {
        SCOPED_TRACE(form == DensityCorrection::Position ? "position correction" : "velocity");
        Scene scene = smallScene();
        scene.pressure.solver = PressureSolverKind::Dfsph;
        scene.pressure.densityCorrection = form;
        scene.kernelType = KernelType::CubicSpline;
        Simulation straight(scene);
        for (int f = 0; f < 6; ++f)
            straight.advanceFrame();
        Simulation first(scene);
        for (int f = 0; f < 3; ++f)
            first.advanceFrame();
        const fs::path dir = sph::test::scratchDir("dfsph");
        const std::string path = (dir / "s.state").string();
        writeCheckpoint(path,
                        Checkpoint{first.state(), checkpointSceneJson(first.scene()), "test"});
        const Checkpoint stored = readCheckpoint(path);
        ASSERT_EQ(stored.state.fields.size(), 2u);
        EXPECT_EQ(stored.state.fields[0].name, "dfsph.pressure");
        EXPECT_EQ(stored.state.fields[1].name, "dfsph.divergence");
        Simulation resumed(scene);
        resumed.restore(stored.state);
        ASSERT_EQ(resumed.fluid().rho, first.fluid().rho);
        ASSERT_EQ(resumed.fluid().p, first.fluid().p);
        for (int f = 0; f < 3; ++f)
            resumed.advanceFrame();
        EXPECT_EQ(resumed.time(), straight.time());
        EXPECT_TRUE(sameBits(resumed.fluid().x, straight.fluid().x));
        EXPECT_TRUE(sameBits(resumed.fluid().v, straight.fluid().v));
        fs::remove_all(dir);
        SimulationState bare = stored.state;
        bare.fields.clear();
        EXPECT_THROW(Simulation(scene).restore(bare), std::invalid_argument);
    }
}

TEST(Checkpoint, FileRoundTripsExactly) {
    Simulation sim(smallScene());
    sim.advanceFrame();
    const fs::path dir = sph::test::scratchDir("roundtrip");
    const std::string path = (dir / "s.state").string();
    const Checkpoint c{sim.state(), checkpointSceneJson(sim.scene()), "1.2.3"};
    writeCheckpoint(path, c);
    const Checkpoint back = readCheckpoint(path);
    EXPECT_EQ(back.version, "1.2.3");
    EXPECT_EQ(back.sceneJson, c.sceneJson);
    EXPECT_EQ(back.state.frame, 1);
    EXPECT_EQ(back.state.time, sim.time());
    EXPECT_TRUE(sameBits(back.state.x, c.state.x));
    EXPECT_TRUE(sameBits(back.state.v, c.state.v));
    EXPECT_EQ(back.state.id, c.state.id);
    EXPECT_EQ(back.state.nextId, c.state.nextId);
    EXPECT_TRUE(back.state.fields.empty());
    // Size: 56-byte header, strings, 28 bytes a particle, no carried fields, 8-byte checksum.
    EXPECT_EQ(fs::file_size(path), 56 + 5 + c.sceneJson.size() + 28 * c.state.x.size() + 4 + 8);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename(), "s.state"); // no temporary left
    fs::remove_all(dir);
}

TEST(Checkpoint, DamageIsReportedNamingTheFile) {
    Simulation sim(smallScene());
    const fs::path dir = sph::test::scratchDir("damage");
    const fs::path good = dir / "good.state";
    writeCheckpoint(good.string(), Checkpoint{sim.state(), checkpointSceneJson(sim.scene()), "v"});
    const std::string bytes = sph::test::slurp(good);
    const fs::path bad = dir / "bad.state";
    auto expectError = [&](const std::string& content, const std::string& message) {
        writeBytes(bad, content);
        const std::string what = errorOf(bad);
        EXPECT_EQ(what.rfind(bad.string() + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(message), std::string::npos) << what;
    };
    expectError("", "too short");
    expectError(bytes.substr(0, 40), "too short");
    expectError(bytes.substr(0, bytes.size() - 1), "truncated");
    expectError(bytes.substr(0, bytes.size() / 2), "truncated");
    expectError(bytes + "x", "extended");
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x01;
    expectError(flipped, "checksum mismatch");
    std::string magic = bytes;
    magic[0] = 'X';
    expectError(magic, "not a sphvdb restart state");
    std::string version = bytes;
    version[8] = 9;
    expectError(version, "format version 9, this build reads versions 1 to 3");
    std::string count = bytes;
    count[47] = 0x40; // an absurd particle count must not be allocated
    expectError(count, "do not add up");
    std::string zeroed = bytes;
    std::fill(zeroed.begin() + 60, zeroed.begin() + 200, '\0');
    expectError(zeroed, "checksum mismatch");
    EXPECT_NE(errorOf(dir / "missing.state").find("No such file"), std::string::npos);
    EXPECT_NE(errorOf(dir).find("not a regular file"), std::string::npos);
    fs::remove_all(dir);
}

TEST(Checkpoint, WriteFailureLeavesTheOldFileAndNoTemporary) {
    Simulation sim(smallScene());
    const fs::path dir = sph::test::scratchDir("fail");
    const std::string path = (dir / "s.state").string();
    const Checkpoint c{sim.state(), checkpointSceneJson(sim.scene()), "v"};
    writeCheckpoint(path, c);
    const std::string before = sph::test::slurp(path);
    // The temporary name resolves to /dev/full: every write fails with ENOSPC.
    ASSERT_TRUE(fs::exists("/dev/full"));
    fs::create_symlink("/dev/full", path + ".tmp." + std::to_string(::getpid()));
    try {
        writeCheckpoint(path, c);
        ADD_FAILURE() << "writing to a full disk did not fail";
    } catch (const CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": cannot write restart state"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
    }
    EXPECT_EQ(sph::test::slurp(path), before);
    EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(::getpid())));
    fs::remove_all(dir);
}

TEST(Checkpoint, AStateOfAnotherSceneIsRejected) {
    Simulation sim(smallScene());
    SimulationState s = sim.state();
    Scene other = smallScene();
    other.fluidBlocks[0].shape.box.max = Vec3(0.2f, 0.24f, 0.16f);
    Simulation bigger(other);
    EXPECT_THROW(bigger.restore(s), std::invalid_argument);
    s.id[0] = s.id[1];
    EXPECT_THROW(sim.restore(s), std::invalid_argument);
    s = sim.state();
    s.v[3].x() = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(sim.restore(s), std::invalid_argument);
}

TEST(Checkpoint, SceneChangesAreListedByKey) {
    Scene a = smallScene(), b = smallScene();
    b.fluid.viscosity = 0.02f;
    b.gravity = Vec3(0, -1.62f, 0);
    b.time.frames = 500;          // more frames: the same simulation
    b.description = "other words"; // likewise
    const std::string changes =
        describeSceneChanges(checkpointSceneJson(a), checkpointSceneJson(b));
    EXPECT_NE(changes.find("/fluid/viscosity: 0.01 -> 0.02"), std::string::npos) << changes;
    EXPECT_NE(changes.find("-1.62"), std::string::npos) << changes;
    EXPECT_EQ(changes.find("frames"), std::string::npos) << changes;
    EXPECT_EQ(changes.find("description"), std::string::npos) << changes;
    b = smallScene();
    b.time.frames = 7;
    EXPECT_EQ(describeSceneChanges(checkpointSceneJson(a), checkpointSceneJson(b)), "");
}

namespace {
std::uint64_t fnv1a(const std::string& bytes) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}
} // namespace

namespace {
/// @a bytes (a format-3 state without fields) as format @a format (1 or 2) would have them:
/// no field count, the size and checksum made good.
std::string asOlderFormat(std::string bytes, char format) {
    bytes.erase(bytes.size() - 12, 4);
    bytes[8] = format;
    if (format == 1) std::memset(&bytes[52], 0, 4);
    const std::uint64_t size = bytes.size();
    std::memcpy(&bytes[16], &size, 8);
    const std::uint64_t sum = fnv1a(bytes.substr(0, bytes.size() - 8));
    std::memcpy(&bytes[bytes.size() - 8], &sum, 8);
    return bytes;
}
} // namespace

// The next id is stored (at byte 52 since format 2); a format-1 state, from before sources and
// sinks, still reads, with ids 0 .. N-1 and so the next id N; a format-2 state, from before
// the carried fields, reads with none.
TEST(Checkpoint, NextIdIsStoredAndOlderFormatsStillRead) {
    Simulation sim(smallScene());
    SimulationState st = sim.state();
    st.nextId = static_cast<std::uint32_t>(st.x.size()) + 77;
    const fs::path dir = sph::test::scratchDir("nextid");
    const std::string path = (dir / "s.state").string();
    writeCheckpoint(path, Checkpoint{st, checkpointSceneJson(sim.scene()), "v"});
    const std::string bytes = sph::test::slurp(path);
    ASSERT_EQ(bytes[8], 3);
    std::uint32_t stored;
    std::memcpy(&stored, bytes.data() + 52, 4);
    EXPECT_EQ(stored, st.nextId);
    EXPECT_EQ(readCheckpoint(path).state.nextId, st.nextId);

    writeBytes(path, asOlderFormat(bytes, 2));
    const Checkpoint two = readCheckpoint(path);
    EXPECT_EQ(two.state.nextId, st.nextId);
    EXPECT_TRUE(sameBits(two.state.x, st.x));
    EXPECT_TRUE(two.state.fields.empty());

    writeBytes(path, asOlderFormat(bytes, 1));
    const Checkpoint old = readCheckpoint(path);
    EXPECT_EQ(old.state.nextId, st.x.size());
    Simulation resumed(smallScene());
    resumed.restore(old.state);
    EXPECT_EQ(resumed.state().nextId, st.x.size());
    fs::remove_all(dir);
}

// A state written before sources, sinks and surface boundaries existed has a scene text
// without those keys; the same scene read now has them at their defaults: no change.
TEST(Checkpoint, KeysAddedSinceAreNotChanges) {
    Scene s = smallScene();
    Shape ball;
    ball.kind = Shape::Kind::Sphere;
    ball.center = Vec3(0.3f, 0.1f, 0.1f);
    ball.radius = 0.04f;
    s.obstacles.push_back(ball);
    const std::string now = checkpointSceneJson(s);
    nlohmann::json old = nlohmann::json::parse(now);
    ASSERT_TRUE(old.contains("sources"));
    old.erase("sources");
    old.erase("sinks");
    old["obstacles"][0].erase("boundary");
    ASSERT_EQ(old["kernel"]["type"], "mueller2003");
    old["kernel"].erase("type");
    ASSERT_EQ(old["fluid"]["densityEquation"], "summation");
    old["fluid"].erase("densityEquation");
    EXPECT_EQ(describeSceneChanges(old.dump(1), now), "");
    // A real change in one of them is still one.
    s.obstacles[0].sampling = Shape::Sampling::Surface;
    EXPECT_NE(describeSceneChanges(old.dump(1), checkpointSceneJson(s)).find("/obstacles/0/boundary"),
              std::string::npos);
}

// Carried fields (ParticleFields.h) go to the file by name and come back bit for bit; a state
// whose fields the scene's models do not use, or that lacks theirs, is refused on restore.
TEST(Checkpoint, CarriedFieldsRoundTripByName) {
    Simulation sim(smallScene());
    SimulationState st = sim.state();
    const std::size_t n = st.x.size();
    NamedField a{"test.a", std::vector<float>(n)}, b{"test.b", std::vector<float>(n)};
    for (std::size_t i = 0; i < n; ++i) {
        a.values[i] = 0.5f * float(i) - 3.0f;
        b.values[i] = std::ldexp(1.0f, int(i % 40) - 20);
    }
    st.fields = {a, b};
    const fs::path dir = sph::test::scratchDir("fields");
    const std::string path = (dir / "s.state").string();
    const Checkpoint c{st, checkpointSceneJson(sim.scene()), "v"};
    writeCheckpoint(path, c);
    const Checkpoint back = readCheckpoint(path);
    ASSERT_EQ(back.state.fields.size(), 2u);
    EXPECT_EQ(back.state.fields[0], a);
    EXPECT_EQ(back.state.fields[1], b);
    EXPECT_EQ(fs::file_size(path), 56 + 1 + c.sceneJson.size() + 28 * n + 4 +
                                       2 * (4 + 6 + 4 * n) + 8);
    // The seed's solver carries no fields: these are not its.
    try {
        sim.restore(back.state);
        ADD_FAILURE() << "a state with unknown fields was restored";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("'test.a'"), std::string::npos) << e.what();
    }
    // A field of the wrong length cannot be written; a damaged field length is found.
    SimulationState bad = st;
    bad.fields[1].values.pop_back();
    EXPECT_THROW(writeCheckpoint(path, Checkpoint{bad, c.sceneJson, "v"}), CheckpointError);
    std::string bytes = sph::test::slurp(path);
    const std::size_t lengthAt = 56 + 1 + c.sceneJson.size() + 28 * n + 4;
    bytes[lengthAt] = 100; // the first name's length, with the checksum made good
    const std::uint64_t sum = fnv1a(bytes.substr(0, bytes.size() - 8));
    std::memcpy(&bytes[bytes.size() - 8], &sum, 8);
    writeBytes(path, bytes);
    EXPECT_NE(errorOf(path).find("corrupt restart state"), std::string::npos) << errorOf(path);
    fs::remove_all(dir);
}
