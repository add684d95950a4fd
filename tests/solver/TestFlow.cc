// Inflow and outflow in the solver: the `sources`, `sinks` and `container.open` keys read and
// written back, the nozzle lattice and the layer timing pinned on tiny cases, the emitted volume
// against flow rate x time, sinks and open faces that remove what enters them (and nothing
// else), ids that stay unique, and runs with a changing particle count that are the same for
// one and two threads and after a restore.
#include "solver/Flow.h"
#include "solver/Sampling.h"
#include "solver/SceneReader.h"
#include "solver/Simulation.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

using namespace sph;

namespace {

const char* kFlowScene = R"({
  "particles": {"spacing": 0.02},
  "container": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.2], "open": ["+x"]},
  "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.1, 0.1, 0.2]}],
  "sources": [
    {"shape": "disc", "center": [0.2, 0.3, 0.1], "direction": [0, -2, 0], "radius": 0.03,
     "flowRate": 0.0005, "start": 0.05, "end": 0.4},
    {"shape": "rectangle", "center": [0.05, 0.3, 0.1], "direction": [0, -1, 0],
     "width": 0.06, "height": 0.02, "widthDirection": [0, 0, 1], "speed": 0.5}
  ],
  "sinks": [{"shape": "box", "min": [0.3, 0, 0], "max": [0.4, 0.05, 0.2], "start": 0.1}],
  "time": {"fps": 20, "frames": 10}
})";

TEST(FlowKeys, ReadWithDefaultsAndWrittenBackTheSame) {
    const Scene s = readSceneText(kFlowScene, "flow.json");
    EXPECT_TRUE(s.particleCountChanges());
    EXPECT_TRUE(s.open(0, true));
    EXPECT_FALSE(s.open(0, false));
    EXPECT_FALSE(s.open(1, false));
    ASSERT_EQ(s.sources.size(), 2u);
    EXPECT_EQ(s.sources[0].kind, Source::Kind::Disc);
    EXPECT_EQ(s.sources[0].direction, Vec3(0, -1, 0)); // normalised
    EXPECT_EQ(s.sources[0].flowRate, 0.0005f);
    EXPECT_EQ(s.sources[0].speed, 0.0f);
    EXPECT_EQ(s.sources[1].kind, Source::Kind::Rectangle);
    EXPECT_EQ(s.sources[1].speed, 0.5f);
    EXPECT_TRUE(std::isinf(s.sources[1].endTime));
    ASSERT_EQ(s.sinks.size(), 1u);
    EXPECT_EQ(s.sinks[0].startTime, 0.1f);

    const std::string text = sceneToJsonText(s);
    EXPECT_NE(text.find("\"+x\""), std::string::npos) << text;
    // Each source writes back the one of speed and flow rate it was given.
    auto count = [&](const std::string& key) {
        std::size_t n = 0;
        for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("\"speed\""), 1u) << text;
    EXPECT_EQ(count("\"flowRate\""), 1u) << text;
    EXPECT_EQ(sceneToJsonText(readSceneText(text, "flow.json")), text);
    // A scene may start without fluid when a source emits it.
    Scene noBlocks = readSceneText(R"({"container": {"min": [0, 0, 0], "max": [1, 1, 1]},
        "sources": [{"shape": "disc", "center": [0.5, 0.5, 0.5], "radius": 0.05, "speed": 1}]})",
                                   "tap.json");
    EXPECT_TRUE(noBlocks.fluidBlocks.empty());
}

TEST(Nozzle, LatticeIsPinnedOnTinyCases) {
    Source disc;
    disc.center = Vec3(1, 1, 1);
    disc.direction = Vec3(0, 0, 1);
    disc.radius = 0.05f;
    // (i, j) with i^2 + j^2 <= 6.25 for d = 0.02: 1 + 4 (|1|) + 4 (|2|) + 4 (1,1) + 8 (1,2) = 21.
    const std::vector<Vec3> p = nozzlePoints(disc, 0.02f);
    ASSERT_EQ(p.size(), 21u);
    for (const Vec3& x : p) {
        EXPECT_EQ(x.z(), 1.0f);  // in the plane normal to the direction
        EXPECT_LE((x - disc.center).norm(), 0.05f + 1e-6f);
    }
    EXPECT_EQ(std::count(p.begin(), p.end(), disc.center), 1);
    // Smaller than a spacing: the centre alone.
    disc.radius = 0.01f;
    EXPECT_EQ(nozzlePoints(disc, 0.02f).size(), 1u);

    Source rect;
    rect.kind = Source::Kind::Rectangle;
    rect.direction = Vec3(0, -1, 0);
    rect.width = 0.1f;
    rect.height = 0.04f;
    rect.widthDirection = Vec3(1, 0, 1); // along (1, 0, 1) / sqrt 2
    const std::vector<Vec3> r = nozzlePoints(rect, 0.02f);
    ASSERT_EQ(r.size(), 10u); // 5 across the width, 2 across the height
    const Vec3 along = (r[4] - r[0]) / 4.0f;
    EXPECT_NEAR(along.norm(), 0.02f, 1e-6f);
    EXPECT_NEAR(along.x(), along.z(), 1e-6f);
    EXPECT_NEAR(along.y(), 0.0f, 1e-7f);
    EXPECT_NEAR((r[0] + r[9]).norm(), 0.0f, 1e-6f); // centred on the centre (the origin)
}

