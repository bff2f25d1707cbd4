#pragma once

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <optional>
#include <string>
#include <string_view>

namespace swarm::config {

// What a Create...Options function returns: the validated options, or why not.
template <typename Options>
struct OptionsOrError {
  std::optional<Options> options;  // set exactly when `error` is empty
  // One line, "<file>:<line>:<column>: <field path>: <what is wrong>" (no line:column when the
  // field was not written, e.g. a default that conflicts with a written value elsewhere).
  std::string error;
};

// Where one message of a scenario was written: the file, the message's path from the root
// ("comms.partition[0]") and, through the parser's ParseInfoTree, each field's line:column.
// A locator refers to the tree it was made from, which must outlive it.
class FieldLocator {
 public:
  // The root message of `file`. `tree` may be null (a message built in code): errors then carry
  // the file and path only.
  FieldLocator(std::string file, const google::protobuf::TextFormat::ParseInfoTree* tree);

  // The locator of the sub-message `field` of `message` (the message this locator locates);
  // `index` >= 0 for a repeated field's element, -1 otherwise. `field` must name a message field.
  FieldLocator Nested(const google::protobuf::Message& message, std::string_view field,
                      int index = -1) const;

  // `what` at `field` of `message`: at the field's own line:column when it was written there,
  // else at this message's.
  std::string Error(const google::protobuf::Message& message, std::string_view field,
                    std::string_view what, int index = -1) const;

  // `what` at this message itself.
  std::string Error(std::string_view what) const;

 private:
  FieldLocator(std::string file, const google::protobuf::TextFormat::ParseInfoTree* tree,
               std::string path, int line, int column);
  std::string Format(std::string_view path, int line, int column, std::string_view what) const;

  std::string file_;
  const google::protobuf::TextFormat::ParseInfoTree* tree_;
  std::string path_;  // "" at the root
  int line_ = -1;     // 0-based, as the parser reports; -1: not written
  int column_ = -1;
};

// The first failed check of one options message, at its field. Each check takes the field's
// name as the schema spells it, so the error names it exactly; non-finite values fail every
// numeric check.
class FieldChecks {
 public:
  FieldChecks(const FieldLocator& at, const google::protobuf::Message& message)
      : at_(at), message_(message) {}

  void Require(bool ok, std::string_view field, std::string_view what, int index = -1);
  void Positive(std::string_view field, double value);                              // finite, > 0
  void NonNegative(std::string_view field, double value);                           // finite, >= 0
  void InRange(std::string_view field, double value, double low, double high);      // [low, high]
  void InOpenRange(std::string_view field, double value, double low, double high);  // (low, high)
  void Finite(std::string_view field, double value);

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  // The checked message as the options of type Options when every check passed.
  template <typename Options>
  OptionsOrError<Options> Result(const Options& options) const {
    if (failed()) return {std::nullopt, error_};
    return {options, ""};
  }

 private:
  const FieldLocator& at_;
  const google::protobuf::Message& message_;
  std::string error_;
};

}  // namespace swarm::config
