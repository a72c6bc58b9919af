#pragma once
/// Command-line arguments: positionals and --flags (with or without a value).

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace soilcal::service {

class Arguments {
 public:
  /// `value_flags` take a value ("--seed 1" or "--seed=1"); `switches` take none. Anything else
  /// starting with "--" is an error naming the flag and the flags allowed.
  Arguments(const std::vector<std::string>& argv, std::set<std::string> value_flags,
            std::set<std::string> switches);

  const std::vector<std::string>& positionals() const { return positionals_; }
  bool has(const std::string& flag) const;
  std::optional<std::string> value(const std::string& flag) const;
  std::string value_or(const std::string& flag, const std::string& fallback) const;
  /// The flag's value as a number; throws std::invalid_argument naming the flag and the range.
  double number(const std::string& flag, double fallback, double min, double max) const;
  long integer(const std::string& flag, long fallback, long min, long max) const;

 private:
  std::vector<std::string> positionals_;
  std::vector<std::pair<std::string, std::string>> values_;
  std::set<std::string> switches_set_;
};

}  // namespace soilcal::service
