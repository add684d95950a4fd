#pragma once
// Real frame files and corrupt copies of them, for the hostile-input tests of sph_surface
// (tests/surfacing/TestCorruptFrames.cc) and sph_view (tests/render/TestCorruptInput.cc).

#include <volume/FrameWriter.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sph::test {

/// A frame as sph_sim writes it (sph::volume::writeFrame: density, vel, surface and points
/// grids, Blosc): a 6 x 6 x 6 block of particles 2 cm apart, its corner at @a x0 (m) on x.
inline void writeRealFrame(const std::string& path, float x0 = 0.0f, int frame = 1) {
    std::vector<float> pos, vel;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 6; ++k) {
                pos.insert(pos.end(), {x0 + 0.02f * i, 0.02f * j, 0.02f * k});
                vel.insert(vel.end(), {0.1f * i, -0.5f, 0.0f});
            }
    volume::ParticleView view;
    view.count = pos.size() / 3;
    view.positions = pos.data();
    view.velocities = vel.data();
    volume::RasterSettings settings;
    settings.voxelSize = 0.01f;
    settings.supportRadius = 0.04f;
    settings.particleMass = 0.008f;
    settings.restDensity = 1000.0f;
    settings.particleSpacing = 0.02f;
    volume::FrameMetadata meta;
    meta.frame = frame;
    meta.sceneName = "corruption test";
    volume::writeFrame(path, view, settings, meta);
}

inline std::string readBytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// One corrupt copy: a name saying what was done, and the bytes.
struct Corruption {
    std::string name;
    std::string bytes;
    bool truncated = false; ///< shorter than the original (must never read as a grid)
};

/// Truncated at @a cuts lengths spread over the file (and at the first bytes), zeroed ranges,
/// and @a flipSeeds copies with 1 to 32 random bits flipped (seeds 0, 1, ...).
inline std::vector<Corruption> corruptCopies(const std::string& bytes, int cuts, int flipSeeds) {
    std::vector<Corruption> out;
    const std::size_t n = bytes.size();
    std::vector<std::size_t> lengths = {0, 1, 7, 8, 12, 20, 57, 100};
    for (int c = 1; c < cuts; ++c)
        lengths.push_back(n * std::size_t(c) / std::size_t(cuts));
    lengths.push_back(n - 1);
    for (std::size_t len : lengths)
        out.push_back({"cut" + std::to_string(len), bytes.substr(0, len), true});
    const std::pair<std::size_t, std::size_t> ranges[] = {
        {0, 8}, {8, 4}, {20, 37}, {57, 200}, {300, 300}, {n / 3, 4096}, {n / 2, 512},
        {n - 2048, 2048}};
    for (const auto& [start, length] : ranges) {
        Corruption c{"zero" + std::to_string(start) + "+" + std::to_string(length), bytes};
        for (std::size_t i = start; i < std::min(n, start + length); ++i)
            c.bytes[i] = '\0';
        out.push_back(std::move(c));
    }
    for (int seed = 0; seed < flipSeeds; ++seed) {
        std::mt19937 rng{std::uint32_t(seed)};
        Corruption c{"flip" + std::to_string(seed), bytes};
        const int flips = 1 << (seed % 6); // 1 to 32
        for (int f = 0; f < flips; ++f)
            c.bytes[rng() % n] ^= char(1 << (rng() % 8));
        out.push_back(std::move(c));
    }
    return out;
}

} // namespace sph::test
