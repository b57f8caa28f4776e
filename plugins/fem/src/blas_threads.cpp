#include "blas_threads.h"

#include <dlfcn.h>

#include <initializer_list>

namespace pipeline::fem {

SingleThreadedBlas::SingleThreadedBlas() {
  // The BLAS is whatever libblas.so.3 resolves to (Debian's alternatives); only look at a
  // library already loaded, never load one.
  for (const char* name : {"libblas.so.3", "libopenblas.so.0"}) {
    void* library = dlopen(name, RTLD_LAZY | RTLD_NOLOAD);
    if (!library) continue;
    auto set = reinterpret_cast<void (*)(int)>(dlsym(library, "openblas_set_num_threads"));
    auto get = reinterpret_cast<int (*)()>(dlsym(library, "openblas_get_num_threads"));
    dlclose(library);  // still loaded: CHOLMOD holds it
    if (set && get) {
      set_ = set;
      previous_ = get();
      set_(1);
      return;
    }
  }
}

SingleThreadedBlas::~SingleThreadedBlas() {
  if (set_) set_(previous_);
}

}  // namespace pipeline::fem
