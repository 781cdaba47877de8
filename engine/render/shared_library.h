// Opening a shared library at run time (dlopen), for the libraries only rendering needs (libOSMesa,
// meshoptimizer): linked, they would load with every p2m process, rendering or not.
#pragma once

#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::render {

// The first of `names` that opens (RTLD_NOW | RTLD_LOCAL: its symbols stay out of the process's
// global namespace); kept open for the life of the process. Fails with one line naming the first
// name, `package` (what to install) and the loader's reason; `component` starts the line.
Result<void*> open_shared_library(const std::vector<std::string>& names, const std::string& component,
                                  const std::string& what, const std::string& package);

}  // namespace p2m::render
