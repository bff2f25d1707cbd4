# A small MCAP writer (see mcap_writer.h for the layout it writes); its CRC-32 is zlib's.
add_library(swarm_mcap STATIC crc32.cpp mcap_writer.cpp)
target_include_directories(swarm_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_mcap PRIVATE ZLIB::ZLIB swarm_warnings)
