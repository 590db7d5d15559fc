#include <csignal>
#include <cstdlib>
#include <fstream>
#include <viscogas/io/output_dir.hpp>

namespace viscogas::io {
namespace fs = std::filesystem;

namespace {

// Why --force must not remove `dir` (empty: it may): the working directory or one of its
// parents, or a directory that holds no viscogas output (case.toml, no subdirectory).
std::string why_not_removable(const fs::path& dir) {
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(dir, ec);
  const fs::path cwd = fs::current_path(ec);
  if (!ec) {
    const auto rel = cwd.lexically_relative(target);
    if (!rel.empty() && *rel.begin() != "..")
      return "it is the current directory or one of its parents";
  }
  if (!fs::is_regular_file(dir / "case.toml")) return "it holds no case.toml";
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) return "it holds a directory (" + e.path().filename().string() + ")";
  return "";
}

}  // namespace

OutputDir::OutputDir(fs::path dir, bool force) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_) && !fs::is_directory(dir_))
    throw OutputError(dir_.string() + " exists and is not a directory");
  if (fs::exists(dir_) && !fs::is_empty(dir_)) {
    if (!force)
      throw OutputError(
          "output directory " + dir_.string() +
          " exists and is not empty; pass --force to replace it or --out to choose another");
    const std::string why = why_not_removable(dir_);
    if (!why.empty())
      throw OutputError("--force replaces only the output directory of an earlier run, and " +
                        dir_.string() + " is not one: " + why +
                        "; nothing was removed. Choose another --out");
    fs::remove_all(dir_, ec);
    if (ec) throw OutputError("cannot remove " + dir_.string() + ": " + ec.message());
  }
  fs::create_directories(dir_, ec);
  if (ec) throw OutputError("cannot create " + dir_.string() + ": " + ec.message());
}

OutputDir OutputDir::existing(fs::path dir) {
  if (!fs::is_directory(dir)) throw OutputError(dir.string() + " is not a directory of an earlier run");
  OutputDir d;
  d.dir_ = std::move(dir);
  return d;
}

fs::path OutputDir::partial(const std::string& name) const {
  return dir_ / (name + ".partial");
}

void OutputDir::commit(const std::string& name) const {
  static const long kill_at = [] {
    const char* v = std::getenv("VISCOGAS_TEST_KILL_AT_COMMIT");
    return v ? std::atol(v) : 0L;
  }();
  static long commits = 0;
  if (kill_at > 0 && ++commits == kill_at) std::raise(SIGKILL);
  std::error_code ec;
  fs::rename(partial(name), final_path(name), ec);
  if (ec) throw OutputError("cannot rename " + partial(name).string() + ": " + ec.message());
}

void OutputDir::write_text(const std::string& name, const std::string& text) const {
  {
    std::ofstream out(partial(name), std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw OutputError("cannot write " + partial(name).string());
  }
  commit(name);
}

}  // namespace viscogas::io
