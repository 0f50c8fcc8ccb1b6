// Shared-object target: objects from the pipeline, linked by the system compiler driver (a link
// step only: no source is compiled). The .so carries its descriptor, so it needs no polyc to run.
#include "compiler/codegen/codegen.h"
#include "compiler/codegen/pipeline.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace polyc::codegen {

namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "polyc-XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
      throw CodegenError("cannot create a temporary directory in " + std::filesystem::temp_directory_path().string());
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// Run argv; returns the exit status and whatever it printed.
int run(const std::vector<std::string>& argv, const std::filesystem::path& log, std::string& output) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid;
  int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    output = std::string("cannot run '") + argv[0] + "': " + std::strerror(rc);
    return -1;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  output = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

void compile_shared_object(std::span<const poly::PolySystem> systems, const Options& options,
                           const std::string& so_path, CompileReport* report, const std::string& linker) {
  CompileReport local;
  CompileReport& r = report ? *report : local;
  Pipeline pipeline(systems, options, &r);
  auto objects = pipeline.objects(std::max(1u, options.threads));

  std::uint64_t t0 = now_ns();
  TempDir dir;
  std::vector<std::string> argv{linker, "-shared", "-o", so_path};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::filesystem::path obj = dir.path / ("part" + std::to_string(i) + ".o");
    std::ofstream out(obj, std::ios::binary);
    out.write(objects[i].data(), static_cast<std::streamsize>(objects[i].size()));
    if (!out) throw CodegenError("cannot write " + obj.string());
    argv.push_back(obj.string());
  }
  std::string output;
  int rc = run(argv, dir.path / "link.log", output);
  if (rc != 0)
    throw CodegenError("linking " + so_path + " with '" + linker + "' failed" +
                       (rc > 0 ? " (exit status " + std::to_string(rc) + ")" : "") + ": " + output);
  r.times.link += seconds_since(t0);
  r.times.total += seconds_since(t0);
}

} // namespace polyc::codegen
