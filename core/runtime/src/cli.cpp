#include "furrow/runtime/cli.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_command.hpp"
#include "compare_command.hpp"
#include "furrow/runtime/plugin_loader.hpp"
#include "furrow/runtime/run_assembly.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"

namespace furrow::runtime {

namespace {

constexpr const char* kUsage = R"(usage: furrow <command> [options]

commands:
  run CONFIG [--out DIR [--force]] [--set KEY=VALUE]... [--quiet] [--plot]
                        run the control loop; writes DIR/log.csv, DIR/summary.json and
                        DIR/config.toml. DIR must be new or empty (--force replaces a
                        previous run's files); without --out, the first free of
                        runs/<config name>, runs/<config name>-2, ...; --plot also draws
                        DIR/plots/fig4.png
  check CONFIG... [--set KEY=VALUE]...
                        validate configs (core tables, plugins, plugin parameters) and exit
  plugins [--path DIR]...
                        list the plugins found, where, with kind and version
  describe PLUGIN [--path DIR]...
                        document a plugin's parameters: type, default, range, unit, doc
  bench CONFIG... [--set KEY=VALUE]...
                        run each config in fast mode and print the paper's Table I
                        (preparation and feedback times per estimator and controller)
  compare CONFIG... [--seeds A,B,...] [--set KEY=VALUE]... --out DIR
  compare --runs RUN_DIR... --out DIR
                        the paper's tracking table and Table I, diagnostics, fallbacks,
                        estimation errors, side by side; printed and written to
                        DIR/compare.md and DIR/compare.json (runs go to DIR/runs/)
  plot RUN_DIR... --out DIR [--svg]
                        the paper's Fig. 4 (paths, errors, commands, traction), runs
                        overlaid; box plots per cell for a sweep directory
  sweep SWEEP [--out DIR] [--jobs N] [--shard I/N] [--check] [--no-progress]
                        run every cell (strategy x scenario x varied keys) of a sweep file
                        once per seed, N runs at once (default: the core count); writes
                        DIR/runs.csv, DIR/summary.json, DIR/summary.md (DIR defaults to
                        sweeps/<sweep name>); --shard runs the I-th of N shares of the runs
  sweep merge DIR... --out DIR
                        join the shards of one sweep into what the whole sweep writes

options:
  --set KEY=VALUE       override a config value, e.g. --set controller.horizon_s=2
  --help                this text
  --version             furrow's version

plugins are searched in a config's [plugins] search_paths, then FURROW_PLUGIN_PATH
(':'-separated), then <furrow>/../lib/furrow/plugins and the install prefix.

exit codes: 0 ok, 2 usage, 3 config, 4 plugin load, 5 plugin setup, 6 run-time fault,
7 interrupted (SIGINT/SIGTERM; safe stop sent, logs flushed), 8 sensor timeout
(no fresh hardware data for run.sensor_timeout_s; safe stop sent, logs flushed),
9 sweep finished but some of its runs failed (runs.csv's exit_status),
10 compare/plot: python3, matplotlib or their scripts missing, 11 compare/plot: a run
directory's file or column missing or malformed.
A non-empty --out without --force is a usage error; an output that cannot be written, or a
disk too small for the run's log, is a run-time fault, found before the first command.
)";

int usage_error(const std::string& message) {
  std::cerr << "furrow: " << message << "\n(see furrow --help)\n";
  return kExitUsage;
}

/// Collects `--set K=V` / `--set=K=V` and `--path D`; leaves positionals in order.
struct ParsedArguments {
  std::vector<std::string> positionals;
  std::vector<std::string> overrides;
  std::vector<std::filesystem::path> paths;
  std::filesystem::path output_directory;
  bool quiet = false;
  bool plot = false;
  bool force = false;
  std::string error;
};

ParsedArguments parse_arguments(int argc, char** argv, int first, bool allow_run_options) {
  ParsedArguments parsed;
  for (int i = first; i < argc; ++i) {
    const std::string argument = argv[i];
    auto value_of = [&](const std::string& flag) -> std::optional<std::string> {
      if (argument == flag) {
        if (i + 1 >= argc) {
          parsed.error = flag + " needs a value";
          return std::nullopt;
        }
        return std::string(argv[++i]);
      }
      if (argument.rfind(flag + "=", 0) == 0) return argument.substr(flag.size() + 1);
      return std::nullopt;
    };
    if (argument.rfind("--set", 0) == 0) {
      if (auto value = value_of("--set")) {
        parsed.overrides.push_back(*value);
        continue;
      }
    } else if (argument.rfind("--path", 0) == 0) {
      if (auto value = value_of("--path")) {
        parsed.paths.emplace_back(*value);
        continue;
      }
    } else if (allow_run_options && argument.rfind("--out", 0) == 0) {
      if (auto value = value_of("--out")) {
        parsed.output_directory = *value;
        continue;
      }
    } else if (allow_run_options && argument == "--quiet") {
      parsed.quiet = true;
      continue;
    } else if (allow_run_options && argument == "--plot") {
      parsed.plot = true;
      continue;
    } else if (allow_run_options && argument == "--force") {
      parsed.force = true;
      continue;
    } else if (!argument.empty() && argument[0] == '-') {
      parsed.error = "unknown option " + argument;
    } else {
      parsed.positionals.push_back(argument);
      continue;
    }
    if (parsed.error.empty()) parsed.error = "bad option " + argument;
    return parsed;
  }
  return parsed;
}

int check_command(const ParsedArguments& arguments) {
  if (arguments.positionals.empty()) return usage_error("check needs at least one CONFIG");
  int worst = kExitOk;
  for (const auto& config : arguments.positionals) {
    AssemblyResult result = assemble_run(config, arguments.overrides);
    if (result.assembled) {
      std::cout << config << ": ok (" << result.assembled->estimator.type << " + "
                << result.assembled->controller.type << " on " << result.assembled->hardware.type
                << ")\n";
      continue;
    }
    for (const auto& error : result.errors) std::cerr << error << "\n";
    std::cerr << config << ": " << result.errors.size()
              << (result.errors.size() == 1 ? " error" : " errors") << "\n";
    if (worst == kExitOk || result.exit_code == kExitConfig) worst = result.exit_code;
  }
  return worst;
}

int plugins_command(const ParsedArguments& arguments) {
  const PluginLoader loader = PluginLoader::standard(arguments.paths);
  std::vector<LoadError> rejected;
  const std::vector<PluginInfo> found = loader.discover(rejected);
  std::cout << std::left << std::setw(16) << "TYPE" << std::setw(12) << "KIND" << std::setw(10)
            << "VERSION"
            << "PATH\n";
  for (const auto& info : found) {
    std::cout << std::setw(16) << info.type_name << std::setw(12) << plugin_kind_name(info.kind)
              << std::setw(10) << info.version << info.path.string() << "\n      " << info.summary
              << "\n";
  }
  // A library named like a plugin that cannot be used is listed with why, not left out.
  if (!rejected.empty()) std::cout << "\nnot loadable:\n";
  for (const LoadError& error : rejected) {
    std::cout << "  " << error.message << " [" << load_error_kind_name(error.kind) << "]\n";
  }
  std::cout << "\nsearched:";
  for (const auto& path : loader.search_paths()) std::cout << "\n  " << path.string();
  std::cout << "\n";
  return kExitOk;
}

std::string range_text(const ParameterSpec& spec) {
  std::ostringstream text;
  if (!spec.choices.empty()) {
    for (std::size_t i = 0; i < spec.choices.size(); ++i) {
      text << (i ? " | " : "") << spec.choices[i];
    }
    return text.str();
  }
  if (!spec.minimum && !spec.maximum) return "";
  // An integer parameter's bounds are whole numbers: "[1, 200]", not "[1.0, 200.0]".
  auto bound = [&spec](double value) {
    return spec.type == ParameterType::integer
               ? to_toml_text(ParameterValue(static_cast<std::int64_t>(value)))
               : to_toml_text(ParameterValue(value));
  };
  text << "[" << (spec.minimum ? bound(*spec.minimum) : "-inf") << ", "
       << (spec.maximum ? bound(*spec.maximum) : "inf") << "]";
  if (spec.array_size) text << " x" << *spec.array_size;
  return text.str();
}

void describe_schema(std::ostream& out, const ParameterSchema& schema, const std::string& prefix) {
  for (const auto& spec : schema.specs()) {
    out << "  " << prefix << spec.key << "  (" << parameter_type_name(spec.type);
    if (!spec.unit.empty()) out << ", " << spec.unit;
    out << ")\n";
    out << "      default: "
        << (spec.default_value ? to_toml_text(*spec.default_value) : std::string("required"));
    const std::string range = range_text(spec);
    if (!range.empty()) out << "    range: " << range;
    out << "\n      " << spec.doc << "\n";
    if (spec.element_schema) describe_schema(out, *spec.element_schema, prefix + spec.key + "[].");
  }
}

int describe_command(const ParsedArguments& arguments) {
  if (arguments.positionals.size() != 1) return usage_error("describe needs one PLUGIN");
  const PluginLoader loader = PluginLoader::standard(arguments.paths);
  auto opened = loader.open(arguments.positionals.front());
  if (!opened) {
    std::cerr << "furrow: " << opened.error().message << "\n";
    return kExitPluginLoad;
  }
  const PluginDescriptor& descriptor = opened.value()->descriptor();
  std::cout << descriptor.type_name << " " << descriptor.version << " ("
            << plugin_kind_name(descriptor.kind) << ")\n  " << descriptor.summary << "\n  "
            << opened.value()->path().string() << "\n\nparameters (["
            << plugin_kind_name(descriptor.kind) << "] table; type = \"" << descriptor.type_name
            << "\"):\n";
  describe_schema(std::cout, opened.value()->schema(), "");
  return kExitOk;
}

}  // namespace

int run_cli(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  if (command == "--version") {
    std::cout << "furrow " << FURROW_VERSION << " (" << kAbiFingerprint << ")\n";
    return kExitOk;
  }
  if (command == "compare" || command == "plot") {
    const std::vector<std::string> rest(argv + 2, argv + argc);
    try {
      return command == "compare" ? compare_cli(rest) : plot_cli(rest);
    } catch (const std::exception& error) {
      std::cerr << "furrow: internal error: " << error.what() << "\n";
      return kExitRuntimeFault;
    }
  }
  if (command == "sweep") {
    try {
      return sweep_command(argc, argv);
    } catch (const std::exception& error) {
      std::cerr << "furrow: internal error: " << error.what() << "\n";
      return kExitRuntimeFault;
    }
  }
  const bool is_run = command == "run";
  ParsedArguments arguments = parse_arguments(argc, argv, 2, is_run);
  if (!arguments.error.empty()) return usage_error(arguments.error);
  try {
    if (is_run) {
      if (arguments.positionals.size() != 1) return usage_error("run needs exactly one CONFIG");
      RunCommandOptions options;
      options.config_path = arguments.positionals.front();
      options.output_directory = arguments.output_directory;
      options.overrides = arguments.overrides;
      options.quiet = arguments.quiet;
      options.plot = arguments.plot;
      options.force = arguments.force;
      return run_command(options);
    }
    if (command == "check") return check_command(arguments);
    if (command == "plugins") return plugins_command(arguments);
    if (command == "describe") return describe_command(arguments);
    if (command == "bench") {
      if (arguments.positionals.empty()) return usage_error("bench needs at least one CONFIG");
      return bench_command(arguments.positionals, arguments.overrides);
    }
  } catch (const std::exception& error) {
    std::cerr << "furrow: internal error: " << error.what() << "\n";
    return kExitRuntimeFault;
  }
  return usage_error("unknown command '" + command + "'");
}

}  // namespace furrow::runtime
