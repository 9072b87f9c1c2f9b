#include "furrow/sim/sim_config.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <variant>

#include "fault_config.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "settings_reader.hpp"

namespace furrow::sim {

using detail::SettingsReader;
using runtime::choice_spec;
using runtime::integer_spec;
using runtime::ParameterSchema;
using runtime::ParameterSet;
using runtime::ParameterSpec;
using runtime::ParameterType;
using runtime::ParameterValue;
using runtime::real_spec;
using runtime::Status;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kLargestSeed = 9007199254740992.0;  // 2^53: exact in a double range bound.

ParameterSpec traction_value_spec(const char* key, const char* doc) {
  return {.key = key,
          .type = ParameterType::real,
          .minimum = 0.0,
          .maximum = 1.0,
          .unit = "",
          .doc = doc};
}

std::shared_ptr<const ParameterSchema> step_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  schema->add({.key = "start_s",
               .type = ParameterType::real,
               .minimum = 0.0,
               .unit = "s",
               .doc = "Time from which this traction holds (until the next step)."});
  schema->add(traction_value_spec("mu", "Longitudinal traction from start_s on."));
  schema->add(traction_value_spec("kappa", "Tractor side-slip traction from start_s on."));
  schema->add(traction_value_spec("eta", "Trailer side-slip traction from start_s on."));
  return schema;
}

ParameterSpec patch_coordinate_spec(const char* key, const char* doc) {
  return {.key = key,
          .type = ParameterType::real,
          .default_value = ParameterValue{0.0},
          .minimum = -1e6,
          .maximum = 1e6,
          .unit = "m",
          .doc = doc};
}

std::shared_ptr<const ParameterSchema> patch_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  schema->add({.key = "shape",
               .type = ParameterType::string,
               .default_value = ParameterValue{std::string("rectangle")},
               .choices = {"rectangle", "circle"},
               .unit = "",
               .doc = "rectangle uses x_min_m..y_max_m; circle uses center_x_m, center_y_m, "
                      "radius_m."});
  schema->add(patch_coordinate_spec("x_min_m", "Rectangle: smallest x."));
  schema->add(patch_coordinate_spec("x_max_m", "Rectangle: largest x (> x_min_m)."));
  schema->add(patch_coordinate_spec("y_min_m", "Rectangle: smallest y."));
  schema->add(patch_coordinate_spec("y_max_m", "Rectangle: largest y (> y_min_m)."));
  schema->add(patch_coordinate_spec("center_x_m", "Circle: centre x."));
  schema->add(patch_coordinate_spec("center_y_m", "Circle: centre y."));
  schema->add({.key = "radius_m",
               .type = ParameterType::real,
               .default_value = ParameterValue{0.0},
               .minimum = 0.0,
               .maximum = 1e6,
               .unit = "m",
               .doc = "Circle: radius (> 0)."});
  schema->add(traction_value_spec("mu", "Longitudinal traction on the patch."));
  schema->add(traction_value_spec("kappa", "Tractor side-slip traction on the patch."));
  schema->add(traction_value_spec("eta", "Trailer side-slip traction on the patch."));
  return schema;
}

std::shared_ptr<const ParameterSchema> window_schema(bool with_offset) {
  auto schema = std::make_shared<ParameterSchema>();
  add_window_specs(*schema);
  if (with_offset) {
    schema->add({.key = "offset_m",
                 .type = ParameterType::real,
                 .minimum = -1e6,
                 .maximum = 1e6,
                 .unit = "m",
                 .doc = "Added to x^t, y^t, x^i and y^i while the burst lasts."});
  }
  return schema;
}

void add_actuator_specs(ParameterSchema& schema, const std::string& prefix, const char* what,
                        const ActuatorLimits& defaults, bool angle) {
  const std::string unit = angle ? "rad" : "%";
  schema.add(real_spec(prefix + ".time_constant_s", defaults.time_constant_s, {1e-3, 60.0}, "s",
                       std::string("First-order lag of the ") + what + " (>= step_s)."));
  schema.add(real_spec(prefix + (angle ? ".rate_limit_rad_per_s" : ".rate_limit_pct_per_s"),
                       defaults.rate_limit_per_s, {1e-6, angle ? 100.0 : 10000.0}, unit + "/s",
                       std::string("Fastest the ") + what + " moves."));
  if (angle) {
    schema.add(real_spec(prefix + ".limit_rad", defaults.maximum, {1e-3, 1.5}, "rad",
                         std::string("Saturation of the ") + what + ": +-limit_rad."));
  }
}

