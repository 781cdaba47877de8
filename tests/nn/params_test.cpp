// ParamStore's contiguous buffers and Adam against PyTorch's numbers. (Parameters are saved by the
// model file, retarget/model_file.h, whose tests cover the format.)
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "retarget/nn/ops.h"
#include "retarget/nn/params.h"

namespace p2m::nn {
namespace {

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

}  // namespace
}  // namespace p2m::nn
