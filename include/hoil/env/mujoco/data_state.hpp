// A simulation's whole mjData in a checkpoint. MuJoCo 2.2 has no mj_getState, and the state
// (qpos, qvel, act, qacc_warmstart, time) alone does not give the next step bit for bit: a
// task's reward reads positions that mj_step left from before its integration (Gymnasium's
// Humanoid takes the centre of mass from data.xipos before stepping; recomputing them with
// mj_forward after a restore changed Humanoid's and Reacher's next steps in our test). So the
// checkpoint holds mjData's buffer, in which every array lives at an offset fixed by the model,
// and the header's scalars, as mj_copyData copies them; the stack is scratch and is not kept.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/env/mujoco/model.hpp"

namespace hoil::mujoco {

// The buffer is a few MB (MuJoCo 2.2 sizes it for njmax constraints and nconmax contacts) and
// mostly zeros, so it is kept as its runs of non-zero bytes: "runs" holds (offset, length) pairs
// in increasing order, "bytes" their bytes one after another.
inline void save_data(ArchiveWriter& writer, std::string_view prefix, const mjData& data) {
  const std::string p(prefix);
  const auto* buffer = static_cast<const std::uint8_t*>(data.buffer);
  const auto size = std::size_t(data.nbuffer);
  constexpr std::size_t gap = 16;  // zero bytes that end a run
  std::vector<std::uint64_t> runs;
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < size;) {
    if (buffer[i] == 0) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    std::size_t zeros = 0;
    for (; i < size && zeros < gap; ++i) zeros = buffer[i] == 0 ? zeros + 1 : 0;
    const std::size_t end = i - zeros;
    runs.insert(runs.end(), {start, end - start});
    bytes.insert(bytes.end(), buffer + start, buffer + end);
  }
  writer.add_scalar<std::uint64_t>(p + "buffer_size", size);
  writer.add<std::uint64_t>(p + "runs", runs);
  writer.add<std::uint8_t>(p + "bytes", bytes);
  writer.add<std::int64_t>(p + "sizes", std::vector<std::int64_t>{data.ne, data.nf, data.nefc, data.ncon});
  writer.add<double>(p + "time_energy", std::vector<double>{data.time, data.energy[0], data.energy[1]});
}

// Reads what save_data wrote into `data`, a simulation of `model`: the buffer must have this
// model's size, the runs must lie in it in order, the constraint counts must fit the model's
// capacities, and the state must be finite. Throws file_error naming the field; `data` may then
// hold part of the file, so load into a staging copy.
inline void load_data(const ArchiveReader& reader, std::string_view prefix, const mjModel& model, mjData& data) {
  const std::string p(prefix);
  const auto size = std::size_t(data.nbuffer);
  if (const auto saved = reader.scalar<std::uint64_t>(p + "buffer_size"); saved != size) {
    reader.fail_field(p + "buffer_size", hoil::detail::concat("is ", saved, "; this model's simulation has ", size,
                                                              " bytes (another model or MuJoCo version)"));
  }
  const auto runs = reader.values<std::uint64_t>(p + "runs");
  const auto bytes = reader.values<std::uint8_t>(p + "bytes");
  if (runs.size() % 2 != 0) reader.fail_field(p + "runs", "holds an odd number of values; expected (offset, length) pairs");
  std::uint64_t next_free = 0, total = 0;
  for (std::size_t r = 0; r < runs.size(); r += 2) {
    const std::uint64_t offset = runs[r], length = runs[r + 1];
    if (offset < next_free || offset > size || length > size - offset) {
      reader.fail_field(p + "runs", hoil::detail::concat("run ", r / 2, " (offset ", offset, ", length ", length,
                                                         ") overlaps the one before or passes the buffer's ", size, " bytes"));
    }
    next_free = offset + length;
    total += length;
  }
  if (total != bytes.size()) {
    reader.fail_field(p + "bytes", hoil::detail::concat("holds ", bytes.size(), " bytes; the runs cover ", total));
  }
  const auto sizes = reader.values<std::int64_t>(p + "sizes", 4);
  const auto time_energy = reader.finite_values<double>(p + "time_energy", 3);
  const std::int64_t ne = sizes[0], nf = sizes[1], nefc = sizes[2], ncon = sizes[3];
  if (ne < 0 || nf < 0 || ncon < 0 || ncon > model.nconmax || nefc < ne + nf || nefc > model.njmax) {
    reader.fail_field(p + "sizes", hoil::detail::concat("(ne ", ne, ", nf ", nf, ", nefc ", nefc, ", ncon ", ncon,
                                                        ") do not fit the model (nconmax ", model.nconmax, ", njmax ",
                                                        model.njmax, ")"));
  }
  auto* buffer = static_cast<std::uint8_t*>(data.buffer);
  std::memset(buffer, 0, size);
  for (std::size_t r = 0, at = 0; r < runs.size(); r += 2) {
    if (runs[r + 1] != 0) std::memcpy(buffer + runs[r], bytes.data() + at, runs[r + 1]);
    at += runs[r + 1];
  }
  const auto require_finite = [&](const char* what, const mjtNum* values, int count) {
    for (int i = 0; i < count; ++i) {
      if (!std::isfinite(values[i])) {
        reader.fail_field(p + "buffer", hoil::detail::concat("holds ", what, "[", i, "] = ", values[i], "; the state must be finite"));
      }
    }
  };
  require_finite("qpos", data.qpos, model.nq);
  require_finite("qvel", data.qvel, model.nv);
  require_finite("act", data.act, model.na);
  require_finite("qacc_warmstart", data.qacc_warmstart, model.nv);
  data.ne = int(ne);
  data.nf = int(nf);
  data.nefc = int(nefc);
  data.ncon = int(ncon);
  data.time = time_energy[0];
  data.energy[0] = time_energy[1];
  data.energy[1] = time_energy[2];
}

}  // namespace hoil::mujoco