Traction read_traction(SettingsReader& reader) {
  return {reader.real("mu"), reader.real("kappa"), reader.real("eta")};
}

ActuatorLimits read_steering(SettingsReader& reader, const std::string& prefix) {
  const double limit = reader.real(prefix + ".limit_rad");
  return {reader.real(prefix + ".time_constant_s"), reader.real(prefix + ".rate_limit_rad_per_s"),
          -limit, limit};
}

}  // namespace

ParameterSchema sim_parameter_schema() {
  const ActuatorSettings actuator_defaults{};
  const NoiseSigmas noise_defaults{};
  ParameterSchema schema;
  schema.add(integer_spec("seed", -1, {-1.0, kLargestSeed},
                          "Seed of the sensor noise; -1 uses the run seed."));
  schema.add(real_spec("step_s", 0.01, {1e-4, 0.1}, "s", "RK4 integration step of the plant."));
  schema.add(real_spec("initial_offset_lateral_m", 0.0, {-100.0, 100.0}, "m",
                       "Start this far left (+) of the reference's first tractor position."));
  schema.add(real_spec("initial_heading_offset_rad", 0.0, {-kPi, kPi}, "rad",
                       "Added to the reference's first tractor yaw (trailer aligned behind)."));
  schema.add(real_spec("initial_speed_mps", 0.0, {0.0, 10.0}, "m/s",
                       "Initial wheel speed; the hydrostat starts where it holds this speed."));

  add_actuator_specs(schema, "actuators.tractor_steering", "tractor steering",
                     actuator_defaults.tractor_steering, true);
  add_actuator_specs(schema, "actuators.trailer_steering", "trailer steering",
                     actuator_defaults.trailer_steering, true);
  add_actuator_specs(schema, "actuators.hydrostat", "hydrostat (clamped to 0..100 %)",
                     actuator_defaults.hydrostat, false);

  schema.add(
      choice_spec("traction.mode", "constant", {"constant", "steps", "patches"},
                  "constant: traction.mu/kappa/eta; steps: over time; patches: over space."));
  for (const auto& [key, doc] :
       {std::pair{"traction.mu", "Longitudinal traction (constant, before steps, off patches)."},
        std::pair{"traction.kappa", "Tractor side-slip traction (likewise)."},
        std::pair{"traction.eta", "Trailer side-slip traction (likewise)."}}) {
    schema.add(real_spec(key, 1.0, {0.0, 1.0}, "", doc));
  }
  schema.add({.key = "traction.steps",
              .type = ParameterType::table_array,
              .default_value = ParameterValue{std::vector<ParameterSet>{}},
              .unit = "",
              .doc = "Mode steps: {start_s, mu, kappa, eta}, start_s strictly increasing.",
              .element_schema = step_schema()});
  schema.add({.key = "traction.patches",
              .type = ParameterType::table_array,
              .default_value = ParameterValue{std::vector<ParameterSet>{}},
              .unit = "",
              .doc = "Mode patches: wet ground under the tractor; later patches lie on top.",
              .element_schema = patch_schema()});
  schema.add(real_spec("traction.patch_transition_m", 1.0, {0.0, 100.0}, "m",
                       "Smoothstep band outside each patch's edge; 0 gives a hard edge."));

  const std::pair<const char*, double> noise_keys[] = {
      {"noise.position_m", noise_defaults.position_m},
      {"noise.speed_mps", noise_defaults.speed_mps},
      {"noise.tractor_steering_rad", noise_defaults.tractor_steering_rad},
      {"noise.trailer_steering_rad", noise_defaults.trailer_steering_rad},
      {"noise.hydrostat_pct", noise_defaults.hydrostat_pct},
      {"noise.drawbar_angle_rad", noise_defaults.drawbar_angle_rad}};
  const char* noise_units[] = {"m", "m/s", "rad", "rad", "%", "rad"};
  const char* noise_docs[] = {"Std. dev. of each GNSS coordinate (x^t, y^t, x^i, y^i).",
                              "Std. dev. of the measured wheel speed.",
                              "Std. dev. of the measured tractor steering angle.",
                              "Std. dev. of the measured trailer steering angle.",
                              "Std. dev. of the measured hydrostat position.",
                              "Std. dev. of the measured drawbar angle beta."};
  for (std::size_t j = 0; j < std::size(noise_keys); ++j) {
    schema.add(real_spec(noise_keys[j].first, noise_keys[j].second, {0.0, j == 4 ? 100.0 : 10.0},
                         noise_units[j], std::string(noise_docs[j]) + " 0 disables."));
  }

  schema.add({.key = "gnss.dropouts",
              .type = ParameterType::table_array,
              .default_value = ParameterValue{std::vector<ParameterSet>{}},
              .unit = "",
              .doc = "Windows {start_s, duration_s} without a GNSS fix (positions invalid).",
              .element_schema = window_schema(false)});
  schema.add({.key = "gnss.outliers",
              .type = ParameterType::table_array,
              .default_value = ParameterValue{std::vector<ParameterSet>{}},
              .unit = "",
              .doc = "Bursts {start_s, duration_s, offset_m} of offset GNSS fixes.",
              .element_schema = window_schema(true)});
  add_fault_specs(schema);
  return schema;
}

