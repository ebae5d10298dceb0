// Saving and loading a network's parameters, optionally with its optimizer's state, in a hoil
// archive (versioned, checksummed, written atomically; see hoil/core/archive.hpp).
//
// Fields: "<prefix>signature" (the architecture, e.g. "Sequential[real, Dense(17->64,tanh), ...]"),
// "<prefix>parameters", and the optimizer's own fields under "optimizer/". A load checks every
// field it needs before it changes anything, so on any error the network and optimizer are left
// exactly as they were.
#pragma once

#include <concepts>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/optimizer.hpp"

namespace hoil::nn {

// Anything with one parameter array and a signature: networks and policy heads.
template <typename P>
concept Parameterised = requires(P& p, const P& cp) {
  typename P::scalar_type;
  { P::signature() } -> std::convertible_to<std::string>;
  { p.parameters() } -> std::convertible_to<std::span<typename P::scalar_type>>;
  { cp.parameters() } -> std::convertible_to<std::span<const typename P::scalar_type>>;
};

template <Parameterised P>
void write_parameters(ArchiveWriter& writer, std::string_view prefix, const P& part) {
  const std::string p(prefix);
  writer.add_text(p + "signature", P::signature());
  writer.add<typename P::scalar_type>(p + "parameters", part.parameters());
}

// Checks the fields of `part` in `reader` (its signature, the parameter count, every parameter
// finite) and returns its parameters, without changing `part`.
template <Parameterised P>
[[nodiscard]] std::vector<typename P::scalar_type> read_parameters(const ArchiveReader& reader, std::string_view prefix,
                                                                   const P& part) {
  const std::string p(prefix);
  const std::string saved = reader.text(p + "signature");
  if (saved != P::signature()) {
    reader.fail_field(p + "signature", "was saved from another architecture: the file has '" + saved +
                                           "', this network is '" + P::signature() + "'");
  }
  return reader.finite_values<typename P::scalar_type>(p + "parameters", part.parameters().size());
}

template <Parameterised P>
void commit_parameters(P& part, const std::vector<typename P::scalar_type>& values) {
  std::ranges::copy(values, part.parameters().begin());
}

// For checkpoints: a part and the optimizer that trains it, under one prefix. read_trained
// checks both and returns them staged; commit() puts them in place.
template <Parameterised P, typename Opt>
void write_trained(ArchiveWriter& writer, std::string_view prefix, const P& part, const Opt& optimizer) {
  write_parameters(writer, std::string(prefix), part);
  optimizer.save_state(writer, std::string(prefix) + "optimizer/");
}

template <Parameterised P, typename Opt>
struct StagedTrained {
  std::vector<typename P::scalar_type> parameters;
  Opt optimizer;
  void commit(P& part, Opt& target) {
    commit_parameters(part, parameters);
    target = std::move(optimizer);
  }
};

template <Parameterised P, typename Opt>
[[nodiscard]] StagedTrained<P, Opt> read_trained(const ArchiveReader& reader, std::string_view prefix, const P& part,
                                                 const Opt& optimizer) {
  StagedTrained<P, Opt> staged{read_parameters(reader, std::string(prefix), part), optimizer};
  staged.optimizer.load_state(reader, std::string(prefix) + "optimizer/");
  return staged;
}

template <typename Net>
void save(const std::filesystem::path& path, const Net& network) {
  static_assert(check_network<Net>());
  ArchiveWriter writer;
  write_parameters(writer, "network/", network);
  writer.write(path);
}

template <typename Net, typename Opt>
void save(const std::filesystem::path& path, const Net& network, const Opt& optimizer) {
  static_assert(check_network<Net>());
  static_assert(check_optimizer<Opt>());
  ArchiveWriter writer;
  write_parameters(writer, "network/", network);
  optimizer.save_state(writer, "optimizer/");
  writer.write(path);
}

template <typename Net>
void load(const std::filesystem::path& path, Net& network) {
  static_assert(check_network<Net>());
  const ArchiveReader reader(path);
  commit_parameters(network, read_parameters(reader, "network/", network));
}

template <typename Net, typename Opt>
void load(const std::filesystem::path& path, Net& network, Opt& optimizer) {
  static_assert(check_network<Net>());
  static_assert(check_optimizer<Opt>());
  const ArchiveReader reader(path);
  auto parameters = read_parameters(reader, "network/", network);
  Opt staged = optimizer;  // the optimizer validates while loading; commit only if all succeeded
  staged.load_state(reader, "optimizer/");
  commit_parameters(network, parameters);
  optimizer = std::move(staged);
}

}  // namespace hoil::nn