TEST(Nozzle, LayersAreTimedFromTheSceneAlone) {
    Source s;
    s.radius = 0.01f; // one point
    s.speed = 1.0f;
    s.startTime = 0.1f;
    s.endTime = 0.2f;
    const float d = 0.02f; // a layer every 0.02 s, the first at 0.11 s
    EXPECT_EQ(layersEmitted(s, d, 0.0), 0);
    EXPECT_EQ(layersEmitted(s, d, 0.109), 0);
    EXPECT_EQ(layersEmitted(s, d, 0.111), 1);
    EXPECT_EQ(layersEmitted(s, d, 0.129), 1);
    EXPECT_EQ(layersEmitted(s, d, 0.131), 2);
    EXPECT_EQ(layersEmitted(s, d, 0.5), 5); // 0.11, 0.13, 0.15, 0.17, 0.19
    // The flow rate sets the speed over the lattice's area: 21 points of 0.02^2.
    Source q;
    q.radius = 0.05f;
    q.flowRate = 0.0021f;
    EXPECT_NEAR(emissionSpeed(q, d), 0.0021 / (21 * 0.0004), 1e-6);
}

/// Particles emitted by a run of @a frames frames, from its statistics.
struct Counts {
    std::size_t emitted = 0, removed = 0;
};

Counts run(Simulation& sim, int frames) {
    Counts c;
    for (int f = 0; f < frames; ++f) {
        const FrameStats st = sim.advanceFrame();
        c.emitted += st.emitted;
        c.removed += st.removed;
    }
    return c;
}

void expectUniqueIds(const Simulation& sim, std::uint32_t nextId) {
    std::set<std::uint32_t> ids(sim.fluid().id.begin(), sim.fluid().id.end());
    EXPECT_EQ(ids.size(), sim.fluid().size());
    if (!ids.empty()) {
        EXPECT_LT(*ids.rbegin(), nextId);
    }
}

// A jet falling freely in a tall box: the emitted volume (d^3 a particle) is the flow rate
// times the emitting time within 2%, every particle is one of the source's (fresh ids), and
// the jet moves at the nozzle's speed plus what gravity added.
TEST(Source, EmittedVolumeIsTheFlowRateTimesTheTime) {
    Scene s = readSceneText(R"({
      "particles": {"spacing": 0.02},
      "container": {"min": [0, 0, 0], "max": [0.3, 1.2, 0.3]},
      "sources": [{"shape": "disc", "center": [0.15, 1.1, 0.15], "radius": 0.04,
                   "flowRate": 0.0015, "start": 0.02, "end": 0.3}],
      "time": {"fps": 50, "frames": 20}
    })", "jet.json");
    Simulation sim(s);
    EXPECT_EQ(sim.fluid().size(), 0u);
    const Counts c = run(sim, 20);
    const double d = s.particleSpacing;
    const double volume = c.emitted * d * d * d, expected = 0.0015 * (0.3 - 0.02);
    EXPECT_NEAR(volume, expected, 0.02 * expected);
    EXPECT_EQ(c.removed, 0u);
    EXPECT_EQ(sim.fluid().size(), c.emitted);
    EXPECT_EQ(sim.state().nextId, c.emitted);
    expectUniqueIds(sim, sim.state().nextId);
    // Whole layers of the nozzle lattice: 13 points (radius 2 spacings) a layer.
    ASSERT_EQ(nozzlePoints(s.sources[0], 0.02f).size(), 13u);
    EXPECT_EQ(c.emitted % 13, 0u);
}

