// What the examples' command lines accept as a value, beyond CLI11's own conversion. CLI11 reads
// "-1" and "99999999999999999999" into an unsigned option as 2^64 - 1 (the same run for three
// different seeds) and "010" as octal 8, lets NaN past a range check, reads any number into an
// on/off option, and takes the next option ("--out --stochastic") as a value. check_values(app),
// once every option is added, makes each such value an error that names the option and says
// what it expects.
#pragma once

#include <CLI/CLI.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

namespace hoil::examples {

namespace detail {

// A whole number in decimal that fits in 64 bits, with a sign only when `signed_type`; `value`
// becomes its plain decimal form, since CLI11 reads "010" as octal 8.
inline std::string whole_number(std::string& value, bool signed_type) {
  const bool sign = signed_type && !value.empty() && (value[0] == '-' || value[0] == '+');
  const std::string digits = value.substr(sign ? 1 : 0);
  if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos) {
    errno = 0;
    const std::string decimal = signed_type ? std::to_string(std::strtoll(value.c_str(), nullptr, 10))
                                            : std::to_string(std::strtoull(value.c_str(), nullptr, 10));
    if (errno != ERANGE) {
      value = decimal;
      return {};
    }
  }
  return signed_type ? "expects a whole number, got '" + value + "'"
                     : "expects a whole number from 0 to 18446744073709551615, got '" + value + "'";
}

// `value` read whole as a number that `accept`s, or what it expects.
template <typename Accept>
std::string number(const std::string& value, Accept accept, const std::string& expects) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(value.c_str(), &end);
  const bool read = !value.empty() && end == value.c_str() + value.size() && errno != ERANGE;
  return read && accept(x) ? std::string() : "expects " + expects + ", got '" + value + "'";
}

inline CLI::Validator number_validator(bool (*accept)(double), std::string expects, std::string description) {
  return CLI::Validator([accept, expects](std::string& value) { return number(value, accept, expects); },
                        std::move(description), expects);
}

}  // namespace detail

// Above 0, and below 0 or not a number refused with what was given (CLI11's PositiveNumber says
// "Value 0 not in range 0.000000 to 1.8e308" and lets NaN through).
inline const CLI::Validator positive =
    detail::number_validator([](double x) { return x > 0; }, "a number above 0", "POSITIVE");
inline const CLI::Validator non_negative =
    detail::number_validator([](double x) { return x >= 0; }, "a number of 0 or more", "NONNEGATIVE");
// A thread count: 1 to 256 (a count the system cannot start ended the run with std::system_error
// after its setup).
inline const CLI::Validator thread_count =
    detail::number_validator([](double x) { return x >= 1 && x <= 256; }, "1 to 256 threads", "1-256");

// --learning-rate: PPO's initial learning rate, decayed linearly to zero over the run's steps, for
// the policy `whose` names; `default_text` says what it is when the option is not given.
template <typename Rate>  // double, or std::optional<double> for "the task's default"
CLI::Option* add_learning_rate(CLI::App& app, Rate& rate, const std::string& whose, const std::string& default_text = {}) {
  CLI::Option* option =
      app.add_option("--learning-rate", rate, "PPO's learning rate for " + whose + ", decayed linearly to zero over --steps" +
                                                  (default_text.empty() ? "" : " (default: " + default_text + ")"))
          ->check(positive);
  if (default_text.empty()) option->capture_default_str();
  return option;
}

// To be called once every option of `app` is added: each option's value must be what its type
// reads without loss (checked before the option's own checks), and must not be another option.
inline void check_values(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_items_expected_min() == 0) continue;  // a flag, or --help
    const std::string described = option->get_type_name();  // "UINT", or "UINT:POSITIVE" after a check
    const std::string type = described.substr(0, described.find(':'));
    if (type == "UINT" || type == "INT") {
      const bool signed_type = type == "INT";
      option->transform(CLI::Validator([signed_type](std::string& value) { return detail::whole_number(value, signed_type); },
                                       "", "whole number"));
    } else if (type == "FLOAT") {
      option->transform(CLI::Validator(
          [](std::string& value) { return detail::number(value, [](double x) { return std::isfinite(x); }, "a finite number"); },
          "", "finite number"));
    } else if (type == "BOOLEAN") {
      option->transform(CLI::Validator(
          [](std::string& value) {
            return value == "0" || value == "1" ? std::string() : "expects 0 (off) or 1 (on), got '" + value + "'";
          },
          "", "0 or 1"));
    }
    // "--out" or "-h", not "-1".
    const std::string name = option->get_name();
    option->transform(CLI::Validator(
        [name](std::string& value) {
          const bool option_like = value.size() >= 2 && value[0] == '-' && (value[1] == '-' || std::isalpha(static_cast<unsigned char>(value[1])));
          return option_like ? "got '" + value + "', which is an option: give " + name + " its value first" : std::string();
        },
        "", "not an option"));
  }
}

}  // namespace hoil::examples
