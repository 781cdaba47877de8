// Where tests find real data (../shared/data), their own fixtures and the built binaries.
#pragma once

#include <string>

namespace p2m::test {

inline std::string shared_data(const std::string& rel) { return std::string(P2M_SHARED_DATA_DIR) + "/" + rel; }
inline std::string fixture(const std::string& rel) { return std::string(P2M_TEST_DATA_DIR) + "/" + rel; }
inline std::string binary(const std::string& name) { return std::string(P2M_BINARY_DIR) + "/bin/" + name; }
inline std::string source_path(const std::string& rel) { return std::string(P2M_SOURCE_DIR) + "/" + rel; }

}  // namespace p2m::test
