// dlopen with the project's one-line error.
#include "engine/render/shared_library.h"

#include <dlfcn.h>

namespace p2m::render {

Result<void*> open_shared_library(const std::vector<std::string>& names, const std::string& component,
                                  const std::string& what, const std::string& package) {
  std::string why;
  for (const std::string& name : names) {
    if (void* lib = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL)) return lib;
    if (const char* e = dlerror(); e && why.empty()) why = e;
  }
  const std::string first = names.empty() ? std::string("(none named)") : names.front();
  return Status::error(format_error(component, 0, "cannot load the " + what + " library " + first, package + " installed",
                                    why.empty() ? "no library named" : why));
}

}  // namespace p2m::render
