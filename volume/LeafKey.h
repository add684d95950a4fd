#pragma once
/// @file LeafKey.h
/// Internal to volume/: a leaf's (8^3 voxel block's) coordinates packed into one 64-bit key,
/// 21 bits an axis biased to be non-negative, so that sorting keys sorts blocks by x, then y,
/// then z. The rasteriser's blocks (Rasterize.cc) and the crossings' sample bins
/// (SurfaceCrossings.cc) use it; block coordinates must stay below kKeyBias in magnitude.

#include <openvdb/openvdb.h>

#include <cstdint>

namespace sph::volume {

constexpr int kKeyBits = 21;
constexpr std::int64_t kKeyBias = std::int64_t(1) << (kKeyBits - 1);
constexpr std::uint64_t kKeyMask = (std::uint64_t(1) << kKeyBits) - 1;

inline std::uint64_t packKey(std::int64_t bx, std::int64_t by, std::int64_t bz) {
    return (std::uint64_t(bx + kKeyBias) << (2 * kKeyBits)) |
           (std::uint64_t(by + kKeyBias) << kKeyBits) | std::uint64_t(bz + kKeyBias);
}

/// The key of the leaf whose origin is @a origin (a multiple of 8 on every axis).
inline std::uint64_t leafKey(const openvdb::Coord& origin) {
    constexpr int log2 = int(openvdb::FloatTree::LeafNodeType::LOG2DIM);
    return packKey(origin.x() >> log2, origin.y() >> log2, origin.z() >> log2);
}

inline openvdb::Coord leafOrigin(std::uint64_t key) {
    constexpr int dim = int(openvdb::FloatTree::LeafNodeType::DIM);
    const auto axis = [key](int shift) {
        return int(std::int64_t((key >> shift) & kKeyMask) - kKeyBias) * dim;
    };
    return openvdb::Coord(axis(2 * kKeyBits), axis(kKeyBits), axis(0));
}

} // namespace sph::volume
