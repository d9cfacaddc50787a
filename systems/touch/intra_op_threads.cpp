#include "systems/touch/intra_op_threads.hpp"

#include <ATen/Parallel.h>
#include <omp.h>

#include <algorithm>

namespace freehoi::touch {

IntraOpThreads::IntraOpThreads(int threads) {
  at::internal::lazy_init_num_threads();  // libtorch's own first setting comes before ours
  previous_ = omp_get_max_threads();
  omp_set_num_threads(std::max(1, threads));
}

IntraOpThreads::~IntraOpThreads() { omp_set_num_threads(previous_); }

}  // namespace freehoi::touch
