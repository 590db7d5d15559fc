#pragma once
// The output directory of a run. Every file is written under "<name>.partial" and renamed
// to its final name only when complete, so an interrupted run never leaves a file that
// looks finished. An existing directory is refused unless `force` is set.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace viscogas::io {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputDir {
 public:
  // Creates dir (and parents). If it exists and is not empty: throws OutputError unless
  // force, in which case its previous contents are removed: only if it holds an earlier
  // run (case.toml, no subdirectory) and is neither the working directory nor a parent of it
  // (OutputError otherwise, nothing removed).
  OutputDir(std::filesystem::path dir, bool force);
  // An existing run directory, kept as it is (to resume a run).
  static OutputDir existing(std::filesystem::path dir);
  const std::filesystem::path& path() const { return dir_; }
  // Where to write `name` while it is incomplete, and the final name.
  std::filesystem::path partial(const std::string& name) const;
  std::filesystem::path final_path(const std::string& name) const { return dir_ / name; }
  // Renames the partial file to its final name.
  // The environment variable VISCOGAS_TEST_KILL_AT_COMMIT=K (a test hook,
  // tests/cli/test_kill.sh) makes the process's K-th commit kill the process (SIGKILL) just
  // before its rename.
  void commit(const std::string& name) const;
  // Writes text atomically (partial, then rename).
  void write_text(const std::string& name, const std::string& text) const;

 private:
  OutputDir() = default;
  std::filesystem::path dir_;
};

}  // namespace viscogas::io
