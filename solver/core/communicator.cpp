#include "core/communicator.hpp"

#include <cstdlib>
#include <numeric>

#ifdef INCHM_HAVE_MPI
#include <mpi.h>
#endif

namespace inchm {

#ifdef INCHM_HAVE_MPI
namespace {

MPI_Comm comm_of(std::intptr_t handle) {
  // OpenMPI's MPI_Comm is a pointer; the handle round-trips it.
  return reinterpret_cast<MPI_Comm>(handle);
}

template <class T>
MPI_Datatype type_of();
template <>
MPI_Datatype type_of<double>() {
  return MPI_DOUBLE;
}
template <>
MPI_Datatype type_of<long>() {
  return MPI_LONG;
}
template <>
MPI_Datatype type_of<std::int32_t>() {
  return MPI_INT32_T;
}
template <>
MPI_Datatype type_of<std::uint64_t>() {
  return MPI_UINT64_T;
}

template <class T>
void allreduce(std::intptr_t h, std::span<T> v, MPI_Op op) {
  if (v.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), type_of<T>(), op, comm_of(h));
}

template <class T>
void all_gather_impl(std::intptr_t h, int size, std::span<const T> values, std::vector<T>& all,
                     std::vector<int>* counts_out) {
  const int mine = static_cast<int>(values.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_of(h));
  std::exclusive_scan(counts.begin(), counts.end(), offsets.begin(), 0);
  all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(values.data(), mine, type_of<T>(), all.data(), counts.data(), offsets.data(), type_of<T>(),
                 comm_of(h));
  if (counts_out) *counts_out = counts;
}

template <class T>
void gather_root_impl(std::intptr_t h, int rank, int size, std::span<const T> values, std::vector<T>& all) {
  const int mine = static_cast<int>(values.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_of(h));
  all.clear();
  if (rank == 0) {
    std::exclusive_scan(counts.begin(), counts.end(), offsets.begin(), 0);
    all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
  }
  MPI_Gatherv(values.data(), mine, type_of<T>(), all.data(), counts.data(), offsets.data(), type_of<T>(), 0,
              comm_of(h));
}

template <class T>
std::vector<T> exchange_impl(std::intptr_t h, int size, const std::vector<std::vector<T>>& send) {
  std::vector<int> send_counts(static_cast<std::size_t>(size)), recv_counts(static_cast<std::size_t>(size));
  std::vector<int> send_offsets(static_cast<std::size_t>(size)), recv_offsets(static_cast<std::size_t>(size));
  std::vector<T> flat;
  for (int r = 0; r < size; ++r) {
    send_counts[static_cast<std::size_t>(r)] = static_cast<int>(send[static_cast<std::size_t>(r)].size());
    flat.insert(flat.end(), send[static_cast<std::size_t>(r)].begin(), send[static_cast<std::size_t>(r)].end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_of(h));
  std::exclusive_scan(send_counts.begin(), send_counts.end(), send_offsets.begin(), 0);
  std::exclusive_scan(recv_counts.begin(), recv_counts.end(), recv_offsets.begin(), 0);
  std::vector<T> got(static_cast<std::size_t>(recv_offsets.back() + recv_counts.back()));
  MPI_Alltoallv(flat.data(), send_counts.data(), send_offsets.data(), type_of<T>(), got.data(), recv_counts.data(),
                recv_offsets.data(), type_of<T>(), comm_of(h));
  return got;
}

}  // namespace

Communicator Communicator::world() {
  Communicator c;
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  c.handle_ = reinterpret_cast<std::intptr_t>(MPI_COMM_WORLD);
  c.stats_ = std::make_shared<Stats>();
  return c;
}

Communicator::Timed::Timed(const Communicator& c) : stats_(c.stats_.get()), start_(stats_ ? MPI_Wtime() : 0.0) {}
Communicator::Timed::~Timed() {
  if (!stats_) return;
  stats_->seconds += MPI_Wtime() - start_;
  ++stats_->calls;
}

void Communicator::sum(std::span<double> v) const {
  const Timed timed(*this);
  if (distributed()) allreduce(handle_, v, MPI_SUM);
}
void Communicator::max(std::span<double> v) const {
  const Timed timed(*this);
  if (distributed()) allreduce(handle_, v, MPI_MAX);
}
void Communicator::min(std::span<double> v) const {
  const Timed timed(*this);
  if (distributed()) allreduce(handle_, v, MPI_MIN);
}
void Communicator::sum(std::span<long> v) const {
  const Timed timed(*this);
  if (distributed()) allreduce(handle_, v, MPI_SUM);
}
void Communicator::sum(std::span<std::uint64_t> v) const {
  const Timed timed(*this);
  if (distributed()) allreduce(handle_, v, MPI_SUM);
}
long Communicator::max(long v) const {
  const Timed timed(*this);
  if (distributed()) allreduce(handle_, std::span<long>(&v, 1), MPI_MAX);
  return v;
}
template <class T>
void Communicator::gather_into(std::span<const T> v, std::vector<T>& out, std::vector<int>* counts,
                               bool everywhere) const {
  if (!distributed()) {
    if (counts) *counts = {static_cast<int>(v.size())};
    out.assign(v.begin(), v.end());
    return;
  }
  const Timed timed(*this);
  if (everywhere) all_gather_impl(handle_, size_, v, out, counts);
  else gather_root_impl(handle_, rank_, size_, v, out);
}

std::vector<double> Communicator::exchange(const std::vector<std::vector<double>>& send) const {
  const Timed timed(*this);
  if (!distributed()) return send.empty() ? std::vector<double>{} : send[0];
  return exchange_impl(handle_, size_, send);
}
std::vector<std::int32_t> Communicator::exchange(const std::vector<std::vector<std::int32_t>>& send) const {
  const Timed timed(*this);
  if (!distributed()) return send.empty() ? std::vector<std::int32_t>{} : send[0];
  return exchange_impl(handle_, size_, send);
}
void Communicator::barrier() const {
  const Timed timed(*this);
  if (distributed()) MPI_Barrier(comm_of(handle_));
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  // Only the main thread calls MPI (between OpenMP regions).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
}
MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}
Communicator MpiSession::communicator() const { return Communicator::world(); }
void MpiSession::abort_all(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}
bool built_with_mpi() { return true; }

