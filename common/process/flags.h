#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace swarm {

// Named command-line flags (`--name value`, `--name=value`, bare `--switch`), each with a
// help line and its default shown by --help. No positional arguments except an optional
// leading command the caller strips first. Parsing is CLI11's; values are read by the strict
// Parse* functions below (decimal only, whole string, finite doubles, no negative unsigned).
// CLI11 stays behind this class so that only flags.cpp compiles its headers.
class FlagSet {
 public:
  FlagSet(std::string program, std::string summary);
  ~FlagSet();
  FlagSet(const FlagSet&) = delete;
  FlagSet& operator=(const FlagSet&) = delete;

  // `name` is the long form with its dashes ("--scenario"). The variable's value when Add is
  // called is the default --help shows; a flag given twice keeps the last value.
  void Add(const std::string& name, std::string* value, const std::string& help);
  void Add(const std::string& name, int* value, const std::string& help);
  void Add(const std::string& name, uint64_t* value, const std::string& help);
  void Add(const std::string& name, double* value, const std::string& help);
  void Add(const std::string& name, bool* value, const std::string& help);  // a switch
  // True when `name` was on the command line of the last Parse (for overrides).
  bool WasSet(const std::string& name) const;

  enum class Outcome { kOk, kHelp, kError };
  // Parses argv[first..argc). On kError, `error()` holds one line naming the flag.
  Outcome Parse(int argc, char** argv, int first = 1);
  const std::string& error() const { return error_; }
  std::string Help() const;

  // Parse() for a main(): prints --help to stdout or the error to stderr and returns the exit
  // code to leave with (0 after --help, 2 on a bad flag); nullopt when the program goes on.
  std::optional<int> ParseOrExitCode(int argc, char** argv, int first = 1);

 private:
  // Registers a flag that takes one value, read by `assign` (false: not a valid value). CLI11
  // keeps a callback that points back to this FlagSet, so it can be neither copied nor moved.
  template <typename T>
  void AddValue(const std::string& name, T* value, const std::string& help, const char* type,
                const std::string& default_text, bool (*assign)(const std::string&, T*));

  std::string program_;
  std::unique_ptr<CLI::App> app_;
  std::string error_;
  std::string bad_value_;  // set by a value's reader when it refuses the text
};

// Parses a whole string as a number; false when there is anything else in it.
bool ParseInt(const std::string& text, int* value);
bool ParseUint64(const std::string& text, uint64_t* value);
bool ParseDouble(const std::string& text, double* value);

}  // namespace swarm
