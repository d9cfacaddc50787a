// How many OpenMP threads libtorch's ops (and OpenBLAS under them) use on the calling thread,
// for the life of a guard.
//
// That count belongs to each thread: libtorch gives a thread the process's count
// (at::set_num_threads) at its first parallel op, and a guard set afterwards holds until it
// ends. libtorch's reductions split their work by it, so a result's last bits depend on it:
// code that must give the same numbers whatever the run's thread count (generation, one sample
// a oneTBB task; the micro-batches of a training step) fixes it with a guard.
#pragma once

namespace freehoi::touch {

class IntraOpThreads {
 public:
  explicit IntraOpThreads(int threads);  // threads >= 1
  ~IntraOpThreads();
  IntraOpThreads(const IntraOpThreads&) = delete;
  IntraOpThreads& operator=(const IntraOpThreads&) = delete;

 private:
  int previous_ = 1;
};

}  // namespace freehoi::touch