#else  // a serial build: one rank

Communicator::Timed::Timed(const Communicator& c) : stats_(c.stats_.get()), start_(0.0) {}
Communicator::Timed::~Timed() = default;

Communicator Communicator::world() { return {}; }
void Communicator::sum(std::span<double>) const {}
void Communicator::max(std::span<double>) const {}
void Communicator::min(std::span<double>) const {}
void Communicator::sum(std::span<long>) const {}
void Communicator::sum(std::span<std::uint64_t>) const {}
long Communicator::max(long v) const { return v; }
template <class T>
void Communicator::gather_into(std::span<const T> v, std::vector<T>& out, std::vector<int>* counts, bool) const {
  if (counts) *counts = {static_cast<int>(v.size())};
  out.assign(v.begin(), v.end());
}
std::vector<double> Communicator::exchange(const std::vector<std::vector<double>>& send) const {
  return send.empty() ? std::vector<double>{} : send[0];
}
std::vector<std::int32_t> Communicator::exchange(const std::vector<std::vector<std::int32_t>>& send) const {
  return send.empty() ? std::vector<std::int32_t>{} : send[0];
}
void Communicator::barrier() const {}

MpiSession::MpiSession(int&, char**&) {}
MpiSession::~MpiSession() = default;
Communicator MpiSession::communicator() const { return {}; }
void MpiSession::abort_all(int code) { std::exit(code); }
bool built_with_mpi() { return false; }

#endif

std::string Communicator::first_text(const std::string& text) const {
  if (!distributed()) return text;
  std::vector<std::int32_t> mine(text.begin(), text.end());
  std::vector<int> counts;
  const std::vector<std::int32_t> all = all_gather(std::span<const std::int32_t>(mine), &counts);
  std::size_t at = 0;
  for (int c : counts) {
    if (c > 0)
      return std::string(all.begin() + static_cast<std::ptrdiff_t>(at),
                         all.begin() + static_cast<std::ptrdiff_t>(at + c));
    at += static_cast<std::size_t>(c);
  }
  return "";
}

// The gathers' forms and the scalar forms, for both builds.
std::vector<double> Communicator::all_gather(std::span<const double> v, std::vector<int>* counts) const {
  std::vector<double> out;
  gather_into(v, out, counts, true);
  return out;
}
std::vector<std::int32_t> Communicator::all_gather(std::span<const std::int32_t> v, std::vector<int>* counts) const {
  std::vector<std::int32_t> out;
  gather_into(v, out, counts, true);
  return out;
}
void Communicator::all_gather(std::span<const double> v, std::vector<double>& out, std::vector<int>* counts) const {
  gather_into(v, out, counts, true);
}
void Communicator::all_gather(std::span<const std::int32_t> v, std::vector<std::int32_t>& out,
                              std::vector<int>* counts) const {
  gather_into(v, out, counts, true);
}
std::vector<double> Communicator::gather_to_root(std::span<const double> v) const {
  std::vector<double> out;
  gather_into(v, out, nullptr, false);
  return out;
}
std::vector<std::int32_t> Communicator::gather_to_root(std::span<const std::int32_t> v) const {
  std::vector<std::int32_t> out;
  gather_into(v, out, nullptr, false);
  return out;
}
void Communicator::gather_to_root(std::span<const double> v, std::vector<double>& out) const {
  gather_into(v, out, nullptr, false);
}
void Communicator::gather_to_root(std::span<const std::int32_t> v, std::vector<std::int32_t>& out) const {
  gather_into(v, out, nullptr, false);
}
double Communicator::sum(double v) const {
  sum(std::span<double>(&v, 1));
  return v;
}
double Communicator::max(double v) const {
  max(std::span<double>(&v, 1));
  return v;
}
double Communicator::min(double v) const {
  min(std::span<double>(&v, 1));
  return v;
}
long Communicator::sum(long v) const {
  sum(std::span<long>(&v, 1));
  return v;
}
bool Communicator::any(bool v) const { return max(static_cast<long>(v ? 1 : 0)) != 0; }

}  // namespace inchm
