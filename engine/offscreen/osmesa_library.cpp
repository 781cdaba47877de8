// Resolving OSMesa at run time. The soname comes from the library found at configure time
// (P2M_OSMESA_SONAME); the unversioned name is a fallback for a -dev install of another version.
#include "engine/offscreen/osmesa_library.h"

#include <dlfcn.h>

#include <string>

#include "engine/render/shared_library.h"

#ifndef P2M_OSMESA_SONAME
#define P2M_OSMESA_SONAME "libOSMesa.so.8"
#endif

namespace p2m::offscreen {
namespace {

template <class Fn>
bool resolve(void* lib, const char* name, Fn* out, std::string* missing) {
  *out = reinterpret_cast<Fn>(dlsym(lib, name));
  if (!*out) *missing += (missing->empty() ? "" : ", ") + std::string(name);
  return *out != nullptr;
}

}  // namespace

Result<OsmesaApi> load_osmesa(const std::vector<std::string>& names) {
  const Result<void*> opened = render::open_shared_library(names, "offscreen", "OSMesa", "OSMesa (Debian: libosmesa6)");
  if (!opened) return opened.status();
  void* lib = *opened;
  OsmesaApi api;
  std::string missing;
  resolve(lib, "OSMesaCreateContextAttribs", &api.create_context_attribs, &missing);
  resolve(lib, "OSMesaDestroyContext", &api.destroy_context, &missing);
  resolve(lib, "OSMesaMakeCurrent", &api.make_current, &missing);
  resolve(lib, "OSMesaGetProcAddress", &api.get_proc_address, &missing);
  resolve(lib, "OSMesaGetCurrentContext", &api.get_current_context, &missing);
  if (!missing.empty())
    return Status::error(format_error("offscreen", 0, "the OSMesa library lacks entry points",
                                      "OSMesa 11.2 or newer (OSMesaCreateContextAttribs)", "no " + missing));
  return api;
}

Result<const OsmesaApi*> osmesa_api() {
  // A function-local static: loaded once, thread-safe, and only by a caller that renders.
  static const Result<OsmesaApi> loaded = load_osmesa({P2M_OSMESA_SONAME, "libOSMesa.so"});
  if (!loaded) return loaded.status();
  return &*loaded;
}

}  // namespace p2m::offscreen
