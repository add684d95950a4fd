// sph_volume as one translation unit: its sources all instantiate the same OpenVDB
// trees, parsed and compiled once instead of once a file (docs/robustness.md, CI times).
// CMake's UNITY_BUILD would do the same, but it writes absolute paths into its generated
// file, so that ccache misses in a clone in another folder; these includes are relative.
#include "Anisotropy.cc"
#include "Collision.cc"
#include "FrameWriter.cc"
#include "Points.cc"
#include "Rasterize.cc"
#include "Surface.cc"
#include "SurfaceCrossings.cc"
#include "VdbFile.cc"
#include "VdbStructure.cc"
