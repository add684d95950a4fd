# sph_render: a mesh sequence -> one PNG per mesh (and an MP4), offscreen through EGL.
if(TARGET sph::render)
    add_executable(sph_render main.cc)
    target_link_libraries(sph_render PRIVATE sph::render sph::cluster sph::version CLI11::CLI11
        sph::warnings)
endif()
