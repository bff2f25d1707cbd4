#include "common/config/field_locator.h"

#include <cassert>
#include <cmath>
#include <sstream>

namespace swarm::config {
namespace {

namespace pb = google::protobuf;

const pb::FieldDescriptor* FieldOf(const pb::Message& message, std::string_view field) {
  const pb::FieldDescriptor* descriptor =
      message.GetDescriptor()->FindFieldByName(std::string(field));
  assert(descriptor != nullptr && "a check names a field the schema does not have");
  return descriptor;
}

// Built by appending: GCC 12 reports a false -Wrestrict on `string + "." + string` here.
std::string PathOf(const std::string& parent, std::string_view field, int index) {
  std::string path = parent;
  if (!path.empty()) path += '.';
  path.append(field);
  if (index >= 0) {
    path += '[';
    path += std::to_string(index);
    path += ']';
  }
  return path;
}

// The parser's location of `field`[index] in `tree`, or line -1. A repeated field without an
// index has no single location (asking the tree for one logs an error). A list written as
// `[a, b]` is recorded once, at its start: its later elements are located there.
pb::TextFormat::ParseLocation LocationOf(const pb::TextFormat::ParseInfoTree* tree,
                                         const pb::FieldDescriptor* descriptor, int index) {
  if (tree == nullptr || descriptor == nullptr) return {};
  if (!descriptor->is_repeated()) return tree->GetLocation(descriptor, -1);
  if (index < 0) return {};
  const auto location = tree->GetLocation(descriptor, index);
  return location.line >= 0 ? location : tree->GetLocation(descriptor, 0);
}

std::string Number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

FieldLocator::FieldLocator(std::string file, const pb::TextFormat::ParseInfoTree* tree)
    : file_(std::move(file)), tree_(tree) {}

FieldLocator::FieldLocator(std::string file, const pb::TextFormat::ParseInfoTree* tree,
                           std::string path, int line, int column)
    : file_(std::move(file)), tree_(tree), path_(std::move(path)), line_(line), column_(column) {}

FieldLocator FieldLocator::Nested(const pb::Message& message, std::string_view field,
                                  int index) const {
  const pb::FieldDescriptor* descriptor = FieldOf(message, field);
  int line = line_, column = column_;
  const pb::TextFormat::ParseInfoTree* nested = nullptr;
  const auto location = LocationOf(tree_, descriptor, index);
  if (location.line >= 0) {
    line = location.line;
    column = location.column;
    nested = tree_->GetTreeForNested(descriptor, descriptor->is_repeated() ? index : -1);
  }
  return FieldLocator(file_, nested, PathOf(path_, field, index), line, column);
}

std::string FieldLocator::Error(const pb::Message& message, std::string_view field,
                                std::string_view what, int index) const {
  const auto location = LocationOf(tree_, FieldOf(message, field), index);
  if (location.line >= 0) {
    return Format(PathOf(path_, field, index), location.line, location.column, what);
  }
  return Format(PathOf(path_, field, index), line_, column_, what);
}

std::string FieldLocator::Error(std::string_view what) const {
  return Format(path_, line_, column_, what);
}

std::string FieldLocator::Format(std::string_view path, int line, int column,
                                 std::string_view what) const {
  std::string out = file_;
  if (line >= 0) {
    out += ':';
    out += std::to_string(line + 1);
    out += ':';
    out += std::to_string(column + 1);
  }
  out += ": ";
  if (!path.empty()) {
    out.append(path);
    out += ": ";
  }
  out.append(what);
  return out;
}

void FieldChecks::Require(bool ok, std::string_view field, std::string_view what, int index) {
  if (ok || failed()) return;
  error_ = at_.Error(message_, field, what, index);
}

void FieldChecks::Positive(std::string_view field, double value) {
  Require(std::isfinite(value) && value > 0.0, field, "must be > 0 (got " + Number(value) + ")");
}

void FieldChecks::NonNegative(std::string_view field, double value) {
  Require(std::isfinite(value) && value >= 0.0, field, "must be >= 0 (got " + Number(value) + ")");
}

void FieldChecks::InRange(std::string_view field, double value, double low, double high) {
  Require(value >= low && value <= high, field,
          "must be in [" + Number(low) + ", " + Number(high) + "] (got " + Number(value) + ")");
}

void FieldChecks::InOpenRange(std::string_view field, double value, double low, double high) {
  Require(value > low && value < high, field,
          "must be in (" + Number(low) + ", " + Number(high) + ") (got " + Number(value) + ")");
}

void FieldChecks::Finite(std::string_view field, double value) {
  Require(std::isfinite(value), field, "must be finite (got " + Number(value) + ")");
}

}  // namespace swarm::config
