// ParamStore's contiguous buffers, Adam against PyTorch's numbers, and the parameter file format:
// round trips and one failure per way a file can be wrong, each with its message.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "retarget/nn/checkpoint.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/params.h"

namespace p2m::nn {
namespace {

// CTest runs test cases as separate processes in parallel: the process id keeps their files apart.
std::string temp_path(const std::string& name) {
  return std::string(P2M_BINARY_DIR) + "/nn_test_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<char> read_all(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(f), {});
}
void write_all(const std::string& p, const std::vector<char>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}

void make_model(ParamStore& s) {
  s.add("w", Shape{2, 3});
  s.add("b", Shape{3});
}

void fill(ParamStore& s, float base) {
  for (int64_t i = 0; i < s.size(); ++i) s.values()[i] = base + 0.5f * float(i);
}

TEST_CASE("parameters live in one buffer and gradients in another, and growth keeps values") {
  ParamStore s;
  Tensor a = s.add("a", Shape{2});
  a.data()[0] = 3;
  Tensor b = s.add("b", Shape{1000});  // forces the buffers to move
  CHECK(s.size() == 1002);
  CHECK(a.data() == s.values());
  CHECK(s.values()[0] == 3);
  CHECK(b.data() == s.values() + 2);
  sum(mul_scalar(b, 2.0f)).backward();
  CHECK(s.grads()[2] == 2.0f);
  CHECK(b.grad().data() == s.grads() + 2);
  s.zero_grad();
  CHECK(s.grads()[2] == 0.0f);
}

TEST_CASE("Adam matches torch.optim.Adam over three steps") {
  ParamStore s;
  Tensor p = s.add("p", Shape{3});
  std::vector<float> init{1.0f, -2.0f, 0.5f};
  std::copy(init.begin(), init.end(), p.data());
  Adam adam(s, AdamOptions{0.1f, 0.5f, 0.999f, 1e-8f});
  for (int t = 1; t <= 3; ++t) {
    s.grads()[0] = 0.1f * t;
    s.grads()[1] = -0.2f;
    s.grads()[2] = 0.3f / t;
    adam.step();
  }
  // torch 1.13: p=[1,-2,.5], grads [.1t, -.2, .3/t], lr .1, betas (.5, .999), eps 1e-8.
  CHECK(p.data()[0] == doctest::Approx(0.6822177).epsilon(1e-6));
  CHECK(p.data()[1] == doctest::Approx(-1.6999999).epsilon(1e-6));
  CHECK(p.data()[2] == doctest::Approx(0.2449409).epsilon(1e-6));
  CHECK(adam.steps() == 3);
}

TEST_CASE("save then load restores every value") {
  ParamStore a, b;
  make_model(a);
  make_model(b);
  fill(a, 1.0f);
  std::string path = temp_path("roundtrip.p2mnn");
  IoStatus st = save_params(a, path);
  REQUIRE_MESSAGE(st.ok, st.message);
  IoStatus ld = load_params(b, path);
  REQUIRE_MESSAGE(ld.ok, ld.message);
  for (int64_t i = 0; i < a.size(); ++i) CHECK(b.values()[i] == a.values()[i]);
  std::remove(path.c_str());
}

TEST_CASE("Adam state round-trips with the parameters") {
  ParamStore a, b;
  make_model(a);
  make_model(b);
  fill(a, 0.0f);
  Adam oa(a, {}), ob(b, {});
  for (int64_t i = 0; i < a.size(); ++i) a.grads()[i] = 0.1f * float(i + 1);
  oa.step();
  oa.step();
  std::string path = temp_path("adam.p2mnn");
  REQUIRE(save_params(a, path, &oa).ok);
  IoStatus ld = load_params(b, path, &ob);
  REQUIRE_MESSAGE(ld.ok, ld.message);
  CHECK(ob.steps() == 2);
  CHECK(ob.m() == oa.m());
  CHECK(ob.v() == oa.v());
  std::remove(path.c_str());
}

struct BadFile {
  std::string path;
  explicit BadFile(const std::string& name) : path(temp_path(name)) {
    ParamStore a;
    make_model(a);
    fill(a, 2.0f);
    REQUIRE(save_params(a, path).ok);
  }
  ~BadFile() { std::remove(path.c_str()); }
  std::string load_message() {
    ParamStore b;
    make_model(b);
    fill(b, -7.0f);
    IoStatus st = load_params(b, path);
    CHECK_FALSE(st.ok);
    CHECK(b.values()[0] == -7.0f);  // nothing loaded from a bad file
    return st.message;
  }
};

TEST_CASE("a flipped byte fails the checksum") {
  BadFile f("corrupt.p2mnn");
  auto bytes = read_all(f.path);
  bytes[bytes.size() - 20] ^= 0x10;
  write_all(f.path, bytes);
  std::string m = f.load_message();
  CHECK(m.rfind(f.path + ": checksum mismatch", 0) == 0);
  CHECK(m.find("; expected 0x") != std::string::npos);
}

TEST_CASE("a wrong magic says it is not a parameter file") {
  BadFile f("magic.p2mnn");
  auto bytes = read_all(f.path);
  bytes[0] = 'X';
  write_all(f.path, bytes);
  CHECK(f.load_message().find("not a p2m parameter file; expected magic P2MNNPAR, found X2MNNPAR") != std::string::npos);
}

TEST_CASE("a newer version is refused with both numbers") {
  BadFile f("version.p2mnn");
  auto bytes = read_all(f.path);
  bytes[8] = 9;
  write_all(f.path, bytes);
  CHECK(f.load_message().find("unsupported version; expected 1, found 9") != std::string::npos);
}

TEST_CASE("a truncated file fails") {
  BadFile f("short.p2mnn");
  auto bytes = read_all(f.path);
  bytes.resize(bytes.size() / 2);
  write_all(f.path, bytes);
  CHECK(!f.load_message().empty());
}

TEST_CASE("a model with other shapes or names is refused naming the parameter") {
  BadFile f("shape.p2mnn");
  ParamStore other;
  other.add("w", Shape{3, 2});
  other.add("b", Shape{3});
  IoStatus st = load_params(other, f.path);
  CHECK_FALSE(st.ok);
  CHECK(st.message.find("parameter w shape differs; expected [3, 2], found [2, 3]") != std::string::npos);
  ParamStore renamed;
  renamed.add("w", Shape{2, 3});
  renamed.add("bias", Shape{3});
  CHECK(load_params(renamed, f.path).message.find("parameter 1 name differs; expected bias, found b") != std::string::npos);
  ParamStore fewer;
  fewer.add("w", Shape{2, 3});
  CHECK(load_params(fewer, f.path).message.find("parameter count differs; expected 1, found 2") != std::string::npos);
}

TEST_CASE("asking for optimiser state from a parameters-only file fails") {
  BadFile f("noadam.p2mnn");
  ParamStore b;
  make_model(b);
  Adam o(b, {});
  CHECK(load_params(b, f.path, &o).message.find("optimiser state missing") != std::string::npos);
}

TEST_CASE("a missing file and an unwritable path are reported") {
  ParamStore b;
  make_model(b);
  IoStatus st = load_params(b, temp_path("does_not_exist.p2mnn"));
  CHECK(st.message.find("does_not_exist.p2mnn: cannot open") != std::string::npos);
  CHECK_FALSE(save_params(b, "/nonexistent_dir/x.p2mnn").ok);
}

}  // namespace
}  // namespace p2m::nn
