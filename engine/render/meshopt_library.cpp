// Resolving meshoptimizer at run time: Debian's libmeshoptimizer2d, soname libmeshoptimizer.so.2d.
#include "engine/render/meshopt_library.h"

#include <dlfcn.h>

#include "engine/render/shared_library.h"

namespace p2m::render {

Result<MeshoptApi> load_meshopt(const std::vector<std::string>& names) {
  const Result<void*> lib = open_shared_library(names, "render", "meshoptimizer", "meshoptimizer (Debian: libmeshoptimizer2d)");
  if (!lib) return lib.status();
  MeshoptApi api;
  api.simplify = reinterpret_cast<decltype(api.simplify)>(dlsym(*lib, "meshopt_simplify"));
  api.simplify_scale = reinterpret_cast<decltype(api.simplify_scale)>(dlsym(*lib, "meshopt_simplifyScale"));
  if (!api.simplify || !api.simplify_scale)
    return Status::error(format_error("render", 0, "the meshoptimizer library lacks entry points",
                                      "meshoptimizer 0.18 or newer (meshopt_simplify with options)",
                                      "no meshopt_simplify or meshopt_simplifyScale"));
  return api;
}

Result<const MeshoptApi*> meshopt_api() {
  static const Result<MeshoptApi> loaded = load_meshopt({"libmeshoptimizer.so.2d", "libmeshoptimizer.so"});
  if (!loaded) return loaded.status();
  return &*loaded;
}

}  // namespace p2m::render