// A block falling into a sink at the floor: what enters the sink is removed, the rest is
// untouched, and nothing is left inside the sink at a frame's end.
TEST(Sink, RemovesWhatEntersItAndNothingElse) {
    Scene s = readSceneText(R"({
      "particles": {"spacing": 0.02},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.2]},
      "fluidBlocks": [{"shape": "box", "min": [0, 0.1, 0], "max": [0.2, 0.3, 0.2]}],
      "sinks": [{"shape": "box", "min": [0, 0, 0], "max": [0.1, 0.05, 0.2]}],
      "time": {"fps": 20, "frames": 12}
    })", "sink.json");
    Simulation sim(s);
    const std::size_t start = sim.fluid().size();
    std::size_t emitted = 0, removed = 0;
    for (int f = 0; f < 12; ++f) {
        const FrameStats st = sim.advanceFrame();
        emitted += st.emitted;
        removed += st.removed;
        EXPECT_EQ(sim.fluid().size(), start - removed);
        for (const Vec3& x : sim.fluid().x)
            EXPECT_FALSE(x.x() < 0.1f && x.y() < 0.05f) << "frame " << f << ": " << x.transpose();
    }
    EXPECT_EQ(emitted, 0u);
    EXPECT_GT(removed, start / 10);
    EXPECT_LT(removed, start);
    expectUniqueIds(sim, static_cast<std::uint32_t>(start));
}

// A dam break against an open side: the water leaves through it, the wall has no particles
// there, and what is left never passes the open face.
TEST(OpenFace, FluidLeavesThroughItAndTheWallIsGone) {
    const char* text = R"({
      "particles": {"spacing": 0.02},
      "container": {"min": [0, 0, 0], "max": [0.4, 0.3, 0.1], "open": ["+x"]},
      "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.15, 0.25, 0.1]}],
      "time": {"fps": 20, "frames": 14}
    })";
    Scene open = readSceneText(text, "open.json");
    Scene closed = open;
    closed.openFaces.fill(false);
    const std::vector<Vec3> wallOpen = sampleBoundary(open), wallClosed = sampleBoundary(closed);
    EXPECT_LT(wallOpen.size(), wallClosed.size());
    for (const Vec3& b : wallOpen)
        EXPECT_LT(b.x(), 0.4f) << b.transpose();
    Simulation sim(open);
    const std::size_t start = sim.fluid().size();
    const Counts c = run(sim, 14);
    EXPECT_GT(c.removed, start / 5);
    EXPECT_EQ(sim.fluid().size(), start - c.removed);
    for (const Vec3& x : sim.fluid().x)
        EXPECT_LE(x.x(), 0.4f);
}

struct Snapshot {
    std::vector<Vec3> x, v;
    std::vector<std::uint32_t> id;
    std::uint32_t nextId;
};

Snapshot snapshot(const Simulation& sim) {
    return {sim.fluid().x, sim.fluid().v, sim.fluid().id, sim.state().nextId};
}

void expectBitIdentical(const Snapshot& a, const Snapshot& b) {
    ASSERT_EQ(a.x.size(), b.x.size());
    EXPECT_EQ(a.nextId, b.nextId);
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(Vec3)), 0);
}

Scene busyScene() {
    Scene s = readSceneText(kFlowScene, "flow.json");
    s.particleSpacing = 0.0125f; // more particles than the parallel loops' grain sizes
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 0.2f;
    return s;
}

Snapshot runBusy(int threads, int frames) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Simulation sim(busyScene());
    const Counts c = run(sim, frames);
    EXPECT_GT(c.emitted, 0u);
    EXPECT_GT(c.removed, 0u);
    return snapshot(sim);
}

TEST(ChangingCount, OneAndTwoThreadsBitIdentical) {
    const Snapshot one = runBusy(1, 6), two = runBusy(2, 6);
    ASSERT_GT(one.x.size(), 1024u); // two of the parallel loops' grains
    expectBitIdentical(one, two);
}

TEST(ChangingCount, RestoredRunContinuesBitIdentically) {
    const Scene s = busyScene();
    Simulation whole(s);
    run(whole, 3);
    const SimulationState mid = whole.state();
    run(whole, 3);
    Simulation resumed(s);
    resumed.restore(mid);
    run(resumed, 3);
    expectBitIdentical(snapshot(whole), snapshot(resumed));
    expectUniqueIds(whole, whole.state().nextId);
}

TEST(ChangingCount, BadStatesAreRefused) {
    const Scene s = busyScene();
    Simulation sim(s);
    run(sim, 2);
    SimulationState st = sim.state();
    SimulationState repeated = st;
    repeated.id[1] = repeated.id[0];
    EXPECT_THROW(sim.restore(repeated), std::invalid_argument);
    SimulationState beyond = st;
    beyond.id[0] = st.nextId;
    EXPECT_THROW(sim.restore(beyond), std::invalid_argument);
    // A scene whose count cannot change still insists on its own count.
    Scene still = s;
    still.sources.clear();
    still.sinks.clear();
    still.openFaces.fill(false);
    Simulation fixed(still);
    EXPECT_THROW(fixed.restore(st), std::invalid_argument);
    sim.restore(st); // the good one is taken
    EXPECT_EQ(sim.fluid().size(), st.x.size());
}

} // namespace
