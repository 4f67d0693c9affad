// Speed and memory of the 18 retargeting methods (fit + apply) on a generated N x 52 source with
// 12 labels and 12 outputs, N = 1,000, 4,000, 20,000, against the dense N x N closed form of
// docs/retarget-math.md (Eigen, same run) for N <= 4,000. Every case runs in a forked child so
// that its peak memory (VmHWM) is its own. Prints figures; asserts nothing.
//
//   bench_retarget [N ...]        (default: 1000 4000 20000)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "retarget/auto_method.h"
#include "retarget/graph.h"
#include "retarget/kernels.h"
#include "retarget/knn.h"
#include "retarget/model.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  }
  return -1;
}

// A face-like take: 6 smooth latent signals drive 52 channels in [0, 1] through a random mixing
// and a soft clamp; a little tracking noise; every 200 frames a 20-frame hold (duplicate rows).
Eigen::MatrixXd generate_source(int N, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kLatent = 6, kD = 52;
  Eigen::MatrixXd freq(kLatent, 3), phase(kLatent, 3);
  for (int i = 0; i < kLatent; ++i)
    for (int j = 0; j < 3; ++j) {
      freq(i, j) = 0.002 + 0.03 * u(rng);
      phase(i, j) = 6.283 * u(rng);
    }
  Eigen::MatrixXd A(kD, kLatent);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
  Eigen::VectorXd c(kD);
  for (int i = 0; i < kD; ++i) c(i) = -1.0 + 0.5 * g(rng);
  Eigen::MatrixXd X(N, kD);
  for (int t = 0; t < N; ++t) {
    const int tt = (t % 200 < 20 && t >= 20) ? t - (t % 200) : t;  // holds
    Eigen::VectorXd z(kLatent);
    for (int i = 0; i < kLatent; ++i) {
      z(i) = 0;
      for (int j = 0; j < 3; ++j) z(i) += std::sin(freq(i, j) * tt + phase(i, j));
    }
    const Eigen::VectorXd a = A * z * 0.6 + c;
    for (int d = 0; d < kD; ++d) X(t, d) = 1.0 / (1.0 + std::exp(-2.0 * a(d)));
  }
  for (int t = 0; t < N; ++t) {
    if (t % 200 < 20 && t >= 20 && t % 200 != 0) continue;  // keep holds exact
    for (int d = 0; d < kD; ++d) X(t, d) += 0.003 * g(rng);
  }
  return X;
}

Eigen::MatrixXd generate_targets(const Eigen::MatrixXd& X, const std::vector<int>& rows) {
  Eigen::MatrixXd Y(static_cast<long>(rows.size()), 12);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto x = X.row(rows[i]);
    for (int j = 0; j < 12; ++j) {
      Y(static_cast<long>(i), j) =
          std::tanh(2.0 * x(j) - x(j + 12) + x(j + 24) * x(j + 36)) + 0.1 * std::sin(4 * x(j + 1));
    }
  }
  return Y;
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec +
         1e-6 * u.ru_stime.tv_usec;
}

struct Result {
  double seconds = -1;
  double cpu = -1;  // user + system seconds of every thread
  double peak_mb = -1;
  double checksum = 0;
};

