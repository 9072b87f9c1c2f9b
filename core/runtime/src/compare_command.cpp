#include "compare_command.hpp"

#include <charconv>
#include <iostream>
#include <optional>
#include <set>

#include "furrow/runtime/cli.hpp"
#include "results_script.hpp"
#include "run_command.hpp"

namespace furrow::runtime {

namespace {

struct CompareArguments {
  std::vector<std::string> configs, run_directories, overrides;
  std::vector<std::uint64_t> seeds;
  std::string out, settle_s, error;
  bool svg = false;
};

bool parse_seeds(const std::string& text, std::vector<std::uint64_t>& seeds) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::uint64_t seed = 0;
    const auto [end, error] = std::from_chars(text.data() + start, text.data() + comma, seed);
    if (error != std::errc{} || end != text.data() + comma) return false;
    seeds.push_back(seed);
    start = comma + 1;
  }
  return !seeds.empty();
}

/// Options: --out DIR, --seeds A,B,..., --set K=V, --settle-s S, --svg; `--runs` makes the
/// positionals after it run directories (before it they are configs).
CompareArguments parse(const std::vector<std::string>& words) {
  CompareArguments parsed;
  bool runs = false;
  for (std::size_t i = 0; i < words.size() && parsed.error.empty(); ++i) {
    const std::string& word = words[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 < words.size()) return words[++i];
      parsed.error = word + " needs a value";
      return std::nullopt;
    };
    if (word == "--runs") {
      runs = true;
    } else if (word == "--svg") {
      parsed.svg = true;
    } else if (word == "--out" || word == "--set" || word == "--seeds" || word == "--settle-s") {
      const std::optional<std::string> given = value();
      if (!given) break;
      if (word == "--out") parsed.out = *given;
      if (word == "--set") parsed.overrides.push_back(*given);
      if (word == "--settle-s") parsed.settle_s = *given;
      if (word == "--seeds" && !parse_seeds(*given, parsed.seeds)) {
        parsed.error =
            "--seeds: expected comma-separated non-negative integers, got '" + *given + "'";
      }
    } else if (!word.empty() && word[0] == '-') {
      parsed.error = "unknown option " + word;
    } else {
      (runs ? parsed.run_directories : parsed.configs).push_back(word);
    }
  }
  return parsed;
}

int usage(const std::string& command, const std::string& message) {
  std::cerr << "furrow " << command << ": " << message << "\n(see furrow --help)\n";
  return kExitUsage;
}

/// Runs one config for one seed (or its own seed) into a fresh directory under out/runs.
int run_one(const CompareArguments& arguments, const std::string& config,
            std::optional<std::uint64_t> seed, std::set<std::string>& used,
            std::vector<std::string>& directories) {
  std::string name = std::filesystem::path(config).stem().string();
  if (seed) name += "_seed" + std::to_string(*seed);
  for (int copy = 2; !used.insert(name).second; ++copy) name += "_" + std::to_string(copy);
  RunCommandOptions options;
  options.config_path = config;
  options.output_directory = std::filesystem::path(arguments.out) / "runs" / name;
  options.overrides = arguments.overrides;
  if (seed) options.overrides.push_back("run.seed=" + std::to_string(*seed));
  options.overrides.push_back("run.progress=false");
  options.quiet = true;
  options.force = true;  // DIR/runs is the comparison's own: running it again replaces them.
  std::cerr << "furrow compare: running " << config
            << (seed ? " seed " + std::to_string(*seed) : "") << " -> "
            << options.output_directory.string() << "\n";
  const int code = run_command(options);
  // A run that ended early still wrote its summary and belongs in the comparison.
  if (code == kExitOk || code == kExitRuntimeFault || code == kExitInterrupted ||
      code == kExitSensorTimeout) {
    directories.push_back(options.output_directory.string());
    return kExitOk;
  }
  std::cerr << "furrow compare: " << config << " failed (exit code " << code << ")\n";
  return code;
}

}  // namespace

int compare_cli(const std::vector<std::string>& words) {
  const CompareArguments arguments = parse(words);
  if (!arguments.error.empty()) return usage("compare", arguments.error);
  if (arguments.out.empty()) return usage("compare", "needs --out DIR");
  if (arguments.configs.empty() && arguments.run_directories.empty()) {
    return usage("compare", "needs CONFIG... or --runs DIR...");
  }
  if (arguments.svg) return usage("compare", "unknown option --svg");
  std::vector<std::string> directories = arguments.run_directories;
  std::set<std::string> used;
  for (const auto& config : arguments.configs) {
    if (arguments.seeds.empty()) {
      if (int code = run_one(arguments, config, std::nullopt, used, directories)) return code;
    }
    for (std::uint64_t seed : arguments.seeds) {
      if (int code = run_one(arguments, config, seed, used, directories)) return code;
    }
  }
  std::vector<std::string> script_arguments = {"--out", arguments.out};
  if (!arguments.settle_s.empty()) {
    script_arguments.insert(script_arguments.end(), {"--settle-s", arguments.settle_s});
  }
  script_arguments.insert(script_arguments.end(), directories.begin(), directories.end());
  return run_results_script("compare", "furrow_compare.py", script_arguments);
}

int plot_runs(const std::vector<std::string>& run_directories, const std::filesystem::path& out,
              bool svg) {
  std::vector<std::string> script_arguments = {"--out", out.string()};
  if (svg) script_arguments.push_back("--svg");
  script_arguments.insert(script_arguments.end(), run_directories.begin(), run_directories.end());
  return run_results_script("plot", "furrow_plot.py", script_arguments);
}

int plot_cli(const std::vector<std::string>& words) {
  const CompareArguments arguments = parse(words);
  if (!arguments.error.empty()) return usage("plot", arguments.error);
  if (!arguments.overrides.empty() || !arguments.seeds.empty() || !arguments.settle_s.empty()) {
    return usage("plot", "takes RUN_DIR... --out DIR [--svg] only");
  }
  std::vector<std::string> directories = arguments.configs;
  directories.insert(directories.end(), arguments.run_directories.begin(),
                     arguments.run_directories.end());
  if (directories.empty()) return usage("plot", "needs at least one RUN_DIR");
  if (arguments.out.empty()) return usage("plot", "needs --out DIR");
  return plot_runs(directories, arguments.out, arguments.svg);
}

}  // namespace furrow::runtime
