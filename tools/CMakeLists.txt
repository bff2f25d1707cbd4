# Offline tools on the pure libraries (no DDS): figures for the documents and the scenarios.

# Fits MR.CLAM's noise models from its own truth and scores the filters on it.
add_executable(mrclam_fit mrclam_fit/mrclam_fit.cpp mrclam_fit/noise_fit.cpp
               mrclam_fit/filter_runs.cpp mrclam_fit/truth_track.cpp)
target_link_libraries(mrclam_fit PRIVATE swarm_datasets swarm_estimation swarm_process swarm_warnings)
