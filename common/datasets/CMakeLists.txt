# Readers of recorded datasets (MR.CLAM): std only, no middleware, so the replay process, the
# offline fitting tool and unit tests share them.
add_library(swarm_datasets STATIC mrclam_dataset.cpp)
target_include_directories(swarm_datasets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_datasets PRIVATE swarm_warnings)
