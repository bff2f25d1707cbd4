# Unit tests of the replay's pure part; sources mirror replay/core/.
swarm_add_test(replay_core_replay_timeline_test SOURCES core/replay_timeline_test.cpp
               LIBS swarm_replay_core)
