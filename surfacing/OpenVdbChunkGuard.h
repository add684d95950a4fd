#pragma once
/// @file OpenVdbChunkGuard.h
/// Checked replacements of OpenVDB 10's readers of compressed value chunks
/// (io::bloscFromStream, io::unzipFromStream); why they exist is in OpenVdbChunkGuard.cc.

namespace sph::surfacing {

/// Whether the chunk readers that libopenvdb calls are this program's checked ones, that is
/// whether both symbols are exported from the executable and so interpose the library's own
/// (false when OpenVDB is not a 10.x release, for which no replacement is built).
bool openVdbChunkGuardInstalled();

} // namespace sph::surfacing
