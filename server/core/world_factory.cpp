#include "server/core/world_factory.hpp"

#include <map>
#include <memory>
#include <stdexcept>

#include "control/scene/parse.hpp"
#include "server/core/bullet_plant.hpp"
#include "server/core/hold_brain.hpp"
#include "server/core/wholebody_brain.hpp"

namespace corniche::core {

std::filesystem::path resolve_scene(const std::string& name_or_file,
                                    const std::filesystem::path& assets_dir) {
  const std::filesystem::path direct(name_or_file);
  const std::filesystem::path named = assets_dir / "scenes" / (name_or_file + ".yaml");
  const bool bare = !direct.has_parent_path() && !direct.has_extension();
  if (bare && std::filesystem::is_regular_file(named)) return named;
  if (std::filesystem::is_regular_file(direct)) return std::filesystem::absolute(direct);
  if (std::filesystem::is_regular_file(named)) return named;
  throw std::runtime_error("scene '" + name_or_file + "': no such file, and no " + named.string());
}

std::filesystem::path robot_file_for(const WorldSpec& spec,
                                     const std::filesystem::path& scene_file) {
  if (!spec.robot.empty()) return spec.robot;
  return scene::load_scene(resolve_scene(scene_file.string(), spec.assets_dir))
      .robot.description_file;
}

WorldFactory make_world_factory(WorldSpec spec) {
  auto robots = std::make_shared<std::map<std::string, std::shared_ptr<model::RobotDescription>>>();
  return [spec, robots](const std::filesystem::path& scene_name) {
    const std::filesystem::path file = resolve_scene(scene_name.string(), spec.assets_dir);
    auto scene = std::make_shared<scene::Scene>(scene::load_scene(file));
    const std::string robot_file =
        spec.robot.empty() ? scene->robot.description_file.string() : spec.robot.string();
    auto& robot = (*robots)[robot_file];
    if (!robot)
      robot = std::make_shared<model::RobotDescription>(model::loadRobotDescription(robot_file));
    std::vector<std::string> surfaces;
    for (const model::ContactSurface& c : robot->contacts) surfaces.push_back(c.name);
    scene::check_robot_surfaces(*scene, surfaces);

    World w;
    w.resources = robot;
    w.scene = scene;
    w.plant = std::make_unique<BulletPlant>(*robot, *scene, spec.sim, spec.joint_mode);
    if (spec.brain == BrainKind::Wholebody) {
      // defaults < the robot's controller: section < --controller FILE < flags
      const ResolvedController c =
          resolve_controller_config(spec.controller_sources, robot_file, spec.controller);
      w.brain = std::make_unique<WholebodyBrain>(*robot, scene, c.config);
    } else {
      w.brain = std::make_unique<HoldBrain>(scene, surfaces);
    }
    return w;
  };
}

}  // namespace corniche::core
