// Builds the immutable Model from a URDF file (urdfdom).
//
// Handling, documented so that nothing goes silently wrong:
// - The root link becomes a floating base (the URDF carries no world joint). `floating` and
//   `planar` joints elsewhere are rejected.
// - Fixed joints merge the child link into the parent body: inertias are summed exactly, the
//   geometry is re-placed in the body frame, and the link stays an operational frame.
// - Mimic joints are locked at their position for the master at 0 (their offset), merged like
//   fixed joints, and a warning is recorded in Model::warnings. Joints listed in
//   UrdfOptions::locked_joints are locked the same way at the given position.
// - A link without <inertial> is massless (fine for sensor frames merged into a body). Errors
//   (ModelError naming the file, link or joint) for: a parse failure, a non-finite number, a
//   negative mass, a rotational inertia that is not positive semidefinite or breaks the
//   triangle inequality, a zero joint axis, lower > upper, a root body without mass, a moving
//   body whose subtree has no mass, an unknown mimic master or override name, a mesh whose
//   package or file cannot be found.
// - A revolute/prismatic joint with effort or velocity 0 (unset in the URDF) is unbounded in
//   that quantity, with a warning. Continuous joints have one coordinate (the angle).
// - Mesh filenames: `package://pkg/rest` is looked up in UrdfOptions::package_dirs (a dir D
//   matches when D/pkg/rest exists, or when D is the package itself: its package.xml names pkg
//   or its directory name is pkg), then in the ancestors of the URDF file; `file://` is an
//   absolute path; anything else is relative to the URDF directory.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/model/model.hpp"

namespace corniche::model {

/// Raised at setup when a URDF or robot description cannot give a correct model.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An operational frame to add to the model, placed relative to an existing frame.
struct ExtraFrame {
  std::string name;
  std::string parent;  ///< a URDF link name or an earlier extra frame
  SE3 X_parent_frame;  ///< placement in the parent frame
};

/// Options of loadUrdf().
struct UrdfOptions {
  std::vector<std::string> package_dirs;          ///< search path for package:// URIs
  bool check_mesh_files = true;                   ///< error when a mesh file does not exist
  std::vector<ExtraFrame> extra_frames;           ///< frames to add (contact surfaces, tools)
  std::map<std::string, double> locked_joints;    ///< joint name -> position to freeze it at
  std::map<std::string, double> effort_limits;    ///< joint name -> effort limit override
  std::map<std::string, double> velocity_limits;  ///< joint name -> velocity limit override
  std::map<std::string, double> armature;         ///< joint name -> rotor inertia (kg m^2)
};

/// Loads the URDF at `path` into a Model; throws ModelError with the file and reason.
Model loadUrdf(const std::string& path, const UrdfOptions& options = {});

/// Resolves a URDF mesh filename; returns "" when it cannot be found (see the header comment).
std::string resolveMeshPath(const std::string& uri, const std::string& urdf_dir,
                            const std::vector<std::string>& package_dirs);

}  // namespace corniche::model
