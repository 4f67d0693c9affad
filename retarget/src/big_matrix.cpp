#include "big_matrix.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>
#include <utility>

namespace retarget::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeFrom = std::size_t{4} << 20;  // smaller buffers: plain malloc

double* allocate(std::size_t doubles) {
  const std::size_t bytes = doubles * sizeof(double);
  if (bytes == 0) return nullptr;
  void* p = nullptr;
  if (bytes >= kHugeFrom) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    p = std::aligned_alloc(kHugePage, rounded);
    if (p) madvise(p, rounded, MADV_HUGEPAGE);  // advice: failure leaves ordinary pages
  } else {
    p = std::malloc(bytes);
  }
  if (!p) throw std::bad_alloc();
  return static_cast<double*>(p);
}

}  // namespace

BigMatrix::BigMatrix(Eigen::Index rows, Eigen::Index cols) : map_(nullptr, 0, 0) {
  resize(rows, cols);
}

BigMatrix::~BigMatrix() { release(); }

BigMatrix::BigMatrix(BigMatrix&& other) noexcept : map_(nullptr, 0, 0) { *this = std::move(other); }

BigMatrix& BigMatrix::operator=(BigMatrix&& other) noexcept {
  if (this != &other) {
    release();
    data_ = std::exchange(other.data_, nullptr);
    capacity_ = std::exchange(other.capacity_, 0);
    new (&map_) Eigen::Map<Eigen::MatrixXd>(data_, other.map_.rows(), other.map_.cols());
    new (&other.map_) Eigen::Map<Eigen::MatrixXd>(nullptr, 0, 0);
  }
  return *this;
}

void BigMatrix::resize(Eigen::Index rows, Eigen::Index cols) {
  const std::size_t need = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (need > capacity_) {
    release();
    data_ = allocate(need);
    capacity_ = need;
  }
  new (&map_) Eigen::Map<Eigen::MatrixXd>(data_, rows, cols);
}

void BigMatrix::release() {
  std::free(data_);
  data_ = nullptr;
  capacity_ = 0;
  new (&map_) Eigen::Map<Eigen::MatrixXd>(nullptr, 0, 0);
}

}  // namespace retarget::detail
