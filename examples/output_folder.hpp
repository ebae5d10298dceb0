// The examples' output folders and files: made before anything is computed for them, and never
// put over a finished run's results.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <hoil/core/error.hpp>

namespace hoil::examples {

// Creates `folder` (named by `option` in messages) if it is not there, before anything is
// computed for it: a path under a file, or one the file system refuses, is an error at once
// rather than after the training.
inline void ensure_folder(const std::filesystem::path& folder, const char* option) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    throw file_error(std::string(option) + " '" + folder.string() + "': cannot make it a folder (" +
                     (ec ? ec.message() : std::string("a file of that name is in the way")) + ")");
  }
}

// A run's folder holding summary.json holds a finished run: a new run into it would replace its
// results. Refused (an unfinished one is protected by its checkpoint, refuse_unfinished_run).
inline void refuse_finished_run(const std::filesystem::path& folder) {
  if (std::filesystem::exists(folder / "summary.json")) {
    throw invalid_argument("'" + folder.string() + "' holds a finished run (its summary.json): choose another --out, or "
                           "remove that folder to run it again");
  }
}

// For the programs that have no resume (hoil-dagger, hoil-density-ratio-demo): a folder holding
// any run's results or checkpoint (a finished run's, or an unfinished one of another program's)
// is refused, since their files would be written over it.
inline void refuse_occupied_folder(const std::filesystem::path& folder) {
  refuse_finished_run(folder);
  for (const char* name : {"checkpoint", "metrics.csv", "policy"}) {
    if (std::filesystem::exists(folder / name)) {
      throw invalid_argument("'" + folder.string() + "' holds another run's " + name +
                             ": choose another --out, or remove that folder to run it again");
    }
  }
}

// An output file that exists would be replaced: refused. Its folder is made.
inline void refuse_existing_output(const std::filesystem::path& file) {
  if (std::filesystem::exists(file)) {
    throw invalid_argument("--out '" + file.string() + "' exists: choose another name, or remove it to write it again");
  }
  if (file.has_parent_path()) ensure_folder(file.parent_path(), "--out's folder");
}

// `value` as `file` (indented JSON), whole or not at all: written beside it and renamed over it,
// so that a reader (hoil-sweep, hoil-compare) never sees half a file, and a failed write is an
// error (an unchecked stream wrote nothing and said "wrote").
inline void write_json(const std::filesystem::path& file, const nlohmann::json& value) {
  const std::filesystem::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << value.dump(2) << '\n';
    out.flush();
    if (!out) throw file_error("cannot write '" + temporary.string() + "'");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, file, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(temporary, ec);
    throw file_error("cannot write '" + file.string() + "' (" + reason + ")");
  }
}

}  // namespace hoil::examples
