// otl_m7_heap_canary: the negative control of check_no_heap.cmake.  It links malloc and
// operator new on purpose; ctest expects the check to name both (it is never run).

#include <cstdlib>

int main() {
  void* block = std::malloc(16);
  int* object = new int(1);
  // Make both pointers observable, or the optimizer may drop the unused allocations.
  __asm__ __volatile__("" : : "r"(block), "r"(object) : "memory");
  delete object;
  std::free(block);
  return 0;
}
