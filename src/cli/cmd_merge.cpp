// `vacts merge DIR... --out DIR`: joins shard tables into the table one process writes.
// Exit status: 0 merged, 1 some row of the merged table has status error, 2 bad input.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/merge.hpp"

namespace vacts::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
};

int run_merge(const MergeArgs& a) {
  try {
    std::vector<std::filesystem::path> dirs(a.dirs.begin(), a.dirs.end());
    const io::MergeReport r = io::merge_tables(dirs, a.out);
    std::cout << r.shards << " tables, " << r.counts.total() << " rows (ok " << r.counts.ok
              << ", infeasible " << r.counts.infeasible << ", error " << r.counts.error << ")"
              << (r.rows_written != r.rows ? ", " + std::to_string(r.rows_written) + " written"
                                           : std::string())
              << " -> " << (std::filesystem::path(a.out) / r.file).string() << '\n';
    return r.counts.error > 0 ? 1 : 0;
  } catch (const io::MergeError& e) {
    std::cerr << "vacts merge: " << e.what() << '\n';
    return 2;
  } catch (const io::IoError& e) {
    std::cerr << "vacts merge: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace

void add_merge(CLI::App& app, Run& run) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd = app.add_subcommand(
      "merge", "Join the tables of `vacts sweep --shard i/N` runs into one (see docs/sweep.md)");
  cmd->add_option("dirs", args->dirs, "Output folders of the shards")->required();
  cmd->add_option("--out", args->out, "Folder of the merged table")->required();
  cmd->callback([&run, args] { run = [args] { return run_merge(*args); }; });
}

}  // namespace vacts::cli
