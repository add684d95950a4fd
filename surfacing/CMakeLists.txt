# sph::surfacing: VDB grids -> triangle meshes (our marching cubes, volumeToMesh as the
# reference), mesh files through assimp. See docs/surfacing.md.
add_library(sph_surfacing
    SurfacingUnit.cc # includes the .cc files below but OpenVdbChunkGuard.cc: one translation unit
    AnalyticGrids.cc
    FrameNames.cc
    MarchingCubes.cc
    McTables.cc
    MeshIO.cc
    MeshStats.cc
    OpenVdbChunkGuard.cc # checked io::bloscFromStream/unzipFromStream, see below
    Smoothing.cc
    Surfacer.cc
    VdbIO.cc
    VdbMesher.cc # the only translation unit including openvdb/tools/VolumeToMesh.h
)
add_library(sph::surfacing ALIAS sph_surfacing)
target_include_directories(sph_surfacing PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(sph_surfacing
    PUBLIC OpenVDB::openvdb TBB::tbb nlohmann_json::nlohmann_json
    PRIVATE sph::volume assimp::assimp sph::warnings) # volume: checkVdbStructure

# OpenVDB 10.0.1 copies a chunk "stored uncompressed" into a node's buffer without comparing the
# chunk's size from the file with the buffer's (a heap overflow on a corrupt frame, found by
# fuzz_vdb). OpenVdbChunkGuard.cc defines checked io::bloscFromStream and io::unzipFromStream.
# Every executable linking sph::surfacing gets the object (-u: the tree readers our own code
# instantiates call the functions from inline OpenVDB templates and bind to it at link time)
# and exports both symbols, so that libopenvdb's own tree readers, which call them through the
# library's PLT, bind to ours too (GNU ld also exports them unasked, as libopenvdb.so defines
# them; the option makes that explicit). Only for the release whose chunk format the file was
# checked against; tests/surfacing/TestOpenVdbChunkGuard.cc checks both ways of calling.
if(OpenVDB_MAJOR_VERSION EQUAL 10)
    find_package(Blosc REQUIRED) # FindBlosc.cmake comes with Debian's OpenVDB
    find_package(ZLIB REQUIRED)
    if(OpenVDB_ABI EQUAL OpenVDB_MAJOR_VERSION)
        set(ns "v${OpenVDB_MAJOR_VERSION}_${OpenVDB_MINOR_VERSION}")
    else()
        set(ns "v${OpenVDB_MAJOR_VERSION}_${OpenVDB_MINOR_VERSION}abi${OpenVDB_ABI}")
    endif()
    string(LENGTH "${ns}" nsLength)
    # void openvdb::<ns>::io::{bloscFromStream,unzipFromStream}(std::istream&, char*, size_t)
    set(bloscSymbol "_ZN7openvdb${nsLength}${ns}2io15bloscFromStreamERSiPcm")
    set(unzipSymbol "_ZN7openvdb${nsLength}${ns}2io15unzipFromStreamERSiPcm")
    set_source_files_properties(OpenVdbChunkGuard.cc PROPERTIES COMPILE_DEFINITIONS
        "SPH_OPENVDB_CHUNK_GUARD;SPH_OPENVDB_BLOSC_FROM_STREAM=\"${bloscSymbol}\";SPH_OPENVDB_UNZIP_FROM_STREAM=\"${unzipSymbol}\"")
    target_link_libraries(sph_surfacing PRIVATE Blosc::blosc ZLIB::ZLIB ${CMAKE_DL_LIBS})
    target_link_options(sph_surfacing INTERFACE
        "LINKER:-u,${bloscSymbol}" "LINKER:-u,${unzipSymbol}"
        "LINKER:--export-dynamic-symbol=${bloscSymbol}"
        "LINKER:--export-dynamic-symbol=${unzipSymbol}")
else()
    message(WARNING "OpenVDB ${OpenVDB_VERSION}: surfacing/OpenVdbChunkGuard.cc is written for "
                    "OpenVDB 10's chunk readers and is not used; corrupt frames rely on this "
                    "release's own checks (docs/robustness.md)")
endif()
set_source_files_properties(AnalyticGrids.cc FrameNames.cc MarchingCubes.cc McTables.cc MeshIO.cc
    MeshStats.cc Smoothing.cc Surfacer.cc VdbIO.cc VdbMesher.cc PROPERTIES HEADER_FILE_ONLY ON)
