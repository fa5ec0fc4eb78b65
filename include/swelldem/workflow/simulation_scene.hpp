// workflow/simulation_scene.hpp — the scene of one oedometer run, from what its caller gave.
//
// `swelldem simulate` and the Python module's simulate() take the same three things: a scene
// file, key=value overrides and, optionally, a stored packing and a plate force. Which of them
// wins is one rule, kept here so that both give the same run: a stored packing's own scene (with
// the overrides) unless a scene file is given, else the file's scene with the overrides; then the
// force. The result is validated, each refusal naming the place of the key it concerns (the
// file's line, the override, or the force option).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/scene.hpp"

namespace swelldem {

struct SimulationSceneRequest {
  std::string config;                  // scene TOML (the default scene when none was given)
  bool config_given = true;            // false: a packing's own scene is used when there is one
  std::vector<std::string> overrides;  // key=value, in order
  std::optional<double> force;         // N
  std::string force_option = "--force";  // how the caller names the force, for refusals
};

dem::Scene simulation_scene(const SimulationSceneRequest& request, const std::optional<dem::Packing>& packing);

}  // namespace swelldem
