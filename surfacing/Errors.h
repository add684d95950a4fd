#pragma once
/// @file Errors.h
/// Typed exceptions of sph::surfacing. Every message names the file and the problem, in the
/// project's `file: where: what is wrong` form; only tools catch them.

#include <stdexcept>
#include <string>

namespace sph::surfacing {

/// Base of all surfacing errors.
class Error : public std::runtime_error {
public:
    Error(std::string file, const std::string& problem)
        : std::runtime_error(file.empty() ? problem : file + ": " + problem),
          mFile(std::move(file)) {}
    /// The file the problem is about (may be empty).
    const std::string& file() const { return mFile; }

private:
    std::string mFile;
};

/// A frame file that cannot be used: missing, not VDB, truncated or corrupt, or without a
/// usable grid.
class FrameReadError : public Error {
public:
    using Error::Error;
};

/// A mesh that could not be written (the destination is left untouched).
class MeshWriteError : public Error {
public:
    using Error::Error;
};

/// Invalid arguments to a surfacing function (bad iso value, bad frame range, ...).
class SettingsError : public Error {
public:
    using Error::Error;
};

} // namespace sph::surfacing
