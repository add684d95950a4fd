# sph::whitewater: spray, foam and bubbles from the fluid's frames (Whitewater.h). No OpenVDB:
# (The target is sph_whitewater_lib: the tool is sph_whitewater.)
# the tool reads the points files through sph::volume.
add_library(sph_whitewater_lib Whitewater.cc Whitewater.h)
add_library(sph::whitewater ALIAS sph_whitewater_lib)
target_include_directories(sph_whitewater_lib PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sph_whitewater_lib PUBLIC TBB::tbb PRIVATE sph::warnings)
