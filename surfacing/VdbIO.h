#pragma once
/// @file VdbIO.h
/// Reading one grid of a frame file, with every way of failing turned into a FrameReadError.

#include <openvdb/openvdb.h>

#include <string>

namespace sph::surfacing {

/// Read the float grid @a gridName from the VDB file @a path.
/// @throw FrameReadError naming the file when it is missing, not a VDB file, truncated or
///        corrupt, has no grid of that name, the grid is not a float grid, or it has no active
///        voxels.
openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const std::string& gridName);

} // namespace sph::surfacing
