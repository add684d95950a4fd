# sph_surface: frame files -> meshes (docs/surfacing.md).
add_executable(sph_surface main.cc)
target_link_libraries(sph_surface PRIVATE sph::surfacing sph::volume sph::cluster sph::version
    CLI11::CLI11 sph::warnings)
