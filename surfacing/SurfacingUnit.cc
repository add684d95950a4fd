// sph_surfacing (but OpenVdbChunkGuard.cc, built on its own with its
// own definitions) as one translation unit: the OpenVDB headers once (as sph_volume,
// docs/robustness.md).
// CMake's UNITY_BUILD would do the same, but it writes absolute paths into its generated
// file, so that ccache misses in a clone in another folder; these includes are relative.
#include "AnalyticGrids.cc"
#include "FrameNames.cc"
#include "MarchingCubes.cc"
#include "McTables.cc"
#include "MeshIO.cc"
#include "MeshStats.cc"
#include "Smoothing.cc"
#include "Surfacer.cc"
#include "VdbIO.cc"
#include "VdbMesher.cc"
