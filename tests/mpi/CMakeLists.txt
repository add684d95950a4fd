# The tools on mpirun's processes (label `mpi`; only in a build with MPI, docs/parallel.md).
if(SPH_WITH_MPI AND TARGET sph_render)
    add_test(NAME mpi.tools
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_tools.sh $<TARGET_FILE:sph_sim>
                     $<TARGET_FILE:sph_surface> $<TARGET_FILE:sph_render>
                     ${PROJECT_SOURCE_DIR}/scenes/dam_break.json
                     ${CMAKE_CURRENT_BINARY_DIR}/tools)
    set_tests_properties(mpi.tools PROPERTIES LABELS mpi TIMEOUT 300)
endif()
if(SPH_WITH_MPI)
    add_test(NAME mpi.sim
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sim.sh $<TARGET_FILE:sph_sim>
                     ${CMAKE_CURRENT_BINARY_DIR}/sim ${PROJECT_SOURCE_DIR}/scenes)
    set_tests_properties(mpi.sim PROPERTIES LABELS mpi TIMEOUT 600)
endif()
