#pragma once
// The inference engine's precision (gnn_inference.hpp): float32 throughout, or the dense layers'
// products in bfloat16 with float sums (bf16_dense.hpp).
#include <string>

namespace isph {

enum class GnnPrecision { fp32, bf16 };
const char* to_string(GnnPrecision p);
const char* gnn_precision_names();                                     // for messages
bool parse_gnn_precision(const std::string& name, GnnPrecision& out);  // false if unknown

}  // namespace isph
