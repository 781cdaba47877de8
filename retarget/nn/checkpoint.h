// Parameter files: magic, version, the name and shape of every parameter, one block of floats, optional
// Adam moments, and an FNV-1a checksum; written to a temporary file and renamed into place.
#pragma once

#include <string>

#include "retarget/nn/params.h"

namespace p2m::nn {

// The outcome of file I/O: ok, or a message `file: what; expected X, found Y`.
struct IoStatus {
  bool ok = true;
  std::string message;
  static IoStatus success() { return {}; }
  static IoStatus error(const std::string& file, const std::string& what, const std::string& expected = {},
                        const std::string& found = {});
};

constexpr uint32_t kCheckpointVersion = 1;

// `adam` (optional) adds the optimiser's moments and step count.
IoStatus save_params(const ParamStore& store, const std::string& path, const Adam* adam = nullptr);
// The file must describe exactly this store's parameters (names, shapes, order). Nothing is modified
// unless the whole file checks out. With `adam`, the file must hold optimiser state.
IoStatus load_params(ParamStore& store, const std::string& path, Adam* adam = nullptr);

}  // namespace p2m::nn
