#include "cli/mpi_ranks.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <optional>

#include "cli/option_field.h"
#include "io/input_error.h"

#if FINEMOTION_WITH_MPI
#include <mpi.h>
#endif

namespace finemotion::cli {
namespace {

// The non-negative integer in environment variable `name`, if it holds one.
std::optional<int> EnvInt(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  if (errno != 0 || *end != '\0' || value < 0 || value > INT_MAX) return std::nullopt;
  return static_cast<int>(value);
}

#if FINEMOTION_WITH_MPI
// MPI counts are ints: texts longer than this go in several messages.
constexpr std::uint64_t kChunk = 1ull << 30;
constexpr int kLengthTag = 1;
constexpr int kTextTag = 2;

void SendText(const std::string& text, int to) {
  std::uint64_t length = text.size();
  MPI_Send(&length, 1, MPI_UINT64_T, to, kLengthTag, MPI_COMM_WORLD);
  for (std::uint64_t at = 0; at < length; at += kChunk) {
    const int n = static_cast<int>(std::min(kChunk, length - at));
    MPI_Send(text.data() + at, n, MPI_CHAR, to, kTextTag, MPI_COMM_WORLD);
  }
}

std::string ReceiveText(int from) {
  std::uint64_t length = 0;
  MPI_Recv(&length, 1, MPI_UINT64_T, from, kLengthTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::string text(length, '\0');
  for (std::uint64_t at = 0; at < length; at += kChunk) {
    const int n = static_cast<int>(std::min(kChunk, length - at));
    MPI_Recv(text.data() + at, n, MPI_CHAR, from, kTextTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return text;
}

// `text` of rank `root` on every rank (a one-line message: one broadcast suffices).
void BroadcastText(std::string& text, int root) {
  std::uint64_t length = text.size();
  MPI_Bcast(&length, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  text.resize(std::min(length, kChunk));
  MPI_Bcast(text.data(), static_cast<int>(text.size()), MPI_CHAR, root, MPI_COMM_WORLD);
}

void FinalizeAtExit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}
#endif

}  // namespace

MpiLaunch DetectMpiLaunch() {
  MpiLaunch launch;
  const std::optional<int> ompi_size = EnvInt("OMPI_COMM_WORLD_SIZE");
  const std::optional<int> pmix_rank = EnvInt("PMIX_RANK");
  launch.launched = ompi_size.has_value() || pmix_rank.has_value();
  if (!launch.launched) return launch;
  launch.rank = EnvInt("OMPI_COMM_WORLD_RANK").value_or(pmix_rank.value_or(0));
  launch.size = std::max(1, ompi_size.value_or(EnvInt("SLURM_NTASKS").value_or(1)));
  return launch;
}

MpiRanks::MpiRanks() {
  const MpiLaunch launch = DetectMpiLaunch();
  if (!launch.launched) return;
#if FINEMOTION_WITH_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  // Finalised at exit, not in the destructor: an error leaves RunVerify by an exception, and
  // main() prints rank 0's line only after that. MPI_Finalize waits for every rank (Open MPI
  // fences there), so with it at exit no rank leaves before rank 0 has printed; mpirun ends
  // the job at the first non-zero exit and would otherwise cut that line off.
  std::atexit(FinalizeAtExit);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  if (launch.size > 1 || launch.rank > 0) {
    throw io::InputError(OptionField("mpirun"),
                         std::to_string(launch.size) +
                             " ranks, but this finemotion was built without MPI (configure "
                             "with -DFINEMOTION_WITH_MPI=ON): run one process, or split the "
                             "campaign with --shard K/N (docs/scaling.md)");
  }
#endif
}

MpiRanks::~MpiRanks() = default;  // MPI_Finalize runs at exit (see the constructor)

RankFailure MpiRanks::FirstFailure(const RankFailure& mine) {
#if FINEMOTION_WITH_MPI
  if (initialised_) {
    const int candidate = mine.exit_code != 0 ? rank_ : size_;
    int first = size_;
    MPI_Allreduce(&candidate, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == size_) return {};
    RankFailure failure = rank_ == first ? mine : RankFailure{};
    MPI_Bcast(&failure.exit_code, 1, MPI_INT, first, MPI_COMM_WORLD);
    BroadcastText(failure.message, first);
    return failure;
  }
#endif
  return mine;
}

std::vector<std::string> MpiRanks::GatherToRoot(const std::string& mine) {
#if FINEMOTION_WITH_MPI
  if (initialised_) {
    if (rank_ != 0) {
      SendText(mine, 0);
      return {};
    }
    std::vector<std::string> all(size_);
    all[0] = mine;
    for (int from = 1; from < size_; ++from) all[from] = ReceiveText(from);
    return all;
  }
#endif
  return {mine};
}

void MpiRanks::Abort(int exit_code) {
#if FINEMOTION_WITH_MPI
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

}  // namespace finemotion::cli
