// A policy file names the environment it was trained in (IdentifiedEnvironment's identity, as
// "Hopper, O_L") in one text field; rl::Ppo writes it and checks it on loading.
#pragma once

#include <string>
#include <string_view>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"

namespace hoil::rl {

inline constexpr std::string_view policy_environment_field = "environment";

// A file that names another environment than `here` is refused (file_error naming the file and
// the field); one without the field (written before policy files named their environment) is
// not checked.
inline void require_policy_environment(const ArchiveReader& reader, std::string_view here) {
  if (!reader.contains(policy_environment_field)) return;
  if (const std::string saved = reader.text(policy_environment_field); saved != here) {
    reader.fail_field(policy_environment_field,
                      hoil::detail::concat("is '", saved, "': a policy for another environment than '", here, "'"));
  }
}

}  // namespace hoil::rl
