// The command-line options every training example has for checkpoints: --checkpoint-every N
// and --resume DIR (the run's output folder; the other options must be the run's own).
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>

#include <hoil/core/error.hpp>

#include "output_folder.hpp"
#include "training_loop.hpp"

namespace hoil::examples {

inline void add_checkpoint_options(CLI::App& app, CheckpointOptions& checkpoint, std::filesystem::path& resume) {
  app.add_option("--checkpoint-every", checkpoint.every,
                 "environment steps between checkpoints in DIR/checkpoint (0: only on SIGINT/SIGTERM)");
  app.add_option("--resume", resume, "continue the run in this output folder from its checkpoint; give the run's other "
                                     "options as they were");
}

// --out DIR, or --resume DIR (or both, naming one folder). A fresh run into a folder holding a
// checkpoint would overwrite an unfinished run, and one into a folder holding summary.json a
// finished run: both refused. The caller makes the folder (ensure_folder) once the command
// line's other checks have passed, before the run's expensive setup.
inline void resolve_output_folder(std::filesystem::path& out, const std::filesystem::path& resume,
                                  CheckpointOptions& checkpoint) {
  if (!resume.empty()) {
    if (!out.empty() && std::filesystem::weakly_canonical(out) != std::filesystem::weakly_canonical(resume)) {
      throw invalid_argument("--out " + out.string() + " and --resume " + resume.string() + " name different folders");
    }
    if (!std::filesystem::exists(resume / "checkpoint")) {
      throw invalid_argument("--resume " + resume.string() + ": there is no checkpoint in it (the run finished, or "
                             "stopped before its first checkpoint)");
    }
    out = resume;
    checkpoint.resume = true;
  }
  if (out.empty()) throw invalid_argument("--out DIR is required (or --resume DIR)");
  if (!checkpoint.resume) {
    refuse_unfinished_run(out / "checkpoint");
    refuse_finished_run(out);
  }
}

}  // namespace hoil::examples
