#pragma once

#include <string>

#include "replay/core/replay_timeline.h"
#include "scenario.pb.h"

namespace swarm::replay {

// The replay's part of a scenario (its `replay` block, timing.step_s and duration_s).
ReplayOptions ReplayOptionsFromScenario(const config::Scenario& scenario);

// replay.dataset_path resolved against the scenario file's folder.
std::string DatasetPath(const config::Scenario& scenario, const std::string& scenario_directory);

// Loads the scenario's dataset and cuts it into steps for the scenario's robots (all of the
// dataset's when it lists none). Returns "" or the one-line error (file:line for a malformed
// dataset line): a bad-input exit.
std::string LoadReplay(const config::Scenario& scenario, const std::string& scenario_directory,
                       ReplayTimeline* timeline);

// What `swarm run` writes into the run folder's scenario from the dataset, so that agents,
// the centralized reference and the monitor need not read it: one robot per replayed robot
// with its start pose (the truth at step 0), the surveyed landmarks, duration_s (the
// timeline's), and the dataset path made absolute.
void FillScenarioFromReplay(const ReplayTimeline& timeline, const std::string& dataset_path,
                            config::Scenario* scenario);

}  // namespace swarm::replay
