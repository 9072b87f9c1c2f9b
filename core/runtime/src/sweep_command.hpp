#pragma once
// `furrow sweep SWEEP.toml [--out DIR] [--jobs N] [--shard I/N]` and
// `furrow sweep merge DIR... --out DIR` (docs/sweep.md).

namespace furrow::runtime {

/// argv[1] is "sweep"; returns the exit code (README's table).
int sweep_command(int argc, char** argv);

}  // namespace furrow::runtime
