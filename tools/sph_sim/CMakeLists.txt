add_executable(sph_sim main.cc ObstacleOutput.cc Progress.cc RunFolder.cc StatsLog.cc)
target_link_libraries(sph_sim PRIVATE sph::solver sph::volume sph::surfacing sph::cluster sph::version CLI11::CLI11
                                      TBB::tbb sph::warnings)
