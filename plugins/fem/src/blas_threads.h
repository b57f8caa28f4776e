// OpenBLAS runs its own thread pool inside every CHOLMOD factorisation. When the stage already
// runs one solve per core, those pools oversubscribe the cores and spin (on 2 cores the ten
// primitives took 69 s instead of 25 s), and the rounding of a factorisation depends on how many
// threads shared it. So the primitives' solves hold BLAS to one thread each.
#pragma once

namespace pipeline::fem {

// For its lifetime, sets OpenBLAS (when it is the BLAS loaded) to one thread, process-wide;
// restores the previous count after. Does nothing with another BLAS.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int previous_ = 0;
};

}  // namespace pipeline::fem
