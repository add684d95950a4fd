# sph_sim_run: the run of a scene (SimRun.h) and its parts, as a library a test can drive;
# sph_sim is its command line.
add_library(sph_sim_run STATIC SimRun.cc FramePipeline.cc RunStart.cc ObstacleOutput.cc
                               Progress.cc RunFolder.cc StatsLog.cc)
target_include_directories(sph_sim_run PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sph_sim_run PUBLIC sph::solver sph::volume sph::surfacing sph::cluster
                                         sph::version TBB::tbb PRIVATE sph::warnings)

add_executable(sph_sim main.cc)
target_link_libraries(sph_sim PRIVATE sph_sim_run CLI11::CLI11 sph::warnings)
