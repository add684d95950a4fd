#pragma once
// The LLVMFuzzerInitialize of the targets that read VDB files (fuzz_vdb, fuzz_points): they must
// run the chunk readers our tools run (surfacing/OpenVdbChunkGuard.cc), so a target stops at
// start when the guard is not in effect. Include it in one translation unit an executable.
#include "FuzzSupport.h"

#include <surfacing/OpenVdbChunkGuard.h>

#include <openvdb/version.h>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
#if OPENVDB_LIBRARY_MAJOR_VERSION_NUMBER == 10
    if (!sph::surfacing::openVdbChunkGuardInstalled())
        sph::fuzz::finding("the checked OpenVDB chunk readers are not the ones libopenvdb calls");
#endif
    return 0;
}
