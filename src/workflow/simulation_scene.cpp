#include "swelldem/workflow/simulation_scene.hpp"

#include <string>

namespace swelldem {

dem::Scene simulation_scene(const SimulationSceneRequest& request, const std::optional<dem::Packing>& packing) {
  dem::SceneSources sources;  // file:line of each key, for validate's refusals
  dem::Scene scene;
  if (packing && !request.config_given) {
    scene = packing->scene;
    for (const auto& kv : request.overrides) {
      dem::set_override(scene, kv);
      std::string key = kv.substr(0, kv.find('='));
      key.erase(0, key.find_first_not_of(" \t"));
      key.erase(key.find_last_not_of(" \t") + 1);
      sources[key] = dem::option_source("--set " + kv);  // a refusal names the --set
    }
  } else {
    scene = dem::load_scene(request.config, request.overrides, &sources);
  }
  if (request.force) {
    scene.force = *request.force;
    sources["force"] = dem::option_source(request.force_option);
  }
  dem::validate(scene, sources);  // explains a refused force (why F must be > 0)
  return scene;
}

}  // namespace swelldem