// Runs `work` in a child process; returns its wall time and peak resident memory.
template <typename Work>
Result in_child(Work work) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Result r;
    const double t0 = now(), c0 = cpu_seconds();
    r.checksum = work();
    r.seconds = now() - t0;
    r.cpu = cpu_seconds() - c0;
    r.peak_mb = status_kb("VmHWM:") / 1024.0;
    if (write(fd[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Result r;
  if (read(fd[0], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) r = Result{};
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return r;
}

// The dense N x N closed form with a bias: [J K + alpha I + b' M K, J 1; 1^T J K, l] [a; b]
// = [J Y; 1^T J Y], F = K a + 1 b, rbf on the full K, M sparse (built the same way as ours).
double dense_baseline(const Eigen::MatrixXd& X, const std::vector<int>& L, const Eigen::MatrixXd& Y,
                      retarget::Regularizer reg, double alpha, double beta) {
  const long N = X.rows();
  retarget::KernelParams kp;
  kp.gamma = retarget::scale_gamma(X);
  const Eigen::MatrixXd K = retarget::kernel_matrix(X, X, kp);
  Eigen::MatrixXd A = alpha * Eigen::MatrixXd::Identity(N + 1, N + 1);
  A(N, N) = static_cast<double>(L.size());
  const double beta_eff = beta * static_cast<double>(L.size()) / N;
  if (reg == retarget::Regularizer::kLaplacian) {
    A.topLeftCorner(N, N) +=
        beta_eff * (retarget::graph_laplacian(retarget::nearest_neighbours(X, 10)) * K);
  } else if (reg == retarget::Regularizer::kLle) {
    const auto IW =
        retarget::identity_minus(retarget::lle_weights(X, retarget::nearest_neighbours(X, 10)));
    const Eigen::MatrixXd B = IW * K;
    A.topLeftCorner(N, N) += beta_eff * (IW.transpose() * B);
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(N + 1, Y.cols());
  for (size_t i = 0; i < L.size(); ++i) {
    A.row(L[i]).head(N) += K.row(L[i]);
    A(L[i], N) = 1.0;
    A.row(N).head(N) += K.row(L[i]);
    rhs.row(L[i]) = Y.row(static_cast<long>(i));
    rhs.row(N) += Y.row(static_cast<long>(i));
  }
  const Eigen::MatrixXd s = A.partialPivLu().solve(rhs);
  const Eigen::MatrixXd F = (K * s.topRows(N)).rowwise() + s.row(N);
  return F.sum();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {1000, 4000, 20000};
  std::printf(
      "bench_retarget: N x 52 generated source, 12 labels (suggested), 12 outputs, "
      "m = 1000 landmarks (rbf, poly), k = 10; fit + apply, each case in its own process\n");
  {
    std::ifstream load("/proc/loadavg");
    std::string l1;
    load >> l1;
    std::printf(
        "load average at start: %s on %u hardware threads (wall seconds suffer from "
        "other processes; cpu seconds less so)\n",
        l1.c_str(), std::thread::hardware_concurrency());
  }
  std::printf("%-7s %-22s %9s %9s %9s %10s %10s %8s %8s\n", "N", "method", "wall s", "cpu s",
              "peak MB", "dense wall", "dense cpu", "wall x", "cpu x");
  for (int N : sizes) {
    const Eigen::MatrixXd X = generate_source(N, 7u + static_cast<unsigned>(N));
    const std::vector<int> labels = retarget::suggest_frames(X, 12, {});
    const Eigen::MatrixXd Y = generate_targets(X, labels);
    std::vector<double> dense(3, -1), dense_cpu(3, -1), dense_mb(3, -1);
    if (N <= 4000) {
      for (int r = 0; r < 3; ++r) {
        const Result d = in_child([&] {
          return dense_baseline(X, labels, Y, static_cast<retarget::Regularizer>(r), 1e-3, 0.1);
        });
        dense[r] = d.seconds;
        dense_cpu[r] = d.cpu;
        dense_mb[r] = d.peak_mb;
      }
    }
    // rigmap's default: method auto (fit + apply), beside the dense closed form of the old default
    // (rls-lle-rbf) where that is computed; and each suggestion strategy at k = 15.
    {
      const Result r = in_child([&] {
        const retarget::Model model = retarget::fit_auto(X, labels, Y);
        return model.apply(X).sum();
      });
      const int lle = static_cast<int>(retarget::Regularizer::kLle);
      if (dense[lle] > 0) {
        std::printf("%-7d %-22s %9.3f %9.3f %9.1f %10.3f %10.3f %7.1fx %7.1fx  (dense: lle-rbf)\n",
                    N, "auto (default)", r.seconds, r.cpu, r.peak_mb, dense[lle], dense_cpu[lle],
                    dense[lle] / r.seconds, dense_cpu[lle] / r.cpu);
      } else {
        std::printf("%-7d %-22s %9.3f %9.3f %9.1f\n", N, "auto (default)", r.seconds, r.cpu,
                    r.peak_mb);
      }
      for (const std::string& strategy : retarget::strategy_names()) {
        retarget::SuggestOptions so;
        so.strategy = retarget::parse_strategy(strategy);
        const Result q = in_child([&] {
          const std::vector<int> rows = retarget::suggest_frames(X, 15, {}, {}, so);
          return static_cast<double>(rows.front());
        });
        std::printf("%-7d %-22s %9.3f %9.3f %9.1f   (suggest k = 15)\n", N,
                    ("suggest " + strategy).c_str(), q.seconds, q.cpu, q.peak_mb);
      }
      std::fflush(stdout);
    }
    for (const std::string& name : retarget::method_names()) {
      const retarget::MethodOptions o = retarget::parse_method(name);
      const Result r = in_child([&] {
        const retarget::Model model = retarget::fit(X, labels, Y, o);
        return model.apply(X).sum();
      });
      const int reg = static_cast<int>(o.regularizer);
      const bool compare = o.solver == retarget::Solver::kRls &&
                           o.kernel == retarget::KernelType::kRbf && dense[reg] > 0;
      if (compare) {
        std::printf("%-7d %-22s %9.3f %9.3f %9.1f %10.3f %10.3f %7.1fx %7.1fx\n", N, name.c_str(),
                    r.seconds, r.cpu, r.peak_mb, dense[reg], dense_cpu[reg], dense[reg] / r.seconds,
                    dense_cpu[reg] / r.cpu);
      } else {
        std::printf("%-7d %-22s %9.3f %9.3f %9.1f\n", N, name.c_str(), r.seconds, r.cpu, r.peak_mb);
      }
      std::fflush(stdout);
    }
    if (N <= 4000) {
      for (int r = 0; r < 3; ++r) {
        std::printf(
            "%-7d %-22s %9.3f %9.3f %9.1f   (dense N x N closed form, rbf, full K)\n", N,
            ("dense-" + retarget::regularizer_name(static_cast<retarget::Regularizer>(r)) + "-rbf")
                .c_str(),
            dense[r], dense_cpu[r], dense_mb[r]);
      }
    }
  }
  return 0;
}
