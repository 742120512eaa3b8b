// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the Atlas's payload check.
#pragma once

#include <string>

namespace itmnav::atlas::detail {

std::string sha256Hex(const std::string& bytes);

}  // namespace itmnav::atlas::detail
