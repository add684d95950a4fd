# sph::cluster: the processes of a run (mpirun's, or one alone), MPI behind one small class.
# Built with MPI when Open MPI is found (SPH_MPI, on by default), else the one-process case.
add_library(sph_cluster Processes.cc)
add_library(sph::cluster ALIAS sph_cluster)
target_include_directories(sph_cluster PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(sph_cluster PRIVATE sph::warnings)
if(SPH_WITH_MPI)
    target_compile_definitions(sph_cluster PRIVATE SPH_WITH_MPI)
    target_link_libraries(sph_cluster PRIVATE MPI::MPI_CXX)
endif()
