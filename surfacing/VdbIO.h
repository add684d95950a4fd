#pragma once
/// @file VdbIO.h
/// Reading one grid of a frame file, with every way of failing turned into a FrameReadError.

#include <openvdb/openvdb.h>

#include <string>

namespace sph::surfacing {

/// Most voxels that active tiles of a grid read by readFloatGrid() may cover (2^28, about
/// 1.2 GB once voxelized for meshing; a corrupt root tile flag would ask for 4096^3).
constexpr openvdb::Index64 kMaxActiveTileVoxels = openvdb::Index64(1) << 28;

/// Read the float grid @a gridName from the VDB file @a path (a seekable file, format version
/// 222 to 224, as io::File writes it). Hostile files are expected: every count and length in
/// the header and metadata is checked against the file's size before OpenVDB reads it, the
/// grid is read from a stream that throws at the first short read, and the grid is checked
/// after reading (finite values and transform, active tiles within kMaxActiveTileVoxels).
/// What cannot be guarded from outside OpenVDB is in docs/robustness.md.
/// @throw FrameReadError naming the file when it is missing, not a VDB file, truncated or
///        corrupt, has no grid of that name, the grid is not a float grid, it has no active
///        voxels (unless its `particleCount` metadata is 0: a frame of sph_sim with no fluid
///        in it, before a source starts or after the fluid has drained, which is returned
///        empty) or fails the checks above.
openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const std::string& gridName);

/// The metadata of @a from that @a to has no entry of, copied into @a to (a grid made from a
/// frame's grid keeps what the frame says of itself).
inline void copyMissingMetadata(const openvdb::GridBase& from, openvdb::GridBase& to) {
    for (auto it = from.beginMeta(); it != from.endMeta(); ++it)
        if (!to[it->first]) to.insertMeta(it->first, *it->second);
}

} // namespace sph::surfacing
