# The Blender add-on (blender/sphvdb, Python) as the zip Blender installs:
# build/sphvdb_blender.zip (Edit > Preferences > Add-ons > Install). scripts/package_blender_addon.sh
# makes the same zip without a build.
file(GLOB sph_addon_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sphvdb/*.py")
set(sph_addon_zip "${PROJECT_BINARY_DIR}/sphvdb_blender.zip")
add_custom_command(
    OUTPUT "${sph_addon_zip}"
    COMMAND "${CMAKE_COMMAND}" -E rm -f "${sph_addon_zip}"
    COMMAND "${CMAKE_COMMAND}" -E tar cf "${sph_addon_zip}" --format=zip sphvdb
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
    DEPENDS ${sph_addon_sources}
    COMMENT "Packaging the Blender add-on into ${sph_addon_zip}")
add_custom_target(sphvdb_blender_zip ALL DEPENDS "${sph_addon_zip}")
set(SPH_BLENDER_ADDON_ZIP "${sph_addon_zip}" CACHE INTERNAL "the Blender add-on's zip")
