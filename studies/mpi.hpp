#pragma once
// MPI for the studies (optional: GRANFLOW_MPI). A program calls MPI only when
// started by mpirun (the launcher's environment says so); a plain start runs
// on threads alone and never initialises MPI.
#include <cstdint>
#include <string>

namespace granflow::studies::mpi {

// True when this binary was built with MPI (GRANFLOW_MPI).
bool available();
// True when the environment says mpirun (Open MPI, PMI or PMIx) started us.
bool launched();

// Initialises MPI (thread level funneled) when launched, finalises on
// destruction. One per process, held by the command for its whole life.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

// 0 and 1 when MPI is not active.
int rank();
int size();
bool active();  // a Session initialised MPI and size() > 1

// Point to point, from the main thread only. Messages are byte strings.
void send(int to, int tag, const std::string& bytes);
std::string receive(int from, int tag);  // blocking
// A waiting message from anyone with this tag, without blocking: its sender and bytes.
bool try_receive(int tag, int& from, std::string& bytes);
[[noreturn]] void abort_all(int code);

}  // namespace granflow::studies::mpi
