// test_volume as one translation unit: every file instantiates the same OpenVDB trees.
// CMake's UNITY_BUILD would do the same, but it writes absolute paths into its generated
// file, so that ccache misses in a clone in another folder; these includes are relative.
#include "TestRasterize.cc"
#include "TestFrameWriter.cc"
#include "TestSurface.cc"
#include "TestPoints.cc"
#include "TestCollision.cc"
#include "TestAnisotropy.cc"
