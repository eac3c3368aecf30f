#include "studies/mpi.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#if GRANFLOW_WITH_MPI
// The C API only: no C++ bindings (which would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace granflow::studies::mpi {

namespace {
int g_rank = 0, g_size = 1;
bool g_initialised = false;
}  // namespace

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

int rank() { return g_rank; }
int size() { return g_size; }
bool active() { return g_initialised && g_size > 1; }

#if GRANFLOW_WITH_MPI

bool available() { return true; }

Session::Session() {
  if (!launched() || g_initialised) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "granflow: MPI gives no thread support (level %d); need MPI_THREAD_FUNNELED\n", provided);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_initialised = true;
}

Session::~Session() {
  if (!g_initialised) return;
  MPI_Finalize();
  g_initialised = false;
}

void send(int to, int tag, const std::string& bytes) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive(int from, int tag) {
  MPI_Status st;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

bool try_receive(int tag, int& from, std::string& bytes) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  bytes.assign(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  from = st.MPI_SOURCE;
  return true;
}

void abort_all(int code) {
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else  // built without MPI

bool available() { return false; }
Session::Session() {
  if (!launched()) return;
  // Several copies of a threads-only build would each run the whole study
  // and write the same files: refuse.
  const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!n) n = std::getenv("PMI_SIZE");
  if (n && std::atoi(n) > 1) {
    std::fprintf(stderr, "granflow: started by mpirun with %s ranks, but built without MPI "
                         "(configure with -DGRANFLOW_MPI=ON and libopenmpi-dev installed)\n", n);
    std::exit(2);
  }
}
Session::~Session() = default;
void send(int, int, const std::string&) { throw std::logic_error("granflow was built without MPI"); }
std::string receive(int, int) { throw std::logic_error("granflow was built without MPI"); }
bool try_receive(int, int&, std::string&) { return false; }
void abort_all(int code) { std::exit(code); }

#endif

}  // namespace granflow::studies::mpi
