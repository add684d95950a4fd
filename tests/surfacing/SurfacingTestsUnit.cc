// sph_surfacing_tests as one translation unit: the test files share the OpenVDB
// instantiations.
// CMake's UNITY_BUILD would do the same, but it writes absolute paths into its generated
// file, so that ccache misses in a clone in another folder; these includes are relative.
#include "TestAnalyticShapes.cc"
#include "TestFrameNames.cc"
#include "TestMarchingCubes.cc"
#include "TestMcTables.cc"
#include "TestMeshIO.cc"
#include "TestSmoothing.cc"
#include "TestSphSurfaceCli.cc"
#include "TestVdbIO.cc"
