// libOSMesa opened with dlopen on first use, so only what renders pays for it: linked, it brings
// LLVM, z3, ICU and libxml2 into every process (~50 ms and ~50 MB before main of `p2m --version`).
#pragma once

#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::offscreen {

// The OSMesa entry points we use, resolved from the library. GL itself comes through get_proc_address.
struct OsmesaApi {
  using Context = void*;  // OSMesaContext, opaque; keeps GL/osmesa.h out of this header
  Context (*create_context_attribs)(const int* attribs, Context share) = nullptr;
  void (*destroy_context)(Context) = nullptr;
  unsigned char (*make_current)(Context, void* buffer, unsigned type, int width, int height) = nullptr;
  void (*(*get_proc_address)(const char* name))() = nullptr;
  Context (*get_current_context)() = nullptr;
};

// Loads the library once per process (thread-safe) and never unloads it: contexts may live until exit.
// Fails with one line naming the library and the loader's reason when it is missing or incomplete.
Result<const OsmesaApi*> osmesa_api();

// One attempt with the given library names, tried in order (what osmesa_api does once with the
// configured soname); a library handle that resolves is kept open. For tests of the failure path.
Result<OsmesaApi> load_osmesa(const std::vector<std::string>& names);

}  // namespace p2m::offscreen
