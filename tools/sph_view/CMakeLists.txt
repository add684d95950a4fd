# sph_view: plays a mesh sequence or VDB frames in a window (GLFW, OpenGL 3.3 core).
if(TARGET sph::viewer)
    add_executable(sph_view main.cc)
    target_link_libraries(sph_view PRIVATE sph::viewer sph::version CLI11::CLI11 sph::warnings)
endif()
