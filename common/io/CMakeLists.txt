# File output shared by the processes: PNG through libpng.
add_library(swarm_io STATIC png_writer.cpp)
target_include_directories(swarm_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_io PRIVATE PNG::PNG swarm_warnings)
