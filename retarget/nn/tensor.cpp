// Tensor storage, construction and the leaf-gradient bookkeeping.
#include "retarget/nn/tensor.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <unordered_map>

#include "retarget/nn/autograd.h"

namespace p2m::nn {

Shape::Shape(std::initializer_list<int> dims) {
  P2M_NN_CHECK(dims.size() <= kMaxDims, "Shape", "at most 4 dimensions; found " + std::to_string(dims.size()));
  for (int d : dims) dim[rank++] = d;
}

Shape Shape::of(const std::vector<int>& dims) {
  P2M_NN_CHECK(dims.size() <= kMaxDims, "Shape", "at most 4 dimensions; found " + std::to_string(dims.size()));
  Shape s;
  for (int d : dims) s.dim[s.rank++] = d;
  return s;
}

int64_t Shape::numel() const {
  int64_t n = 1;
  for (int i = 0; i < rank; ++i) n *= dim[i];
  return n;
}

bool Shape::operator==(const Shape& o) const {
  if (rank != o.rank) return false;
  for (int i = 0; i < rank; ++i)
    if (dim[i] != o.dim[i]) return false;
  return true;
}

std::string Shape::str() const {
  std::string s = "[";
  for (int i = 0; i < rank; ++i) s += (i ? ", " : "") + std::to_string(dim[i]);
  return s + "]";
}

void fail(const char* op, const std::string& what) {
  std::fprintf(stderr, "p2m::nn::%s: %s\n", op, what.c_str());
  std::abort();
}

namespace {

// Large blocks are recycled instead of going back to the OS: a training step allocates the same
// shapes every iteration, and fresh pages cost a fault and a clear each (measured ~5% of a step).
// Purely an allocation cache: it never changes what a tensor holds.
class BlockCache {
 public:
  static constexpr size_t kMinFloats = size_t(1) << 15;    // 128 KiB: smaller blocks use the heap
  static constexpr size_t kGranule = size_t(1) << 14;      // sizes rounded up to 64 KiB
  static constexpr size_t kMaxCachedFloats = size_t(1) << 28;  // keep at most 1 GiB idle

  float* take(size_t n) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = free_.find(n);
      if (it != free_.end() && !it->second.empty()) {
        float* p = it->second.back();
        it->second.pop_back();
        cached_ -= n;
        return p;
      }
    }
    void* p = std::aligned_alloc(64, n * sizeof(float));
    P2M_NN_CHECK(p != nullptr, "alloc_floats", "out of memory allocating " + std::to_string(n) + " floats");
    return static_cast<float*>(p);
  }
  void give(float* p, size_t n) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (cached_ + n <= kMaxCachedFloats) {
        free_[n].push_back(p);
        cached_ += n;
        return;
      }
    }
    std::free(p);
  }

 private:
  std::mutex mu_;
  std::unordered_map<size_t, std::vector<float*>> free_;
  size_t cached_ = 0;
};

BlockCache& block_cache() {
  static BlockCache* cache = new BlockCache();  // never destroyed: tensors may outlive static destructors
  return *cache;
}

}  // namespace

std::shared_ptr<float> alloc_floats(int64_t n) {
  size_t want = static_cast<size_t>(std::max<int64_t>(n, 1));
  if (want < BlockCache::kMinFloats) {
    std::shared_ptr<float[]> block = std::make_shared_for_overwrite<float[]>(want);
    return std::shared_ptr<float>(block, block.get());
  }
  size_t rounded = (want + BlockCache::kGranule - 1) / BlockCache::kGranule * BlockCache::kGranule;
  float* p = block_cache().take(rounded);
  return std::shared_ptr<float>(p, [rounded](float* q) { block_cache().give(q, rounded); });
}

Tensor Tensor::empty(const Shape& shape) {
  for (int i = 0; i < shape.rank; ++i)
    P2M_NN_CHECK(shape[i] >= 0, "Tensor::empty", "negative dimension in " + shape.str());
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = shape;
  impl->data = alloc_floats(shape.numel());
  return Tensor(std::move(impl));
}

Tensor Tensor::zeros(const Shape& shape) { return full(shape, 0.0f); }

Tensor Tensor::full(const Shape& shape, float value) {
  Tensor t = empty(shape);
  std::fill_n(t.data(), t.numel(), value);
  return t;
}

Tensor Tensor::from(const Shape& shape, const std::vector<float>& values) {
  P2M_NN_CHECK(static_cast<int64_t>(values.size()) == shape.numel(), "Tensor::from",
               "shape " + shape.str() + " needs " + std::to_string(shape.numel()) + " values; found " +
                   std::to_string(values.size()));
  Tensor t = empty(shape);
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

int Tensor::dim(int axis) const {
  int r = rank();
  int a = axis < 0 ? axis + r : axis;
  P2M_NN_CHECK(a >= 0 && a < r, "Tensor::dim", "axis " + std::to_string(axis) + " out of range for " + shape().str());
  return shape()[a];
}

float Tensor::item() const {
  P2M_NN_CHECK(numel() == 1, "Tensor::item", "needs one element; found shape " + shape().str());
  return data()[0];
}

std::vector<float> Tensor::to_vector() const { return std::vector<float>(data(), data() + numel()); }

Tensor& Tensor::set_requires_grad(bool on) {
  P2M_NN_CHECK(is_leaf(), "Tensor::set_requires_grad", "only leaves; use detach() to make a new leaf");
  impl_->requires_grad = on;
  return *this;
}

Tensor Tensor::grad() const {
  if (!impl_->grad) return Tensor();
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = impl_->shape;
  impl->data = impl_->grad;
  return Tensor(std::move(impl));
}

void Tensor::zero_grad() {
  if (impl_->grad) std::fill_n(impl_->grad.get(), numel(), 0.0f);
}

Tensor Tensor::detach() const {
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = impl_->shape;
  impl->data = impl_->data;
  return Tensor(std::move(impl));
}

Tensor Tensor::clone() const {
  Tensor t = empty(shape());
  std::memcpy(t.data(), data(), sizeof(float) * static_cast<size_t>(numel()));
  return t;
}

}  // namespace p2m::nn
