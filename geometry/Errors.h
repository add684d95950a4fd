#pragma once
/// @file Errors.h  Exceptions thrown by sph::geometry. Messages read `file: what is wrong`.

#include <stdexcept>
#include <string>

namespace sph::geometry {

/// Base class of every error thrown by the geometry library.
class GeometryError : public std::runtime_error {
public:
    explicit GeometryError(const std::string& message) : std::runtime_error(message) {}
};

/// A mesh file that is missing, unreadable, malformed or holds unusable geometry.
class MeshFileError : public GeometryError {
public:
    MeshFileError(const std::string& file, const std::string& what)
        : GeometryError(file + ": " + what), mFile(file), mWhat(what) {}
    /// The file that could not be used.
    const std::string& file() const { return mFile; }
    /// What is wrong, without the file name.
    const std::string& problem() const { return mWhat; }

private:
    std::string mFile, mWhat;
};

} // namespace sph::geometry
