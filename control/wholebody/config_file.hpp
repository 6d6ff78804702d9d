// The controller configuration file: a YAML image of ControllerConfig (config.hpp) read over a
// base configuration (every key optional, every value checked), and the writer of the full
// commented file. One table of fields (config_file.cpp) drives the reader, the writer, the
// checks and anything that lists the configuration (the server's report). Setup code only.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include "control/wholebody/config.hpp"

namespace corniche::wholebody {

/// A configuration error: `file` (or the origin of the text), the key path
/// (`weights.momentum_xy`, `<root>`, `<file>`) and the reason; what() is "file: key: reason".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, key_, reason_;
};

/// A writable reference to one field of a ControllerConfig.
using FieldRef = std::variant<double*, int*, bool*>;
/// The value of one field.
using FieldValue = std::variant<double, int, bool>;

/// The values a numeric field accepts: min ≤ v ≤ max (min < v when min_open). Integers are
/// whole numbers in the same interval. Unused for booleans.
struct FieldRange {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;
  /// "[0, inf)", "(0, 1]", "integer in [1, 100]"; `integer` selects the wording.
  std::string describe(bool integer) const;
};

/// One configurable field of ControllerConfig: its key in the file, where it lives, its range
/// and a one-line description (the writer's comment).
struct ConfigField {
  std::string_view group;  ///< "" for the top level, else "weights", "gains", "dampers", "machine"
  std::string_view key;    ///< key inside its group
  FieldRef (*ref)(ControllerConfig&);  ///< the member in a configuration
  FieldRange range;
  std::string_view doc;

  /// The key path in the file, e.g. "weights.momentum_xy".
  std::string path() const;
  /// The field's value in `c`.
  FieldValue value(const ControllerConfig& c) const;
};

/// One group of the file (a nested struct of ControllerConfig) and its comment.
struct ConfigGroup {
  std::string_view key;  ///< "" for the top-level fields
  std::string_view doc;
};

/// Every configurable field, in the order of config.hpp (groups in controller_config_groups()
/// order). ControllerConfig::physics_dt is not among them: it is the simulator's step.
std::span<const ConfigField> controller_config_fields();

/// The groups, top level first.
std::span<const ConfigGroup> controller_config_groups();

/// `base` with the keys of the YAML text `yaml` applied (keys absent keep base's values; an
/// empty document changes nothing). `origin` names the text in errors (a file name); `prefix`
/// is the key path of the text's root inside its file ("" for a controller file, "controller"
/// for a robot description's section). Throws ConfigError on a YAML syntax error, an unknown
/// key, a wrong type, a non-finite or out-of-range value, or a failed check_controller_config.
ControllerConfig parse_controller_config(std::string_view yaml, const std::string& origin,
                                         const ControllerConfig& base = {},
                                         const std::string& prefix = "");

/// parse_controller_config of the file's content; ConfigError(file, "<file>", ...) when it
/// cannot be read.
ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const ControllerConfig& base = {});

/// The map under the top-level key `section` of a larger YAML file (a robot description's
/// `controller:`) applied over `base` as parse_controller_config does, keys named
/// `<section>.<path>` in errors; nullopt when the file has no such key.
std::optional<ControllerConfig> load_controller_section(const std::filesystem::path& file,
                                                        const std::string& section,
                                                        const ControllerConfig& base);

/// Throws ConfigError(origin, key, reason) on the first field out of its range or a violated
/// relation between fields (a damper's safety distance inside its interval, the whole-body
/// period not longer than the preview's).
void check_controller_config(const ControllerConfig& c, const std::string& origin);

/// The full controller file of `c`: every field, grouped and commented as config.hpp, with its
/// range; parse_controller_config of it gives back `c` exactly (doubles written to round-trip).
std::string write_controller_config(const ControllerConfig& c);

}  // namespace corniche::wholebody
