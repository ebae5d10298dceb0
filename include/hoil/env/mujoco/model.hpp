// Ownership of MuJoCo's mjModel and mjData, and compilation of MJCF text held in memory. The
// models are embedded in the headers as strings; MuJoCo's virtual file system lets mj_loadXML
// read them without touching the disk.
#pragma once

#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include <mujoco/mujoco.h>

#include "hoil/core/error.hpp"

namespace hoil::mujoco {

// mj_deleteModel takes a mutable pointer; the shared handle below hands out only const ones.
struct ModelDeleter {
  void operator()(const mjModel* model) const noexcept { mj_deleteModel(const_cast<mjModel*>(model)); }
};
struct DataDeleter {
  void operator()(mjData* data) const noexcept { mj_deleteData(data); }
};

// A compiled model never changes after loading (mj_step takes it as const), so copies of an
// environment and the copies of a vectorised environment share one.
using SharedModel = std::shared_ptr<const mjModel>;

// Simulation state of one copy: owned, deep-copied with the environment.
class Data {
public:
  explicit Data(const mjModel& model) : data_(mj_makeData(&model)) {
    if (!data_) throw error("MuJoCo: mj_makeData returned no data (out of memory?)");
  }
  Data(const mjModel& model, const Data& other) : data_(mj_copyData(nullptr, &model, other.get())) {
    if (!data_) throw error("MuJoCo: mj_copyData returned no data (out of memory?)");
  }

  [[nodiscard]] mjData* get() noexcept { return data_.get(); }
  [[nodiscard]] const mjData* get() const noexcept { return data_.get(); }

private:
  std::unique_ptr<mjData, DataDeleter> data_;
};

namespace detail {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const noexcept {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace detail

// Compiles `mjcf` as if it were the file `file_name`. Throws hoil::error with MuJoCo's message if
// the model does not compile.
[[nodiscard]] inline SharedModel load_model(std::string_view mjcf, const std::string& file_name) {
  // mjVFS holds fixed arrays of mjMAXVFS names (about 2 MB): too big for the stack.
  std::unique_ptr<mjVFS, detail::VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(mjcf.size());
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), size) != 0) {
    throw error(hoil::detail::concat("MuJoCo: cannot create '", file_name, "' in the virtual file system"));
  }
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  if (index < 0) {
    throw error(hoil::detail::concat("MuJoCo: '", file_name, "' is missing from the virtual file system"));
  }
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());

  char message[1000] = "";
  mjModel* model = mj_loadXML(file_name.c_str(), vfs.get(), message, sizeof message);
  if (!model) {
    throw error(hoil::detail::concat("MuJoCo: the model '", file_name, "' does not compile: ", message));
  }
  return SharedModel(model, ModelDeleter{});
}

}  // namespace hoil::mujoco
