#pragma once
// Scratch matrices of many megabytes (the N x m landmark kernel, the graph Gram's row blocks) in
// memory that the kernel is asked to back with transparent huge pages. On the virtual machines
// rigmap runs on, touching fresh memory page by page costs about 2.5 ms per MB (a 20,000 x 1000
// kernel: 0.4 s of page faults); with 2 MiB pages the same memory costs a few milliseconds. The
// advice is only advice: where huge pages are off, this is an ordinary allocation.

#include <Eigen/Core>
#include <cstddef>

namespace retarget::detail {

class BigMatrix {
 public:
  BigMatrix() : map_(nullptr, 0, 0) {}
  BigMatrix(Eigen::Index rows, Eigen::Index cols);
  ~BigMatrix();
  BigMatrix(const BigMatrix&) = delete;
  BigMatrix& operator=(const BigMatrix&) = delete;
  BigMatrix(BigMatrix&& other) noexcept;
  BigMatrix& operator=(BigMatrix&& other) noexcept;

  // Reallocates only when the new size needs more memory than held (contents are not kept).
  void resize(Eigen::Index rows, Eigen::Index cols);

  Eigen::Map<Eigen::MatrixXd>& m() { return map_; }
  const Eigen::Map<Eigen::MatrixXd>& m() const { return map_; }

 private:
  void release();
  double* data_ = nullptr;
  std::size_t capacity_ = 0;  // doubles
  Eigen::Map<Eigen::MatrixXd> map_;
};

}  // namespace retarget::detail
