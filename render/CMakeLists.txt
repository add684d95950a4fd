# sph::render: meshes -> pictures. One renderer (Renderer.h) and one set of GLSL 330 shaders
# (Shaders.cc) behind both tools: sph_render draws offscreen through EGL (RenderSequence.h),
# sph_view in a GLFW window (viewer/, target sph::viewer). GL functions come from libepoxy,
# which resolves them for EGL and GLX contexts alike.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(PNG REQUIRED)

add_library(sph_renderer
    Camera.cc
    Image.cc
    Mesh.cc
    Obstacles.cc
    Offscreen.cc
    Options.cc
    Renderer.cc
    RenderSequence.cc
    Sequence.cc
    Whitewater.cc
    Shaders.cc
    VideoWriter.cc
)
add_library(sph::render ALIAS sph_renderer)
target_include_directories(sph_renderer PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(sph_renderer
    PUBLIC PkgConfig::EPOXY Eigen3::Eigen
    PRIVATE sph::geometry PNG::PNG TBB::tbb Threads::Threads nlohmann_json::nlohmann_json
            sph::warnings)

# The interactive player: GLFW window, orbit camera, background mesh streaming; VDB frames are
# meshed on load by sph::surfacing (the stage before this one).
find_package(glfw3 3.3 QUIET)
if(glfw3_FOUND)
    add_library(sph_viewer
        viewer/Frames.cc
        viewer/MeshStream.cc
        viewer/Viewer.cc
    )
    add_library(sph::viewer ALIAS sph_viewer)
    target_link_libraries(sph_viewer
        PUBLIC sph::render
        PRIVATE sph::surfacing glfw Threads::Threads sph::warnings)
else()
    message(WARNING "GLFW 3.3 not found: sph_view is not built (install libglfw3-dev)")
endif()
