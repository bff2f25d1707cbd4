#include "world/core/arena.h"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>
#include <system_error>

namespace swarm::world {

std::vector<Segment> Arena::AllSegments() const {
  std::vector<Segment> segments = walls;
  segments.reserve(walls.size() + 4 * boxes.size() + 4);
  const auto add_square = [&segments](const Eigen::Vector2d& center, double half) {
    const Eigen::Vector2d c00 = center + Eigen::Vector2d(-half, -half);
    const Eigen::Vector2d c10 = center + Eigen::Vector2d(half, -half);
    const Eigen::Vector2d c11 = center + Eigen::Vector2d(half, half);
    const Eigen::Vector2d c01 = center + Eigen::Vector2d(-half, half);
    segments.push_back({c00, c10});
    segments.push_back({c10, c11});
    segments.push_back({c11, c01});
    segments.push_back({c01, c00});
  };
  for (const Box& box : boxes) add_square(box.center, 0.5 * box.side_m);
  add_square(Eigen::Vector2d::Zero(), half_extent_m);
  return segments;
}

namespace {

struct RowSpec {
  std::string_view kind;
  std::array<std::string_view, 4> columns;
  size_t column_count;
  std::string_view unit_hint;
};

constexpr std::array<RowSpec, 4> kRowSpecs{{
    {"wall", {"x1", "y1", "x2", "y2"}, 4, "metres"},
    {"box", {"cx", "cy", "side", ""}, 3, "metres"},
    {"start", {"x", "y", "yaw_rad", ""}, 3, "metres, yaw in radians"},
    {"bounds", {"half_extent", "", "", ""}, 1, "metres"},
}};

std::string_view Trim(std::string_view text) {
  constexpr std::string_view kBlank = " \t\r\n\v\f";
  const size_t first = text.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return {};
  const size_t last = text.find_last_not_of(kBlank);
  return text.substr(first, last - first + 1);
}

// Quoted input goes into a one-line message, so control bytes are masked and length bounded.
std::string Quote(std::string_view text) {
  constexpr size_t kMaxQuoted = 32;
  std::string quoted = "'";
  for (size_t i = 0; i < text.size() && i < kMaxQuoted; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    quoted += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > kMaxQuoted) quoted += "...";
  quoted += "'";
  return quoted;
}

std::string FormatPoint(const Eigen::Vector2d& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

std::string Signature(const RowSpec& spec) {
  std::string signature(spec.kind);
  for (size_t i = 0; i < spec.column_count; ++i) {
    signature += ",";
    signature += spec.columns[i];
  }
  return signature;
}

std::string ValidKinds() {
  std::string kinds;
  for (const RowSpec& spec : kRowSpecs) {
    if (!kinds.empty()) kinds += ", ";
    kinds += spec.kind;
  }
  return kinds;
}

// Positions are checked after the whole file is read, because a `bounds` row may come last.
struct PendingPoint {
  int line;
  std::string what;  // e.g. "wall end point"
  Eigen::Vector2d point;
  double allowed_margin_m;  // how far inside (negative: outside) the bounds it must be
};

class Parser {
 public:
  explicit Parser(std::string name) : name_(std::move(name)) {}

  ArenaParseResult Run(std::istream& in) {
    std::string line;
    int line_number = 0;
    while (std::getline(in, line)) {
      ++line_number;
      if (!ParseLine(line, line_number)) return Fail();
    }
    if (in.bad()) {
      error_ = name_ + ":" + std::to_string(line_number) + ": read error (is the file readable?)";
      return Fail();
    }
    if (!CheckBounds()) return Fail();
    ArenaParseResult result;
    result.arena = std::move(arena_);
    return result;
  }

 private:
  ArenaParseResult Fail() const {
    ArenaParseResult result;
    result.error = error_;
    return result;
  }

  void SetError(int line, const std::string& what, const std::string& hint) {
    error_ = name_ + ":" + std::to_string(line) + ": " + what + " (" + hint + ")";
  }

  bool ParseLine(const std::string& raw, int line) {
    const std::string_view text = Trim(raw);
    if (text.empty() || text.front() == '#') return true;

    std::vector<std::string_view> fields;
    size_t start = 0;
    while (true) {
      const size_t comma = text.find(',', start);
      fields.push_back(Trim(text.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }

    const std::string_view kind = fields.front();
    const RowSpec* spec = nullptr;
    for (const RowSpec& candidate : kRowSpecs) {
      if (candidate.kind == kind) spec = &candidate;
    }
    if (spec == nullptr) {
      SetError(line, "unknown row kind " + Quote(kind), "valid kinds: " + ValidKinds());
      return false;
    }
    if (fields.size() != spec->column_count + 1) {
      SetError(line,
               std::string("'") + std::string(kind) + "' row has " + std::to_string(fields.size()) +
                   " fields, expected " + std::to_string(spec->column_count + 1),
               "format: " + Signature(*spec));
      return false;
    }

    std::array<double, 4> values{};
    for (size_t i = 0; i < spec->column_count; ++i) {
      if (!ParseNumber(fields[i + 1], *spec, i, line, values[i])) return false;
    }
    return AddRow(*spec, values, line);
  }

  bool ParseNumber(std::string_view field, const RowSpec& spec, size_t column, int line,
                   double& value) {
    const std::string column_name = std::string("'") + std::string(spec.kind) + "' column '" +
                                    std::string(spec.columns[column]) + "'";
    const std::string hint = "expected a finite decimal number in " + std::string(spec.unit_hint);
    // from_chars rejects a leading '+', which people do write.
    std::string_view digits = field;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    const char* const end = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
    if (ec == std::errc::result_out_of_range && ptr == end) {
      SetError(line, column_name + " is out of range: " + Quote(field), hint);
      return false;
    }
    if (digits.empty() || ec != std::errc() || ptr != end) {
      SetError(line, column_name + " is not a number: " + Quote(field), hint);
      return false;
    }
    if (!std::isfinite(value)) {
      SetError(line, column_name + " is not finite: " + Quote(field), hint);
      return false;
    }
    return true;
  }

  bool AddRow(const RowSpec& spec, const std::array<double, 4>& v, int line) {
    if (spec.kind == "wall") {
      const Segment wall{Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])};
      if ((wall.b - wall.a).norm() <= 0.0) {
        SetError(line, "wall has zero length", "give two distinct end points");
        return false;
      }
      arena_.walls.push_back(wall);
      pending_.push_back({line, "wall end point", wall.a, -kWallBoundsSlack_m});
      pending_.push_back({line, "wall end point", wall.b, -kWallBoundsSlack_m});
    } else if (spec.kind == "box") {
      const Box box{Eigen::Vector2d(v[0], v[1]), v[2]};
      if (box.side_m <= 0.0) {
        std::ostringstream what;
        what << "box side must be positive, got " << box.side_m;
        SetError(line, what.str(), "side is the full edge length in metres");
        return false;
      }
      arena_.boxes.push_back(box);
      pending_.push_back({line, "box", box.center, 0.5 * box.side_m});
    } else if (spec.kind == "start") {
      arena_.start_poses.push_back(Pose2(v[0], v[1], v[2]));
      pending_.push_back({line, "start point", Eigen::Vector2d(v[0], v[1]), 0.0});
    } else {  // bounds
      if (bounds_line_ != 0) {
        SetError(line, "second 'bounds' row",
                 "the first is on line " + std::to_string(bounds_line_) + "; keep one");
        return false;
      }
      if (v[0] <= 0.0) {
        std::ostringstream what;
        what << "bounds half_extent must be positive, got " << v[0];
        SetError(line, what.str(), "the arena is the square [-half_extent, half_extent]^2");
        return false;
      }
      bounds_line_ = line;
      arena_.half_extent_m = v[0];
    }
    return true;
  }

  bool CheckBounds() {
    const double half = arena_.half_extent_m;
    for (const PendingPoint& p : pending_) {
      const double limit = half - p.allowed_margin_m;
      if (std::abs(p.point.x()) > limit || std::abs(p.point.y()) > limit) {
        std::ostringstream what;
        what << p.what << " " << FormatPoint(p.point)
             << (p.allowed_margin_m > 0.0 ? " does not fit inside" : " is outside")
             << " the arena bounds [-" << half << ", " << half << "]^2";
        SetError(p.line, what.str(),
                 "move it inside, or enlarge the arena with a 'bounds,half_extent' row");
        return false;
      }
    }
    return true;
  }

  std::string name_;
  std::string error_;
  Arena arena_;
  std::vector<PendingPoint> pending_;
  int bounds_line_ = 0;
};

}  // namespace

ArenaParseResult ParseArenaCsv(std::istream& in, const std::string& name) {
  return Parser(name).Run(in);
}

}  // namespace swarm::world
