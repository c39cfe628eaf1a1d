#include "scenes/registry.hpp"

#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace falconry::scenes {

const std::vector<SceneKind>& scene_kinds() {
  static const std::vector<SceneKind> kinds{wall_kind(), ball_beam_kind(), needle_kind()};
  return kinds;
}

const SceneKind* find_scene(const std::string& name) {
  for (const SceneKind& k : scene_kinds())
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> scene_names() {
  std::vector<std::string> names;
  for (const SceneKind& k : scene_kinds()) names.push_back(k.name);
  return names;
}

std::vector<engine::SnapshotField> session_fields(const SceneKind& kind, const Scene& scene) {
  std::vector<engine::SnapshotField> fields = engine::snapshot_fields();
  const auto& params = scene.params();
  for (std::size_t i = 0; i < params.size(); ++i)
    fields.push_back({params[i].key, [i](const engine::HapticSnapshot& s) { return s.params[i]; }});
  fields.insert(fields.end(), kind.view_fields.begin(), kind.view_fields.end());
  return fields;
}

}  // namespace falconry::scenes
