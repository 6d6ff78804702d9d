// The adapter from (robot model, scene, snapshot) to a DrawList: terrain and objects of the
// scene, the robot's visual geometry at the snapshot's link poses, stance footprints, measured
// contact forces as arrows and the preview's planned CoM trajectory.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "control/model/robot_description.hpp"
#include "server/core/snapshot.hpp"
#include "server/render/draw_list.hpp"

namespace corniche::render {

/// How the scene is drawn.
struct SceneStyle {
  float force_scale = 0.001f;              ///< arrow length per newton of contact force, m/N
  Color robot{0.62f, 0.66f, 0.74f, 1.0f};  ///< links without a URDF colour
  Color terrain{0.80f, 0.74f, 0.62f, 1.0f};
  Color ground{0.78f, 0.80f, 0.82f, 1.0f};
  Color object{0.90f, 0.55f, 0.15f, 1.0f};
  Color footprint_active{0.15f, 0.75f, 0.30f, 0.75f};
  Color footprint_future{0.20f, 0.45f, 0.90f, 0.45f};
  Color force{0.90f, 0.15f, 0.10f, 1.0f};
  Color com_plan{0.10f, 0.35f, 0.95f, 1.0f};
  Color com{0.95f, 0.85f, 0.10f, 1.0f};
};

/// Builds DrawLists for one robot. Meshes are loaded once, here; the renderer uploads them
/// once into buffer objects. Not thread-safe: use it from the render thread.
class SceneDrawer {
 public:
  /// Prepares the robot's visuals (throws MeshError if a mesh file cannot be read); a null
  /// robot draws a placeholder box at the base pose.
  explicit SceneDrawer(std::shared_ptr<const model::RobotDescription> robot, SceneStyle style = {});

  /// Fills `out` (appending) with everything snapshot `s` shows.
  void fill(const core::Snapshot& s, DrawList& out);

 private:
  struct Visual {
    std::string link;  // URDF link whose pose carries it (the body's first link)
    Shape shape;       // kind, size, colour, mesh; X_world_shape holds X_link_shape
  };
  struct Surface {
    std::string link;
    Eigen::Isometry3f X_link_surface = Eigen::Isometry3f::Identity();
    Eigen::Vector2f size = Eigen::Vector2f(0.2f, 0.1f);  // polygon extents
    Eigen::Vector2f centre = Eigen::Vector2f::Zero();    // polygon centre in the frame
  };

  const Eigen::Isometry3f* link_pose(const core::Snapshot& s, const std::string& link);

  std::shared_ptr<const model::RobotDescription> robot_;
  SceneStyle style_;
  std::vector<Visual> visuals_;
  std::unordered_map<std::string, Surface> surfaces_;  // by robot surface name
  // Link name -> index into snapshot.link_poses, rebuilt when the layout changes.
  const core::RobotLayout* layout_ = nullptr;
  std::unordered_map<std::string, std::size_t> link_index_;
  std::vector<Eigen::Isometry3f> link_poses_;
};

/// The world isometry of a scene pose, in float.
Eigen::Isometry3f to_isometry(const scene::Pose& p);

}  // namespace corniche::render
