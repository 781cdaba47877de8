// OSMesa opened at run time: the loaded entry points work, and a missing or wrong library gives
// one line naming it instead of a crash.
#include <doctest/doctest.h>

#include "engine/offscreen/osmesa_library.h"

using namespace p2m;

TEST_CASE("osmesa_api resolves every entry point once and hands out the same table") {
  auto a = offscreen::osmesa_api();
  REQUIRE_MESSAGE(a, a.message());
  auto b = offscreen::osmesa_api();
  REQUIRE(b);
  CHECK(*a == *b);
  CHECK(bool((*a)->create_context_attribs));
  CHECK(bool((*a)->destroy_context));
  CHECK(bool((*a)->make_current));
  CHECK(bool((*a)->get_current_context));
  REQUIRE(bool((*a)->get_proc_address));
  // GL entry points come through the library's own lookup, without a context.
  CHECK(bool((*a)->get_proc_address("glClear")));
}

TEST_CASE("a library that is not installed fails with its name and the package to install") {
  auto r = offscreen::load_osmesa({"libp2m_no_such_osmesa.so.8"});
  REQUIRE_FALSE(r);
  CHECK(r.message().find("cannot load the OSMesa library libp2m_no_such_osmesa.so.8") != std::string::npos);
  CHECK(r.message().find("libosmesa6") != std::string::npos);
  CHECK(r.message().find('\n') == std::string::npos);
}

TEST_CASE("a library without the OSMesa entry points is refused, naming what is missing") {
  auto r = offscreen::load_osmesa({"libm.so.6"});
  REQUIRE_FALSE(r);
  CHECK(r.message().find("lacks entry points") != std::string::npos);
  CHECK(r.message().find("OSMesaCreateContextAttribs") != std::string::npos);
}

TEST_CASE("the next name is tried when the first cannot be opened") {
  auto r = offscreen::load_osmesa({"libp2m_no_such_osmesa.so.8", "libOSMesa.so.8"});
  REQUIRE_MESSAGE(r, r.message());
  CHECK(bool(r->get_proc_address));
}
