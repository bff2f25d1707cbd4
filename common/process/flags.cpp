#include "common/process/flags.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "common/process/exit_codes.h"

namespace swarm {

bool ParseInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || parsed < INT32_MIN || parsed > INT32_MAX) return false;
  *value = static_cast<int>(parsed);
  return true;
}

bool ParseUint64(const std::string& text, uint64_t* value) {
  if (text.empty() || text[0] == '-') return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long parsed = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *value = parsed;
  return true;
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

namespace {

bool AssignString(const std::string& text, std::string* value) {
  *value = text;
  return true;
}

std::string WithDefault(const std::string& help, const std::string& default_text) {
  return help + " (default: " + default_text + ")";
}

}  // namespace

FlagSet::FlagSet(std::string program, std::string summary)
    : program_(std::move(program)), app_(std::make_unique<CLI::App>(summary, program_)) {
  app_->set_help_flag("--help", "show this help");
  // Wide enough for our longest name with its type ("--stall-max-predict NUMBER"), so every
  // description starts in one column.
  app_->get_formatter()->column_width(34);
}

FlagSet::~FlagSet() = default;

// CLI11's own conversions read integers with base detection ("010" is octal, "0x10" hex), take
// "-1" for an unsigned as 2^64 - 1 and accept "nan"; the strict parsers keep a flag's value what
// a reader of the command line expects, so CLI11 only splits names from values here.
template <typename T>
void FlagSet::AddValue(const std::string& name, T* value, const std::string& help,
                       const char* type, const std::string& default_text,
                       bool (*assign)(const std::string&, T*)) {
  app_->add_option(
          name,
          [this, name, type, value, assign](const CLI::results_t& results) {
            if (!results.empty() && assign(results.back(), value)) return true;
            bad_value_ = "flag " + name + ": invalid value '" +
                         (results.empty() ? std::string() : results.back()) + "' (need " +
                         type + ")";
            return false;
          },
          WithDefault(help, default_text))
      ->type_name(type)
      ->type_size(1)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void FlagSet::Add(const std::string& name, std::string* value, const std::string& help) {
  AddValue(name, value, help, "TEXT", value->empty() ? "\"\"" : *value, &AssignString);
}

void FlagSet::Add(const std::string& name, int* value, const std::string& help) {
  AddValue(name, value, help, "INT", std::to_string(*value), &ParseInt);
}

void FlagSet::Add(const std::string& name, uint64_t* value, const std::string& help) {
  AddValue(name, value, help, "UINT", std::to_string(*value), &ParseUint64);
}

void FlagSet::Add(const std::string& name, double* value, const std::string& help) {
  std::ostringstream text;
  text << *value;
  AddValue(name, value, help, "NUMBER", text.str(), &ParseDouble);
}

void FlagSet::Add(const std::string& name, bool* value, const std::string& help) {
  app_->add_flag(name, *value, WithDefault(help, *value ? "on" : "off"));
}

bool FlagSet::WasSet(const std::string& name) const {
  const CLI::Option* option = app_->get_option_no_throw(name);
  return option != nullptr && option->count() > 0;
}

FlagSet::Outcome FlagSet::Parse(int argc, char** argv, int first) {
  error_.clear();
  bad_value_.clear();
  // CLI11 consumes its argument list from the back. It reads `--name=` as `--name` with its
  // value still to come (taking the next argument); here it is the empty value it spells.
  std::vector<std::string> args;
  for (int i = argc - 1; i >= first; --i) {
    const std::string arg = argv[i];
    if (arg.size() > 3 && arg.rfind("--", 0) == 0 && arg.find('=') == arg.size() - 1) {
      args.emplace_back();
      args.push_back(arg.substr(0, arg.size() - 1));
    } else {
      args.push_back(arg);
    }
  }
  try {
    app_->parse(args);
  } catch (const CLI::CallForHelp&) {
    return Outcome::kHelp;
  } catch (const CLI::ExtrasError&) {
    // CLI11's own message lists every leftover; the first one is what the user must fix.
    const std::vector<std::string> extras = app_->remaining();
    const std::string culprit = extras.empty() ? std::string() : extras.front();
    error_ = program_ + ": " +
             (culprit.rfind("-", 0) == 0 ? "unknown flag '" : "unexpected argument '") +
             culprit + "' (see " + program_ + " --help)";
    return Outcome::kError;
  } catch (const CLI::ConversionError& error) {
    error_ = program_ + ": " + (bad_value_.empty() ? std::string(error.what()) : bad_value_);
    return Outcome::kError;
  } catch (const CLI::ParseError& error) {
    std::string reason = error.what();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    error_ = program_ + ": " + reason + " (see " + program_ + " --help)";
    return Outcome::kError;
  }
  return Outcome::kOk;
}

std::optional<int> FlagSet::ParseOrExitCode(int argc, char** argv, int first) {
  switch (Parse(argc, argv, first)) {
    case Outcome::kHelp:
      std::fputs(Help().c_str(), stdout);
      return kExitOk;
    case Outcome::kError:
      std::fprintf(stderr, "%s\n", error_.c_str());
      return kExitBadInput;
    case Outcome::kOk:
      break;
  }
  return std::nullopt;
}

std::string FlagSet::Help() const { return app_->help(); }

}  // namespace swarm
