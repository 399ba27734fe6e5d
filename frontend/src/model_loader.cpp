#include "pgcd/frontend/model_loader.h"

#include <filesystem>
#include <set>
#include <utility>

#include "pgcd/frontend/model_parser.h"
#include "pgcd/frontend/parser.h"

namespace pgcd::frontend {
namespace {

namespace fs = std::filesystem;

std::string identity_of(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::path(path), ec);
  return ec ? fs::path(path).lexically_normal().string() : canonical.string();
}

std::string resolve(const std::string& from_file, const std::string& relative) {
  const fs::path rel(relative);
  if (rel.is_absolute()) return relative;
  return (fs::path(from_file).parent_path() / rel).lexically_normal().string();
}

class Loader {
 public:
  explicit Loader(Diagnostics& diags) : diags_(diags) {}

  // Loads `file` after its imports (depth first). `stack` holds the identities of the files being
  // loaded, so that an import of one of them is a cycle.
  void load(SourceFilePtr file, bool is_main) {
    const std::string id = identity_of(file->path);
    stack_.push_back(id);
    std::optional<ModelFile> parsed = parse_model_file(file, diags_);
    if (!parsed) {
      failed_ = true;
      stack_.pop_back();
      return;
    }
    for (const ImportDecl& import : parsed->imports) {
      const std::string path = resolve(file->path, import.path.text);
      const std::string import_id = identity_of(path);
      bool cycle = false;
      for (const std::string& open : stack_) cycle = cycle || open == import_id;
      if (cycle) {
        diags_.error(file, import.path.range.begin, "import cycle: '" + import.path.text +
                                                        "' imports this file, directly or through other files");
        failed_ = true;
        continue;
      }
      if (done_.count(import_id) != 0) continue;
      std::string error;
      SourceFilePtr imported = read_source_file(path, &error);
      if (!imported) {
        diags_.error(file, import.path.range.begin, "cannot read '" + path + "': " + error);
        failed_ = true;
        continue;
      }
      load(imported, /*is_main=*/false);
    }
    if (!is_main) reject_system_items(*parsed);
    stack_.pop_back();
    done_.insert(id);
    model_.files.push_back(std::make_unique<ModelFile>(std::move(*parsed)));
  }

  void load_programs() {
    const ModelFile& main = *model_.files.back();
    for (const ProcessDecl& process : main.processes) {
      if (!process.program_path) continue;  // inline: parsed with the model file
      const std::string path = resolve(main.file->path, process.program_path->text);
      std::string error;
      SourceFilePtr source = read_source_file(path, &error);
      if (!source) {
        diags_.error(main.file, process.program_path->range.begin, "cannot read '" + path + "': " + error);
        failed_ = true;
        continue;
      }
      std::optional<Program> program = parse_program(source, diags_);
      if (!program) {
        failed_ = true;
        continue;
      }
      model_.program_files.emplace(process.name.text, std::move(*program));
    }
  }

  bool ok() const { return !failed_; }

  std::optional<Model> result() {
    if (failed_) return std::nullopt;
    return std::move(model_);
  }

 private:
  // Imported files are libraries of types: a system lives in the file given to the tool.
  void reject_system_items(const ModelFile& file) {
    auto reject = [&](const SourceRange& range, const char* what) {
      diags_.error(file.file, range.begin,
                   std::string(what) + " in an imported file; only types may be imported");
      failed_ = true;
    };
    if (file.has_world) reject(file.world_range, "a world");
    for (const ProcessDecl& p : file.processes) reject(p.name.range, "a process");
    for (const ObstacleDecl& o : file.obstacles) reject(o.name.range, "an obstacle");
    for (const ConnectDecl& c : file.connects) reject(c.range, "a connection");
    for (const TouchingDecl& t : file.touchings) reject(t.range, "a touching declaration");
    for (const InitialDecl& i : file.initials) reject(i.process.range, "an initial state");
    for (const AnnotateDecl& a : file.annotates) reject(a.process.range, "annotations");
  }

  Diagnostics& diags_;
  Model model_;
  std::vector<std::string> stack_;
  std::set<std::string> done_;
  bool failed_ = false;
};

}  // namespace

std::optional<Model> load_model_source(SourceFilePtr main, Diagnostics& diags) {
  if (!main) {
    diags.error(nullptr, {}, "no source file");
    return std::nullopt;
  }
  Loader loader(diags);
  loader.load(std::move(main), /*is_main=*/true);
  // Programs are read only when the model itself loaded, so that their errors are not noise.
  if (loader.ok()) loader.load_programs();
  return loader.result();
}

std::optional<Model> load_model(const std::string& path, Diagnostics& diags) {
  std::string error;
  SourceFilePtr file = read_source_file(path, &error);
  if (!file) {
    diags.error(nullptr, {}, "cannot read '" + path + "': " + error);
    return std::nullopt;
  }
  return load_model_source(std::move(file), diags);
}

}  // namespace pgcd::frontend
