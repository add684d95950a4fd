#pragma once
/// @file VdbFile.h
/// Atomic .vdb writing shared by the frame writer and later stages.

#include "volume/Errors.h"

#include <openvdb/openvdb.h>

#include <string>

namespace sph::volume {

/// Writes `grids` and the file metadata `meta` to `path` with Blosc compression (zip when
/// OpenVDB was built without Blosc) and active-mask compression, through a temporary
/// `<path>.tmp.<pid>` in the same directory that is renamed over `path` once complete.
/// Every write error is detected (including a full disk, which openvdb::io::File ignores).
/// @return the size of the file in bytes.
/// @throw IoError starting with `path` and giving the reason; no temporary is left behind
///        and an existing file at `path` is untouched.
std::uint64_t writeVdbAtomically(const std::string& path, const openvdb::GridCPtrVec& grids,
                                 const openvdb::MetaMap& meta);

/// The temporary name writeVdbAtomically() uses for `path` in this process.
std::string temporaryPath(const std::string& path);

} // namespace sph::volume