std::vector<runtime::ParameterIssue> sim_settings_issues(const ParameterSet& parameters,
                                                         SimSettings& settings) {
  const ParameterSchema schema = sim_parameter_schema();
  // The relations below read a set that passed its schema.
  std::vector<runtime::ParameterIssue> errors = runtime::parameter_issues(schema, parameters);
  if (!errors.empty()) return errors;
  SettingsReader reader(parameters, schema, "", errors);

  const std::int64_t seed = reader.integer("seed");
  settings.seed =
      seed >= 0 ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(seed)) : std::nullopt;
  settings.step_s = reader.real("step_s");
  settings.initial_offset_lateral_m = reader.real("initial_offset_lateral_m");
  settings.initial_heading_offset_rad = reader.real("initial_heading_offset_rad");
  settings.initial_speed_mps = reader.real("initial_speed_mps");

  settings.actuators.tractor_steering = read_steering(reader, "actuators.tractor_steering");
  settings.actuators.trailer_steering = read_steering(reader, "actuators.trailer_steering");
  settings.actuators.hydrostat = {reader.real("actuators.hydrostat.time_constant_s"),
                                  reader.real("actuators.hydrostat.rate_limit_pct_per_s"), 0.0,
                                  100.0};
  for (const auto& [key, limits] :
       {std::pair{"actuators.tractor_steering.time_constant_s",
                  settings.actuators.tractor_steering},
        std::pair{"actuators.trailer_steering.time_constant_s",
                  settings.actuators.trailer_steering},
        std::pair{"actuators.hydrostat.time_constant_s", settings.actuators.hydrostat}}) {
    // RK4 on a lag faster than its step would be inaccurate (and unstable past 2.8 steps).
    if (limits.time_constant_s < settings.step_s) {
      std::ostringstream message;
      message << limits.time_constant_s << " must be at least step_s (" << settings.step_s << ")";
      reader.error(key, message.str());
    }
  }

  TractionProfileSettings& traction = settings.traction;
  const std::string mode = reader.string("traction.mode");
  traction.mode = mode == "steps"     ? TractionMode::steps
                  : mode == "patches" ? TractionMode::patches
                                      : TractionMode::constant;
  traction.base = {reader.real("traction.mu"), reader.real("traction.kappa"),
                   reader.real("traction.eta")};
  traction.patch_transition_m = reader.real("traction.patch_transition_m");

  traction.steps.clear();
  const auto& steps = reader.tables("traction.steps");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    SettingsReader element = reader.element("traction.steps", steps[k], k);
    TractionStep step{element.real("start_s"), read_traction(element)};
    if (!traction.steps.empty() && step.start_s <= traction.steps.back().start_s) {
      element.error("start_s", "must be later than the previous step's start_s");
    }
    traction.steps.push_back(step);
  }

  traction.patches.clear();
  const auto& patches = reader.tables("traction.patches");
  for (std::size_t k = 0; k < patches.size(); ++k) {
    SettingsReader element = reader.element("traction.patches", patches[k], k);
    TractionPatch patch;
    patch.shape = element.string("shape") == "circle" ? TractionPatch::Shape::circle
                                                      : TractionPatch::Shape::rectangle;
    patch.x_min_m = element.real("x_min_m");
    patch.x_max_m = element.real("x_max_m");
    patch.y_min_m = element.real("y_min_m");
    patch.y_max_m = element.real("y_max_m");
    patch.center_x_m = element.real("center_x_m");
    patch.center_y_m = element.real("center_y_m");
    patch.radius_m = element.real("radius_m");
    patch.values = read_traction(element);
    if (patch.shape == TractionPatch::Shape::circle) {
      if (!(patch.radius_m > 0.0)) element.error("radius_m", "a circle needs radius_m > 0");
    } else {
      if (!(patch.x_max_m > patch.x_min_m)) {
        element.error("x_max_m", "a rectangle needs x_max_m > x_min_m");
      }
      if (!(patch.y_max_m > patch.y_min_m)) {
        element.error("y_max_m", "a rectangle needs y_max_m > y_min_m");
      }
    }
    traction.patches.push_back(patch);
  }

  if (traction.mode == TractionMode::steps && traction.steps.empty()) {
    reader.error("traction.steps", "traction.mode is \"steps\" but no step is given");
  }
  if (traction.mode == TractionMode::patches && traction.patches.empty()) {
    reader.error("traction.patches", "traction.mode is \"patches\" but no patch is given");
  }
  if (traction.mode != TractionMode::steps && !traction.steps.empty()) {
    reader.error("traction.steps", "given but traction.mode is \"" + mode + "\"");
  }
  if (traction.mode != TractionMode::patches && !traction.patches.empty()) {
    reader.error("traction.patches", "given but traction.mode is \"" + mode + "\"");
  }

  NoiseSigmas& noise = settings.noise;
  noise.position_m = reader.real("noise.position_m");
  noise.speed_mps = reader.real("noise.speed_mps");
  noise.tractor_steering_rad = reader.real("noise.tractor_steering_rad");
  noise.trailer_steering_rad = reader.real("noise.trailer_steering_rad");
  noise.hydrostat_pct = reader.real("noise.hydrostat_pct");
  noise.drawbar_angle_rad = reader.real("noise.drawbar_angle_rad");

  settings.gnss_dropouts.clear();
  const auto& dropouts = reader.tables("gnss.dropouts");
  for (std::size_t k = 0; k < dropouts.size(); ++k) {
    SettingsReader element = reader.element("gnss.dropouts", dropouts[k], k);
    settings.gnss_dropouts.push_back({element.real("start_s"), element.real("duration_s")});
  }
  settings.gnss_outliers.clear();
  const auto& outliers = reader.tables("gnss.outliers");
  for (std::size_t k = 0; k < outliers.size(); ++k) {
    SettingsReader element = reader.element("gnss.outliers", outliers[k], k);
    settings.gnss_outliers.push_back(
        {{element.real("start_s"), element.real("duration_s")}, element.real("offset_m")});
  }

  read_fault_settings(reader, settings.faults);

  return errors;
}

Status read_sim_settings(const ParameterSet& parameters, SimSettings& settings) {
  const std::vector<runtime::ParameterIssue> issues = sim_settings_issues(parameters, settings);
  if (issues.empty()) return Status::ok();
  std::string message;
  for (const runtime::ParameterIssue& issue : issues) {
    message += (message.empty() ? "" : "; ") + issue.key + ": " + issue.message;
  }
  return Status::error(message);
}

}  // namespace furrow::sim
