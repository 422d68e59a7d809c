// vsrun --set key.path=value: one override applied to the spec's YAML document before it is
// read, so that the value is checked exactly like the file's. A path may index a list
// ("record[0].trial=[1, 2]") or name a controllers: entry by its name; maps on the way are
// made, list elements must exist. An override that cannot be applied is an error at the
// --set argument; one that is applied is remembered (Context::overrides) so that the errors
// of its value are positioned in the argument.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "spec/yaml_context.h"

namespace vs::spec::detail {

void apply_override(Context* ctx, YAML::Node* root, const std::string& arg);

}  // namespace vs::spec::detail
