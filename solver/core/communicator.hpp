#pragma once
/// @file communicator.hpp
/// @brief The ranks of a distributed run (MPI, docs/mpi.md), behind the few collective
/// operations the solver needs. A serial build, or a run on one rank, has the one-rank
/// communicator: every operation is the identity, so the serial code path and its bits are
/// untouched.
///
/// No global state: main() makes the MPI session and hands its communicator to the run; the
/// Simulation and its Grid keep a copy (a small value: the rank, the size and the handle).
///
/// Determinism: the sums are MPI_Allreduce over MPI_COMM_WORLD, whose algorithm OpenMPI fixes
/// for a given rank count and message size, so a run repeats bit for bit at a rank x thread
/// count; the result differs from the serial sum's last bits (a different summation order).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace inchm {

class Communicator {
 public:
  /// One rank: every collective is the identity.
  Communicator() = default;
  /// MPI_COMM_WORLD of an initialised MPI session (only in a build with INCHM_MPI).
  static Communicator world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// More than one rank: the collectives communicate.
  bool distributed() const { return size_ > 1; }
  /// The rank that writes the output folder and books the totals of replicated node work.
  bool is_root() const { return rank_ == 0; }

  /// Element-wise sum / max / min over the ranks, in place (every rank gets the result).
  void sum(std::span<double> values) const;
  void max(std::span<double> values) const;
  void min(std::span<double> values) const;
  void sum(std::span<long> values) const;
  /// Sums modulo 2^64 (combinable checksums: io/checksum.hpp).
  void sum(std::span<std::uint64_t> values) const;
  double sum(double v) const;
  double max(double v) const;
  double min(double v) const;
  long sum(long v) const;
  long max(long v) const;
  /// Whether any rank passed true.
  bool any(bool v) const;

  /// Every rank's values, concatenated in rank order, on every rank; `counts` (optional) gets
  /// each rank's length.
  std::vector<double> all_gather(std::span<const double> values, std::vector<int>* counts = nullptr) const;
  std::vector<std::int32_t> all_gather(std::span<const std::int32_t> values, std::vector<int>* counts = nullptr) const;
  /// The same into `out` (its capacity kept from call to call: no allocation once it has the size).
  void all_gather(std::span<const double> values, std::vector<double>& out, std::vector<int>* counts = nullptr) const;
  void all_gather(std::span<const std::int32_t> values, std::vector<std::int32_t>& out,
                  std::vector<int>* counts = nullptr) const;
  /// The same on the root only (empty elsewhere).
  std::vector<double> gather_to_root(std::span<const double> values) const;
  std::vector<std::int32_t> gather_to_root(std::span<const std::int32_t> values) const;
  void gather_to_root(std::span<const double> values, std::vector<double>& out) const;
  void gather_to_root(std::span<const std::int32_t> values, std::vector<std::int32_t>& out) const;
  /// The first non-empty `text` in rank order, on every rank ("" when all are empty).
  std::string first_text(const std::string& text) const;

  /// Send `send[r]` to rank r, for every r; returns what each rank sent here, in rank order
  /// (concatenated). Counts are exchanged first.
  std::vector<double> exchange(const std::vector<std::vector<double>>& send) const;
  std::vector<std::int32_t> exchange(const std::vector<std::vector<std::int32_t>>& send) const;

  void barrier() const;

  /// The MPI_Comm as an integer, for a library that takes one (parallel HDF5); 0 on a serial
  /// build.
  std::intptr_t native_handle() const { return handle_; }

  /// Wall seconds this rank spent in the collectives so far, waiting included, and their count
  /// (shared by every copy of a communicator made by world()).
  double seconds() const { return stats_ ? stats_->seconds : 0.0; }
  long calls() const { return stats_ ? stats_->calls : 0; }

 private:
  struct Stats {
    double seconds = 0;
    long calls = 0;
  };
  /// Counts one collective: its wall time from construction to destruction.
  class Timed {
   public:
    explicit Timed(const Communicator& c);
    ~Timed();
    Timed(const Timed&) = delete;
    Timed& operator=(const Timed&) = delete;

   private:
    Stats* stats_;
    double start_;
  };
  /// All gathers: into `out` on every rank (`everywhere`) or on the root only.
  template <class T>
  void gather_into(std::span<const T> values, std::vector<T>& out, std::vector<int>* counts, bool everywhere) const;
  int rank_ = 0, size_ = 1;
  std::intptr_t handle_ = 0;  ///< the MPI_Comm, as an integer (the header stays free of mpi.h)
  std::shared_ptr<Stats> stats_;
};

/// MPI_Init_thread / MPI_Finalize for the lifetime of main() (no-op in a serial build).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// The run's communicator: MPI_COMM_WORLD in an MPI build, one rank otherwise.
  Communicator communicator() const;
  /// Stop every rank at once (a rank that failed alone cannot reach the next collective).
  [[noreturn]] static void abort_all(int code);

 private:
  bool active_ = false;
};

/// Whether this binary was built with MPI (-DINCHM_MPI=ON).
bool built_with_mpi();

}  // namespace inchm
