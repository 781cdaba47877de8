// Resolving meshoptimizer at run time: Debian's libmeshoptimizer2d, soname libmeshoptimizer.so.2d.
#include "engine/render/meshopt_library.h"

#include <dlfcn.h>

namespace p2m::render {

Result<MeshoptApi> load_meshopt(const std::vector<std::string>& names) {
  void* lib = nullptr;
  std::string why;
  for (const std::string& name : names) {
    lib = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib) break;
    if (const char* e = dlerror(); e && why.empty()) why = e;
  }
  if (!lib) {
    const std::string first = names.empty() ? std::string("(none named)") : names.front();
    return Status::error(format_error("render", 0, "cannot load the meshoptimizer library " + first,
                                      "meshoptimizer installed (Debian: libmeshoptimizer2d)", why.empty() ? "no library named" : why));
  }
  MeshoptApi api;
  api.simplify = reinterpret_cast<decltype(api.simplify)>(dlsym(lib, "meshopt_simplify"));
  api.simplify_scale = reinterpret_cast<decltype(api.simplify_scale)>(dlsym(lib, "meshopt_simplifyScale"));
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
