#include "support/process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace vacts::testing {

namespace fs = std::filesystem;

pid_t spawn_program(const std::vector<std::string>& args, const Redirect& io, bool search_path,
                    const std::vector<std::string>& extra_env) {
  std::vector<std::string> all = args;  // posix_spawn wants mutable strings
  std::vector<char*> argv;
  argv.reserve(all.size() + 1);
  for (std::string& a : all)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> added = extra_env;
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e)
    envp.push_back(*e);
  for (std::string& e : added)
    envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!io.out.empty())
    posix_spawn_file_actions_addopen(&fa, 1, io.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!io.err.empty())
    posix_spawn_file_actions_addopen(&fa, 2, io.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = search_path ? posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), envp.data())
                             : posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(rc, 0) << "cannot start " << args.front();
  return rc == 0 ? pid : -1;
}

pid_t spawn_vacts(const std::vector<std::string>& args, const fs::path& dir,
                  const std::vector<std::string>& extra_env) {
  std::vector<std::string> all = {VACTS_EXECUTABLE};
  all.insert(all.end(), args.begin(), args.end());
  return spawn_program(all, {dir / "stdout.txt", dir / "stderr.txt"}, false, extra_env);
}

pid_t spawn_slow_vacts(const std::vector<std::string>& args, const fs::path& dir,
                       double chunk_delay_ms) {
  return spawn_vacts(args, dir, {"VACTS_TEST_CHUNK_DELAY_MS=" + std::to_string(chunk_delay_ms)});
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (pid <= 0 || ::waitpid(pid, &status, 0) != pid) return -1;
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

int run_vacts(const std::vector<std::string>& args, const fs::path& dir) {
  return wait_exit(spawn_vacts(args, dir));
}

std::uint64_t wait_for_checkpoint(const fs::path& out, std::uint64_t rows) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      const auto j = nlohmann::json::parse(read_text(out / "results.checkpoint.json"));
      const std::uint64_t done = j.at("rows_done").get<std::uint64_t>();
      if (done >= rows) return done;
    } catch (const std::exception&) {
      // not written yet, or being replaced: try again
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return 0;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path write_study(const fs::path& dir, const std::string& text) {
  fs::path p = dir / "study.yaml";
  std::ofstream(p) << text;
  return p;
}

std::vector<std::string> csv_fields(std::string_view line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        f.back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        f.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

fs::path fresh_dir(const std::string& prefix, const std::string& name) {
  fs::path d = fs::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace vacts::testing
