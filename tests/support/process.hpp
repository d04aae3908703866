#pragma once
// Running the real `vacts` program (VACTS_EXECUTABLE) and other programs from tests: start with
// output redirected to files, wait for the exit status, watch a sweep's checkpoint, and the small
// file helpers that go with them (fresh folders, whole-file reads).

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vacts::testing {

/// Where a started program's standard output and error go: a file each (created or truncated),
/// or the test's own when the path is empty.
struct Redirect {
  std::filesystem::path out;
  std::filesystem::path err;
};

/// Starts argv[0] with arguments argv (argv[0] a path, or with `search_path` a name looked up in
/// PATH), in the test's environment plus `extra_env` ("NAME=value" entries). Returns its pid; a
/// failure to start is a test failure and returns -1.
pid_t spawn_program(const std::vector<std::string>& argv, const Redirect& io = {},
                    bool search_path = false, const std::vector<std::string>& extra_env = {});

/// Starts `vacts args...` with stdout and stderr into dir/stdout.txt and dir/stderr.txt, in the
/// test's environment plus `extra_env` ("NAME=value" entries).
pid_t spawn_vacts(const std::vector<std::string>& args, const std::filesystem::path& dir,
                  const std::vector<std::string>& extra_env = {});

/// spawn_vacts for a sweep that a test interrupts: every chunk of rows pauses `chunk_delay_ms`
/// (VACTS_TEST_CHUNK_DELAY_MS, docs/reliability.md), so the run lasts about
/// chunks x delay / threads however fast the machine, and a signal sent after a checkpoint
/// lands mid-run. The table is the same as without the pause.
pid_t spawn_slow_vacts(const std::vector<std::string>& args, const std::filesystem::path& dir,
                       double chunk_delay_ms);

/// Waits for `pid`: its exit status, 128 + the signal for a process killed by one, -1 when
/// waitpid fails (e.g. pid -1 from a failed start).
int wait_exit(pid_t pid);

/// spawn_vacts then wait_exit.
int run_vacts(const std::vector<std::string>& args, const std::filesystem::path& dir);

/// Polls out/results.checkpoint.json (every 2 ms) until the sweep writing into `out` has
/// checkpointed at least `rows` rows; returns the rows recorded, or 0 after 60 s without.
std::uint64_t wait_for_checkpoint(const std::filesystem::path& out, std::uint64_t rows);

/// The bytes of file `p` ("" when it cannot be read).
std::string read_text(const std::filesystem::path& p);

/// Writes `text` to dir/study.yaml and returns that path.
std::filesystem::path write_study(const std::filesystem::path& dir, const std::string& text);

/// The RFC 4180 fields of one CSV line (a quoted field may hold commas and doubled quotes).
std::vector<std::string> csv_fields(std::string_view line);

/// The lines of `text`, without their newlines.
std::vector<std::string> lines_of(const std::string& text);

/// An empty folder <temp>/<prefix>_<pid>_<name>, removed first if it exists (unique per test
/// process, so parallel CTest runs do not collide).
std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name);

}  // namespace vacts::testing
