#include "hgi/util/memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hgi {

void ReturnFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace hgi
