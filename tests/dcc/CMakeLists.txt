# DCC checks (label `dcc`): the frame files as Blender 3.4 and python3-openvdb read them.
# Scripts, no GoogleTest: dcc.setup makes the frames and meshes, dcc.cleanup removes them.
set(dcc_work "${CMAKE_CURRENT_BINARY_DIR}/work")
set(dcc_driver "${CMAKE_CURRENT_SOURCE_DIR}/dcc_test.py")
# Debian's python3-openvdb only works with the system interpreter.
set(dcc_python /usr/bin/python3)

add_test(NAME dcc.setup
         COMMAND ${dcc_python} ${dcc_driver} setup --work ${dcc_work}
                 --sim $<TARGET_FILE:sph_sim> --surface $<TARGET_FILE:sph_surface>
                 --scenes ${PROJECT_SOURCE_DIR}/scenes --whitewater $<TARGET_FILE:sph_whitewater>)
set_tests_properties(dcc.setup PROPERTIES FIXTURES_SETUP dcc_frames LABELS dcc TIMEOUT 120)

foreach(check pyopenvdb blender_volume blender_mesh blender_obstacles blender_whitewater)
    add_test(NAME dcc.${check} COMMAND ${dcc_python} ${dcc_driver} ${check} --work ${dcc_work})
    set_tests_properties(dcc.${check} PROPERTIES FIXTURES_REQUIRED dcc_frames LABELS dcc
                         TIMEOUT 180)
endforeach()

add_test(NAME dcc.cleanup COMMAND ${dcc_python} ${dcc_driver} cleanup --work ${dcc_work})
set_tests_properties(dcc.cleanup PROPERTIES FIXTURES_CLEANUP dcc_frames LABELS dcc)

# The Blender add-on, installed from its zip into a scratch user folder, end to end.
if(TARGET sphvdb_blender_zip)
    set(addon_work "${CMAKE_CURRENT_BINARY_DIR}/addon")
    add_test(NAME dcc.blender_addon
             COMMAND blender -b --factory-startup --python-exit-code 1
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/blender_addon.py --
                     ${SPH_BLENDER_ADDON_ZIP} $<TARGET_FILE:sph_sim> ${addon_work}/run
                     ${CMAKE_CURRENT_SOURCE_DIR}/addon_expected.json)
    set_tests_properties(dcc.blender_addon PROPERTIES LABELS dcc TIMEOUT 300
                         ENVIRONMENT "BLENDER_USER_SCRIPTS=${addon_work}/scripts"
                         PASS_REGULAR_EXPRESSION "dcc_blender: OK"
                         FAIL_REGULAR_EXPRESSION "dcc_blender: FAIL")
endif()

# The add-on in Blender's interface (Xvfb): the screenshots of docs/blender.md.
if(TARGET sphvdb_blender_zip)
    add_test(NAME dcc.blender_screenshots
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender_screenshots.sh
                     ${SPH_BLENDER_ADDON_ZIP} $<TARGET_FILE:sph_sim>
                     ${CMAKE_CURRENT_BINARY_DIR}/screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots_work)
    set_tests_properties(dcc.blender_screenshots PROPERTIES LABELS dcc TIMEOUT 300
                         PASS_REGULAR_EXPRESSION "dcc_blender: OK"
                         FAIL_REGULAR_EXPRESSION "dcc_blender: FAIL")
endif()
