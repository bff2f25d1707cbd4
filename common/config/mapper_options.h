#pragma once

#include "common/config/field_locator.h"
#include "mapper.pb.h"

namespace swarm::config {

// `proto` with its defaults, if every field is within the range idl/mapper.proto gives it. `at`
// locates the mapper block.
OptionsOrError<Mapper> CreateMapperOptions(const Mapper& proto, const FieldLocator& at);

}  // namespace swarm::config
