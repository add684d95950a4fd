#pragma once
/// @file Errors.h
/// The exceptions sph::volume throws. No OpenVDB here, so tools can catch them cheaply.

#include <stdexcept>

namespace sph::volume {

/// Bad particles or raster settings (non-finite or non-positive values, null arrays). The
/// message names the setting or the particle index and what is wrong with it.
class RasterError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// A frame file could not be written. The message starts with the target path and says why
/// (the directory is missing or not a directory, permission denied, disk full, ...). When
/// this is thrown no temporary file is left behind and an existing file at the target path
/// is unchanged.
class IoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace sph::volume
