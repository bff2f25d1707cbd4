#include "common/config/mapper_options.h"

namespace swarm::config {

OptionsOrError<Mapper> CreateMapperOptions(const Mapper& proto, const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.InRange("width_cells", proto.width_cells(), 1, 10000);
  check.InRange("height_cells", proto.height_cells(), 1, 10000);
  check.Positive("resolution_m", proto.resolution_m());
  check.Require(proto.hit_increment() >= 0, "hit_increment", "must be >= 0");
  check.Require(proto.miss_decrement() >= 0, "miss_decrement", "must be >= 0");
  check.InRange("max_confidence", proto.max_confidence(), 1, 255);
  check.InRange("occupied_threshold", proto.occupied_threshold(), 1, proto.max_confidence());
  check.NonNegative("min_range_m", proto.min_range_m());
  check.Require(proto.max_range_m() > proto.min_range_m(), "max_range_m",
                "must be > min_range_m (" + std::to_string(proto.min_range_m()) + ")");
  check.Require(proto.beam_stride() >= 1, "beam_stride", "must be >= 1");
  check.Positive("max_turn_rate_rad_s", proto.max_turn_rate_rad_s());
  check.NonNegative("peer_mask_radius_m", proto.peer_mask_radius_m());
  check.Positive("publish_period_s", proto.publish_period_s());
  return check.Result(proto);
}

}  // namespace swarm::config
