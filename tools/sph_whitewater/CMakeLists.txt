# sph_whitewater: frames' points -> spray, foam and bubble point clouds (docs/surfacing.md).
add_executable(sph_whitewater main.cc)
target_link_libraries(sph_whitewater PRIVATE sph::whitewater sph::geometry sph::surfacing sph::volume sph::version
    CLI11::CLI11 sph::warnings)
