#pragma once
/// @file VdbStructure.h
/// A check of a .vdb file's structure before OpenVDB reads it: OpenVDB sizes its allocations
/// from the counts and lengths in the header, the file metadata, the grid descriptors and a
/// grid's own metadata, and trusts them (a 40 KB corrupt file made it allocate gigabytes).
/// Used by surfacing's readFloatGrid and by readPointsFile.

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>

namespace sph::volume {

/// What is wrong with the file's structure (the message names the part and the byte).
class VdbStructureError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Walks the VDB file of @a size bytes on @a is (from its start; a stream that throws on a
/// short read) up to the metadata of the grid named @a gridName, checking every count and
/// length against the bytes left; a file without that grid is not an error here.
/// @throw VdbStructureError; std::ios_base::failure from the stream.
void checkVdbStructure(std::istream& is, std::uint64_t size, const std::string& gridName);

/// @a s with non-printable characters as '?', cut at 64 characters (for messages).
std::string printableName(const std::string& s);

} // namespace sph::volume
