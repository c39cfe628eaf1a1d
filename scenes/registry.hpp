// Every scene, registered once (registry.cpp): adding a scene is its folder
// and one line there.
#pragma once

#include <string>
#include <vector>

#include "scenes/scene_kind.hpp"

namespace falconry::scenes {

const std::vector<SceneKind>& scene_kinds();
// nullptr for an unknown name
const SceneKind* find_scene(const std::string& name);
std::vector<std::string> scene_names();

// A session's CSV columns: the snapshot's own, the scene's live parameters
// (named by their keys) and its view's.
std::vector<engine::SnapshotField> session_fields(const SceneKind& kind, const Scene& scene);

}  // namespace falconry::scenes
