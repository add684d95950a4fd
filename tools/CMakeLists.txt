# One folder a tool; each main() only parses arguments, calls the libraries, reports errors.
foreach(tool sph_sim sph_surface sph_whitewater sph_render sph_view)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt")
        add_subdirectory(${tool})
    endif()
endforeach()
